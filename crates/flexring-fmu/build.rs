//! Generates `include/flexring_fmu.h` and `include/flexring_fmu3.h`, the declarations of the
//! FMI 2 and FMI 3 functions as this crate defines them, with cbindgen; `scripts/test.sh`
//! compiles each after fmpy's `fmi2Functions.h` or `fmi3Functions.h`, so any difference of
//! signature is a compile error. The build fails
//! when the checked-in header is stale: `FLEXRING_UPDATE_HEADER=1 cargo build -p
//! flexring-fmu` rewrites it.
//!
//! cbindgen reads the sources as they are and cannot expand macros (but with nightly), so
//! the functions that `fmi3/unsupported.rs` makes with its `unsupported!` macro are expanded
//! here first ([`expand_unsupported`]), and cbindgen reads the expanded copy. It puts the
//! functions of a submodule after those of its parent: the header's order is the sources'.

use std::path::{Path, PathBuf};

fn main() {
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=FLEXRING_UPDATE_HEADER");
    for (source, config, header) in [
        ("src/fmi2.rs", "cbindgen.toml", "include/flexring_fmu.h"),
        ("src/fmi3.rs", "cbindgen3.toml", "include/flexring_fmu3.h"),
    ] {
        println!("cargo:rerun-if-changed={source}");
        println!("cargo:rerun-if-changed={config}");
        println!("cargo:rerun-if-changed={header}");
        let config =
            cbindgen::Config::from_file(dir.join(config)).expect("the cbindgen config parses");
        let expanded = expanded_source(&dir.join(source), &out);
        let bindings = cbindgen::Builder::new()
            .with_src(expanded)
            .with_config(config)
            .generate()
            .expect("cbindgen generates the header");
        let mut generated = Vec::new();
        bindings.write(&mut generated);
        let path = dir.join(header);
        let current = std::fs::read(&path).unwrap_or_default();
        if generated != current {
            if std::env::var_os("FLEXRING_UPDATE_HEADER").is_some() {
                std::fs::write(&path, &generated).expect("write the header");
            } else {
                panic!(
                    "crates/flexring-fmu/{header} is stale: regenerate it with \
                     `FLEXRING_UPDATE_HEADER=1 cargo build -p flexring-fmu` and commit it"
                );
            }
        }
    }
}

/// The source at `path` copied under `out` (in a folder of its own, with the same file name:
/// cbindgen names the parsed crate after it), with the files of its submodules (the folder of
/// its stem) beside it, where cbindgen looks for the submodules of a root; every file with
/// its `unsupported!` invocation expanded.
fn expanded_source(path: &Path, out: &Path) -> PathBuf {
    let stem = path.file_stem().expect("a file");
    let dir = out.join("cbindgen").join(stem);
    std::fs::create_dir_all(&dir).expect("make the folder of the expanded sources");
    let mut files = vec![path.to_path_buf()];
    let submodules = path.with_extension("");
    if let Ok(entries) = std::fs::read_dir(&submodules) {
        println!("cargo:rerun-if-changed={}", submodules.display());
        for e in entries {
            let p = e.expect("read the folder").path();
            if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    for file in &files {
        let text = std::fs::read_to_string(file).expect("read the source");
        let target = dir.join(file.file_name().expect("a file"));
        std::fs::write(&target, expand_unsupported(&text)).expect("write the expanded source");
    }
    dir.join(path.file_name().expect("a file"))
}

/// Expands the invocation of `unsupported!` in `text` (from its line `unsupported! {` to the
/// next line `}`), as the macro does for the compiler, into items cbindgen reads: each entry
/// `name(arguments) => reason;` becomes the macro's line `pub extern "C" fn $name(...) -> ...
/// {` with `$name` and `$($arg: $ty),*` replaced by the entry's, and an empty body. Without
/// an invocation, `text` is returned unchanged.
fn expand_unsupported(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let Some(start) = lines.iter().position(|l| *l == "unsupported! {") else {
        return text.to_string();
    };
    let end = start
        + lines[start..]
            .iter()
            .position(|l| *l == "}")
            .expect("the invocation of unsupported! ends with a line `}`");
    let template = lines[..start]
        .iter()
        .map(|l| l.trim())
        .find(|l| l.starts_with("pub extern \"C\" fn $name("))
        .expect("the macro unsupported! has a line `pub extern \"C\" fn $name(...`");
    let body = lines[start + 1..end].join("\n");
    let mut items = String::new();
    for entry in body.split(';').map(str::trim).filter(|e| !e.is_empty()) {
        let (signature, _reason) = entry
            .rsplit_once("=>")
            .unwrap_or_else(|| panic!("`name(arguments) => reason;`: {entry}"));
        let signature = signature.trim();
        let (name, args) = signature
            .split_once('(')
            .and_then(|(n, a)| Some((n.trim(), a.strip_suffix(')')?)))
            .unwrap_or_else(|| panic!("`name(arguments)`: {signature}"));
        let args = args.split_whitespace().collect::<Vec<_>>().join(" ");
        let item = template
            .replace("$name", name)
            .replace("$($arg: $ty),*", &args);
        items.push_str(&format!("#[unsafe(no_mangle)]\n{item}\n}}\n\n"));
    }
    let mut expanded = lines[..start].join("\n");
    expanded.push('\n');
    expanded.push_str(&items);
    expanded.push_str(&lines[end + 1..].join("\n"));
    expanded.push('\n');
    expanded
}
