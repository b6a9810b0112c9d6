//! Generates the C header with cbindgen and fails the build when the checked-in
//! `include/flexring.h` is stale. `FLEXRING_UPDATE_HEADER=1 cargo build -p flexring-capi`
//! rewrites it.

use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    // cbindgen reads src/lib.rs and the modules it declares.
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=include/flexring.h");
    println!("cargo:rerun-if-env-changed=FLEXRING_UPDATE_HEADER");
    let config =
        cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_src(dir.join("src/lib.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let header = dir.join("include/flexring.h");
    let current = std::fs::read(&header).unwrap_or_default();
    if generated != current {
        if std::env::var_os("FLEXRING_UPDATE_HEADER").is_some() {
            std::fs::write(&header, &generated).expect("write include/flexring.h");
        } else {
            panic!(
                "crates/flexring-capi/include/flexring.h is stale: regenerate it with \
                 `FLEXRING_UPDATE_HEADER=1 cargo build -p flexring-capi` and commit it"
            );
        }
    }
}
