//! Builds the FMU library (`flexring-fmu` as a cdylib) so that `flexring fmu --out DIR` can
//! pack the FMUs from an installed binary, with no source checkout: the library's bytes are
//! embedded in the `flexring` binary (feature `fmu`, on by default).
//!
//! A build script cannot depend on another crate's cdylib, so this runs
//! `cargo build --release -p flexring-fmu --lib` in a target folder of its own,
//! `<target>/fmu-embed` (shared by every profile of the outer build, so it is built once and
//! then only checked). Set `FLEXRING_FMU_LIB=PATH` to embed a library built elsewhere instead.

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-env-changed=FLEXRING_FMU_LIB");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let embedded = out_dir.join("flexring_fmu_library");
    if std::env::var_os("CARGO_FEATURE_FMU").is_none() {
        return;
    }
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let fmu_crate = manifest.join("../flexring-fmu");
    for watched in ["src", "Cargo.toml", "build.rs"] {
        println!(
            "cargo:rerun-if-changed={}",
            fmu_crate.join(watched).display()
        );
    }
    for watched in ["../flexring/src", "../flexring/Cargo.toml"] {
        println!(
            "cargo:rerun-if-changed={}",
            manifest.join(watched).display()
        );
    }
    let library = match std::env::var_os("FLEXRING_FMU_LIB") {
        Some(given) => PathBuf::from(given),
        None => build_library(&out_dir, &fmu_crate),
    };
    std::fs::copy(&library, &embedded)
        .unwrap_or_else(|e| panic!("cannot copy the FMU library {}: {e}", library.display()));
}

/// `cargo build --release -p flexring-fmu --lib` into `<target>/fmu-embed`; the built file.
fn build_library(out_dir: &Path, fmu_crate: &Path) -> PathBuf {
    // OUT_DIR is <target>[/<triple>]/<profile>/build/<pkg>-<hash>/out.
    let target_dir = out_dir
        .ancestors()
        .find(|a| a.file_name().is_some_and(|n| n == "build"))
        .and_then(|build| build.parent())
        .and_then(|profile| profile.parent())
        .map(|t| t.join("fmu-embed"))
        .unwrap_or_else(|| out_dir.join("fmu-embed"));
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let target = std::env::var("TARGET").expect("cargo sets TARGET");
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release", "--lib", "--manifest-path"])
        .arg(fmu_crate.join("Cargo.toml"))
        .arg("--target")
        .arg(&target)
        .arg("--target-dir")
        .arg(&target_dir);
    // The outer build's wrappers (clippy, coverage) and flags are not this library's.
    for var in [
        "RUSTC_WORKSPACE_WRAPPER",
        "RUSTC_WRAPPER",
        "CARGO_ENCODED_RUSTFLAGS",
        "CLIPPY_ARGS",
        "CARGO_TARGET_DIR",
        "CARGO_BUILD_TARGET_DIR",
    ] {
        cmd.env_remove(var);
    }
    let status = cmd
        .status()
        .unwrap_or_else(|e| panic!("cannot run cargo to build the FMU library: {e}"));
    if !status.success() {
        panic!("building the FMU library (cargo build --release -p flexring-fmu) failed");
    }
    // The one file of the release folder that is the library (its name depends on the
    // platform: libflexring_fmu.so, flexring_fmu.dll, libflexring_fmu.dylib).
    let release = target_dir.join(&target).join("release");
    std::fs::read_dir(&release)
        .ok()
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| {
            let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            let ext = p.extension().and_then(|s| s.to_str()).unwrap_or("");
            stem.trim_start_matches("lib") == "flexring_fmu"
                && matches!(ext, "so" | "dll" | "dylib")
        })
        .unwrap_or_else(|| panic!("no FMU library was built in {}", release.display()))
}
