//! Honest fits: a fit that cannot be trusted says why and exits with status 3; a parameter
//! the records do not inform gets no standard error, alone; the records' pressures reach
//! the output file.

mod common;
use common::{flexring, stdout_of as ok, temp_dir};

use std::path::{Path, PathBuf};

/// A table2 strain record against angle, 3000 N at 10 km/h, with extra `signal` flags.
fn record(d: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let p = d.join(name);
    let mut a = vec![
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "table2",
        "--fz-n",
        "3000",
        "--speed-kmh",
        "10",
        "--sample-rate-hz",
        "1000",
        "--out",
        p.to_str().unwrap(),
    ];
    a.extend_from_slice(extra);
    ok(&flexring(&a));
    p
}

#[test]
fn a_fit_to_pure_noise_exits_3_with_warnings() {
    let d = temp_dir("honest-noise");
    let p = record(&d, "r.csv", &[]);
    // Keep the header and the angles, replace the strain by noise of the signal's size.
    let text = std::fs::read_to_string(&p).unwrap();
    let mut seed = 12345u64;
    let mut out = String::new();
    let mut header: Option<usize> = None;
    for line in text.lines() {
        if line.starts_with('#') {
            out.push_str(line);
        } else if let Some(c) = header {
            let mut f: Vec<String> = line.split(',').map(String::from).collect();
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            f[c] = format!("{:e}", 2e-3 * (u - 0.5));
            out.push_str(&f.join(","));
        } else {
            header = line.split(',').position(|c| c == "strain");
            out.push_str(line);
        }
        out.push('\n');
    }
    std::fs::write(&p, out).unwrap();
    let o = flexring(&[
        "fit",
        "--data",
        p.to_str().unwrap(),
        "--fit",
        "ei,k_w",
        "--format",
        "json",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("warning:") && err.contains("did not converge"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], false);
    assert!(!v["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn an_uninformed_parameter_alone_has_no_standard_error() {
    let d = temp_dir("honest-kx");
    // Free rolling: the longitudinal tread stiffness does nothing.
    let p = record(&d, "free.csv", &["--slip", "0"]);
    let o = flexring(&[
        "fit",
        "--data",
        p.to_str().unwrap(),
        "--preset",
        "table2",
        "--set",
        "ei=15",
        "--fit",
        "ei,k_w,k_x",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let se = v["std_errors"].as_object().unwrap();
    assert!(se["k_x"].is_null(), "{v}");
    for k in ["ei", "k_w"] {
        assert!(se[k].as_f64().is_some_and(f64::is_finite), "{k}: {v}");
    }
    let w = v["warnings"].to_string();
    assert!(w.contains("k_x") && w.contains("no information"), "{w}");
    assert_eq!(o.status.code(), Some(3));
}

#[test]
fn the_records_pressure_is_written_into_the_fitted_file() {
    let d = temp_dir("honest-p0");
    let p = record(&d, "p.csv", &["--set", "p0=210000"]);
    let toml = ok(&flexring(&[
        "fit",
        "--data",
        p.to_str().unwrap(),
        "--preset",
        "table2",
        "--fit",
        "k_w",
    ]));
    assert!(toml.contains("p0 = 210000"), "{toml}");
    assert!(toml.contains("the records' own pressure"), "{toml}");
    let e = flexring(&["fit", "--data", p.to_str().unwrap(), "--fit", "p0"]);
    let e = String::from_utf8_lossy(&e.stderr);
    assert!(e.contains("p0") && e.contains("own pressure"), "{e}");
}

#[test]
fn a_fit_uses_the_modes_the_records_were_made_with() {
    let d = temp_dir("honest-modes");
    let p = record(&d, "m30.csv", &["--modes", "30"]);
    let p = p.to_str().unwrap();
    let rmse = |extra: &[&str]| -> f64 {
        let mut a = vec![
            "fit", "--data", p, "--preset", "table2", "--set", "k_w=7e5", "--fit", "k_w",
            "--format", "json",
        ];
        a.extend_from_slice(extra);
        let v: serde_json::Value = serde_json::from_str(&ok(&flexring(&a))).unwrap();
        v["rmse"].as_f64().unwrap()
    };
    // Its `# modes=30` line: the fit's model is the signal's, to rounding.
    let own = rmse(&[]);
    let other = rmse(&["--modes", "121"]);
    assert!(own < 1e-12 && other > 1e-7, "{own} vs {other}");
}
