//! Project tasks.
//!
//! ```text
//! cargo run -p xtask -- fmu --out DIR [--lib PATH]
//! ```
//!
//! builds the FMU library (`cargo build --release -p flexring-fmu`, unless `--lib` names a
//! built one) and writes `DIR/flexring_sensor.fmu` and `DIR/flexring_estimator.fmu` (FMI
//! 2.0), and the same two for FMI 3.0 in `DIR/fmi3/` (the library under
//! `binaries/x86_64-linux/` there): zips
//! with the `modelDescription.xml` made from the variable tables of `flexring_fmu::variables`
//! and the library under `binaries/<platform>/<model identifier>.<so|dll|dylib>` for the host
//! it runs on (linux64, win64 or darwin64; only linux64 is built and tested by CI).

mod zip;

use anyhow::{Context, Result, bail};
use flexring_fmu::{FmuKind, model_description, model_description_fmi3};
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("fmu") => fmu(&args[1..]),
        _ => bail!("usage: cargo run -p xtask -- fmu --out DIR [--lib PATH]"),
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn fmu(args: &[String]) -> Result<()> {
    let (mut out, mut lib) = (None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = it.next().map(PathBuf::from),
            "--lib" => lib = it.next().map(PathBuf::from),
            other => bail!("fmu: unknown argument `{other}` (--out DIR, --lib PATH)"),
        }
    }
    let out = out.context("fmu: give --out DIR")?;
    // The FMI platform folder and the library's file names on this host.
    // (FMI 2 folder, FMI 3 platform tuple, built library, extension).
    let (platform, tuple, built, ext) = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        ("linux64", "x86_64-linux", "libflexring_fmu.so", "so")
    } else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
        ("win64", "x86_64-windows", "flexring_fmu.dll", "dll")
    } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
        (
            "darwin64",
            "aarch64-darwin",
            "libflexring_fmu.dylib",
            "dylib",
        )
    } else if cfg!(target_os = "macos") {
        (
            "darwin64",
            "x86_64-darwin",
            "libflexring_fmu.dylib",
            "dylib",
        )
    } else {
        bail!("fmu: no FMI 2.0 platform folder for this host (linux64, win64, darwin64)");
    };
    let lib = match lib {
        Some(l) => l,
        None => {
            let root = workspace_root();
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let status = Command::new(cargo)
                .args(["build", "--release", "-p", "flexring-fmu"])
                .current_dir(&root)
                .status()
                .context("run cargo build -p flexring-fmu")?;
            if !status.success() {
                bail!("cargo build --release -p flexring-fmu failed");
            }
            let target = std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| root.join("target"));
            target.join("release").join(built)
        }
    };
    let binary = std::fs::read(&lib).with_context(|| format!("read {}", lib.display()))?;
    std::fs::create_dir_all(&out).with_context(|| format!("create {}", out.display()))?;
    let fmi3 = out.join("fmi3");
    std::fs::create_dir_all(&fmi3).with_context(|| format!("create {}", fmi3.display()))?;
    for kind in FmuKind::ALL {
        let id = kind.model_identifier();
        for (dir, xml, folder) in [
            (&out, model_description(kind), platform),
            (&fmi3, model_description_fmi3(kind), tuple),
        ] {
            let entries = [
                ("modelDescription.xml".to_string(), xml.as_bytes()),
                (format!("binaries/{folder}/{id}.{ext}"), binary.as_slice()),
            ];
            let bytes = zip::stored(&entries);
            let path = dir.join(format!("{id}.fmu"));
            // Atomically: a temporary file in the same folder, then a rename.
            let tmp = dir.join(format!(".{id}.fmu.tmp"));
            std::fs::write(&tmp, &bytes).with_context(|| format!("write {}", tmp.display()))?;
            std::fs::rename(&tmp, &path)
                .with_context(|| format!("rename to {}", path.display()))?;
            println!(
                "{} ({} bytes, GUID {})",
                path.display(),
                bytes.len(),
                kind.guid()
            );
        }
    }
    Ok(())
}
