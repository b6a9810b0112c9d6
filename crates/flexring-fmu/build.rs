//! Generates `include/flexring_fmu.h` and `include/flexring_fmu3.h`, the declarations of the
//! FMI 2 and FMI 3 functions as this crate defines them, with cbindgen; `scripts/test.sh`
//! compiles each after fmpy's `fmi2Functions.h` or `fmi3Functions.h`, so any difference of
//! signature is a compile error. The build fails
//! when the checked-in header is stale: `FLEXRING_UPDATE_HEADER=1 cargo build -p
//! flexring-fmu` rewrites it.

use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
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
        let bindings = cbindgen::Builder::new()
            .with_src(dir.join(source))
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
