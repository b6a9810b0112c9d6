//! The core's module graph is one-way: every `crate::` path in a module names a module above
//! it in the documented order (the layout table of the crate docs), so there is no cycle.
//! The sources are parsed as text: `use crate::x::…`, `use crate::{x, y::…}` and inline
//! `crate::x::…` paths, with the crate root's re-exports resolved to their modules.

use std::collections::BTreeMap;
use std::path::Path;

/// The documented order: a module may use only those before it.
const ORDER: [&str; 19] = [
    "error",
    "config",
    "rules",
    "math",
    "simd",
    "linalg",
    "params",
    "modes",
    "brush",
    "contact",
    "response",
    "patch",
    "tread",
    "unilateral",
    "model",
    "reference",
    "sensor",
    "inverse",
    "sweep",
];

/// The crate root's re-exports and items, by the module they come from (None: the root's
/// own helpers, which depend on nothing).
fn resolve(name: &str) -> Option<&'static str> {
    Some(match name {
        "Error" | "Result" => "error",
        "Params" | "Preset" | "Tread" => "params",
        "PatchSpec" => "contact",
        "Curves" | "LoadCase" | "LoadModel" | "Model" | "ModelConfig" | "PatchRule" | "Summary" => {
            "model"
        }
        "kmh_to_mps" | "mps_to_kmh" => return None,
        other => ORDER
            .iter()
            .find(|m| **m == other)
            .copied()
            .unwrap_or_else(|| {
                panic!("`crate::{other}` is neither a module nor a known re-export: add it here")
            }),
    })
}

/// The top-level names after each `crate::` in a line of code.
fn targets(code: &str) -> Vec<String> {
    let mut out = vec![];
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(list) = rest.strip_prefix('{') {
            // A braced list: the first identifier of each item at depth 0.
            let (mut depth, mut item, mut end) = (0, String::new(), list.len());
            for (k, ch) in list.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        end = k;
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(std::mem::take(&mut item));
                        continue;
                    }
                    _ => {}
                }
                if depth == 0 {
                    item.push(ch);
                }
            }
            out.push(item);
            rest = &list[end.min(list.len())..];
        } else {
            let id: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.push(id);
        }
    }
    out.into_iter()
        .map(|t| t.trim().split("::").next().unwrap_or("").trim().to_string())
        .filter(|t| !t.is_empty() && t != "self")
        .collect()
}

fn module_of(path: &Path, src: &Path) -> Option<String> {
    let rel = path.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib").then_some(name)
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Edges `module → module it uses`, with one file:line of each.
fn graph() -> BTreeMap<(String, String), String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    sources(&src, &mut files);
    let mut edges = BTreeMap::new();
    for f in files {
        let Some(from) = module_of(&f, &src) else {
            continue;
        };
        let text = std::fs::read_to_string(&f).unwrap();
        // Joined `use` statements may span lines: scan statement by statement.
        let mut joined = String::new();
        for (ln, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            joined.push_str(code);
            if !code.trim_end().ends_with(';')
                && code.contains("use crate::{")
                && !code.contains('}')
            {
                continue;
            }
            if joined.contains("crate::") {
                for t in targets(&joined) {
                    if let Some(to) = resolve(&t)
                        && to != from
                    {
                        edges
                            .entry((from.clone(), to.to_string()))
                            .or_insert_with(|| format!("{}:{}", f.display(), ln + 1));
                    }
                }
            }
            joined.clear();
        }
    }
    edges
}

#[test]
fn module_graph_has_no_cycle() {
    let edges = graph();
    assert!(
        edges.len() > 15,
        "the parser found too few edges: {edges:?}"
    );
    let rank = |m: &str| {
        ORDER
            .iter()
            .position(|x| *x == m)
            .unwrap_or_else(|| panic!("module `{m}` is not in the documented order"))
    };
    let upward: Vec<String> = edges
        .iter()
        .filter(|((a, b), _)| rank(b) >= rank(a))
        .map(|((a, b), at)| format!("{a} -> {b} ({at})"))
        .collect();
    assert!(
        upward.is_empty(),
        "edges against the documented order (a cycle, or an undocumented layering):\n{}",
        upward.join("\n")
    );
}

#[test]
fn the_parser_sees_known_edges() {
    let edges = graph();
    for (a, b) in [
        ("sensor", "model"),
        ("inverse", "sensor"),
        ("patch", "response"),
        ("response", "contact"),
        ("model", "patch"),
    ] {
        assert!(
            edges.contains_key(&(a.to_string(), b.to_string())),
            "{a} -> {b} not found in {:?}",
            edges.keys().collect::<Vec<_>>()
        );
    }
}
