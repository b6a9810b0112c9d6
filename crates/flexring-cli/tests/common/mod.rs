//! What the end-to-end tests of the `flexring` binary share.
#![allow(dead_code)] // each test crate uses its part

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the binary with `args`.
pub fn flexring(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexring"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The standard output of a run that must succeed (its standard error otherwise).
pub fn stdout_of(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).expect("UTF-8 output")
}

/// The standard error of a run that must fail.
pub fn stderr_of_failure(o: &Output) -> String {
    assert!(!o.status.success(), "expected a failure");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty folder for one test: `flexring-<name>-<pid>` in the system's temp folder.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexring-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A copy of the record `src` without its lines that start with `prefix`, written to
/// `dst` (what a record looks like without some of its header).
pub fn copy_without(src: &std::path::Path, dst: &std::path::Path, prefix: &str) {
    let text = std::fs::read_to_string(src).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| !l.starts_with(prefix))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(dst, kept).unwrap();
}

/// Makes an INT1 strain record with `flexring signal` (1500 N, 60 km/h, 10 kHz, noise
/// 2e-5) into `out`, with `extra` arguments (revolutions, slip, seed, ...).
pub fn int1_strain_record(out: &std::path::Path, extra: &[&str]) {
    let mut args = vec![
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "int1",
        "--fz-n",
        "1500",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--noise",
        "2e-5",
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    stdout_of(&flexring(&args));
}
