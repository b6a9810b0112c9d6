//! Every crate of the workspace is one-way, module by module, and so is the workspace, crate
//! by crate ([`flexring_testkit::module_graph`] says how the sources are read and what the
//! rule is). The checker is shown to catch what it is for on planted sources.

use flexring_testkit::module_graph::{CrateDeps, Graph, check, check_workspace, workspace_deps};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn crates() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(workspace().join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    out.sort();
    out
}

#[test]
fn every_crate_is_one_way() {
    let mut all = vec![];
    for c in crates() {
        all.extend(check(&c.join("src")).unwrap());
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
}

#[test]
fn the_parser_sees_the_cores_known_edges() {
    let g = Graph::read(&workspace().join("crates/flexring/src")).unwrap();
    assert!(g.edges.len() > 40, "too few edges: {:?}", g.edges.keys());
    let p = |s: &str| -> Vec<String> { s.split("::").map(String::from).collect() };
    for (a, b) in [
        ("sensor::sampling", "ring::model"),
        ("inverse::estimate", "sensor"),
        ("ring::patch", "ring::response"),
        ("ring::response", "ring::contact"),
        ("ring::model", "ring::patch"),
        ("ring::unilateral::kernel", "ring::tread"),
        ("ring::brush", "numeric::roots"),
        ("inverse::stream", "inverse::estimate"),
    ] {
        assert!(
            g.edges.contains_key(&(p(a), p(b))),
            "{a} -> {b} not found in {:?}",
            g.edges.keys().collect::<Vec<_>>()
        );
    }
}

#[test]
fn the_workspace_is_layered() {
    let deps = workspace_deps(&workspace()).unwrap();
    assert!(deps.len() >= 9, "{deps:?}");
    // The core depends on no other crate of the workspace.
    assert!(deps["flexring"].0.is_empty(), "{:?}", deps["flexring"]);
    let errors = check_workspace(&deps);
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

/// A crate planted in a temporary folder.
fn planted(files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "flexring-module-graph-{}-{}",
        std::process::id(),
        files.len() * 31 + files[0].1.len()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir
}

#[test]
fn a_planted_cycle_is_caught() {
    let dir = planted(&[
        ("lib.rs", "mod a;\nmod b;\npub use b::Thing;\n"),
        ("a.rs", "pub fn f() -> crate::Thing { crate::Thing }\n"),
        (
            "b.rs",
            "// crate::a in a comment is no edge\npub struct Thing;\nfn g() { let _ = \"crate::a\"; super::a::f(); }\n",
        ),
    ]);
    let errors = check(&dir).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("a -> b -> a"), "{errors:?}");
    assert!(
        errors[0].contains("a.rs:1") && errors[0].contains("b.rs:3"),
        "{errors:?}"
    );
}

#[test]
fn an_edge_against_the_order_table_is_caught() {
    let dir = planted(&[
        (
            "lib.rs",
            "//! | module | what |\n//! |---|---|\n//! | [`low`] | first |\n//! | [`high`] | second |\nmod low;\nmod high;\nmod stray;\n",
        ),
        ("low.rs", "use crate::{high::H, stray};\n"),
        ("high.rs", "pub struct H;\n"),
        ("stray.rs", ""),
    ]);
    let errors = check(&dir).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(
        errors
            .iter()
            .any(|e| e.contains("`stray` is not in the order table")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|e| e.contains("low uses high")),
        "{errors:?}"
    );
}

#[test]
fn a_planted_crate_cycle_is_caught() {
    let set = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    let mut deps = CrateDeps::new();
    deps.insert("flexring".into(), (set(&[]), set(&["flexring-testkit"])));
    deps.insert("flexring-testkit".into(), (set(&["flexring"]), set(&[])));
    deps.insert(
        "flexring-bench".into(),
        (set(&["flexring"]), set(&["flexring-fmu"])),
    );
    deps.insert(
        "flexring-fmu".into(),
        (set(&["flexring"]), set(&["flexring-bench"])),
    );
    // The bench and the FMU's tests through each other, as they once were; the core and its
    // test kit are the one allowed pair.
    let errors = check_workspace(&deps);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].contains("flexring-bench -> flexring-fmu -> flexring-bench"),
        "{errors:?}"
    );
    deps.get_mut("flexring-fmu").unwrap().1.clear();
    assert!(check_workspace(&deps).is_empty());
}
