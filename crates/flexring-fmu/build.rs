//! Generates `include/flexring_fmu.h`, the declarations of the FMI functions as this crate
//! defines them, with cbindgen; `scripts/test.sh` compiles it after fmpy's
//! `fmi2Functions.h`, so any difference of signature is a compile error. The build fails
//! when the checked-in header is stale: `FLEXRING_UPDATE_HEADER=1 cargo build -p
//! flexring-fmu` rewrites it.

use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    println!("cargo:rerun-if-changed=src/fmi2.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=include/flexring_fmu.h");
    println!("cargo:rerun-if-env-changed=FLEXRING_UPDATE_HEADER");
    let config =
        cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_src(dir.join("src/fmi2.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let header = dir.join("include/flexring_fmu.h");
    let current = std::fs::read(&header).unwrap_or_default();
    if generated != current {
        if std::env::var_os("FLEXRING_UPDATE_HEADER").is_some() {
            std::fs::write(&header, &generated).expect("write include/flexring_fmu.h");
        } else {
            panic!(
                "crates/flexring-fmu/include/flexring_fmu.h is stale: regenerate it with \
                 `FLEXRING_UPDATE_HEADER=1 cargo build -p flexring-fmu` and commit it"
            );
        }
    }
}
