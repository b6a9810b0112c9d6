//! `flexring fit` end to end: round trip through `flexring signal` records, outputs, and bad
//! data that must name the file and the line.

mod common;
use common::flexring;

use std::path::{Path, PathBuf};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexring-fit-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn signal(out: &Path, args: &[&str]) {
    let mut a = vec![
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "int1",
        "--modes",
        "30",
        "--out",
        out.to_str().unwrap(),
    ];
    a.extend_from_slice(args);
    let o = flexring(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn fit_recovers_int1_from_signal_records_and_writes_loadable_toml() {
    let d = dir("roundtrip");
    let (r1, r2) = (d.join("r1.csv"), d.join("r2.csv"));
    signal(
        &r1,
        &[
            "--fz-n",
            "500",
            "--speed-kmh",
            "10",
            "--sample-rate-hz",
            "2000",
        ],
    );
    signal(
        &r2,
        &[
            "--fz-n",
            "1000",
            "--speed-kmh",
            "30",
            "--sample-rate-hz",
            "6000",
        ],
    );
    let toml = d.join("fitted.toml");
    let plot = d.join("fit.svg");
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--set",
        "ei=0.039",
        "--set",
        "k_w=350000",
        "--set",
        "k_v=130000",
        "--data",
        r1.to_str().unwrap(),
        "--data",
        r2.to_str().unwrap(),
        "--fit",
        "ei,k_w,k_v",
        "--out",
        toml.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The TOML loads as a parameter file and holds the truth.
    let o = flexring(&["params", "--params", toml.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&toml).unwrap();
    let value = |key: &str| -> f64 {
        text.lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .and_then(|l| l.split('=').nth(1))
            .and_then(|v| v.split('#').next())
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    for (k, t) in [("ei", 0.03), ("k_w", 5e5), ("k_v", 1e5)] {
        assert!(((value(k) - t) / t).abs() < 5e-3, "{k} = {}", value(k));
    }
    assert!(std::fs::read_to_string(&plot).unwrap().contains("residual"));
    // The JSON report has the documented keys.
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--set",
        "k_w=400000",
        "--data",
        r1.to_str().unwrap(),
        "--fit",
        "k_w",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "params",
        "std_errors",
        "correlation",
        "rmse",
        "records",
        "iterations",
        "evaluations",
        "time_ms",
        "stop_reason",
    ] {
        assert!(!j[key].is_null(), "{key}");
    }
    assert_eq!(
        j["params"].as_object().unwrap().len(),
        flexring::params::KEYS.len()
    );
    assert!(j["std_errors"]["k_w"].is_number());
    assert_eq!(j["records"][0]["name"], r1.to_str().unwrap());
    assert!(j["records"][0]["rmse"].as_f64().unwrap() < 1e-9);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn conditions_can_be_given_on_the_command_line() {
    let d = dir("cond");
    let r = d.join("bare.csv");
    signal(
        &r,
        &[
            "--fz-n",
            "800",
            "--speed-kmh",
            "20",
            "--sample-rate-hz",
            "3000",
        ],
    );
    // Strip the condition lines: the file alone no longer says Fz.
    common::copy_without(&r, &r, "#");
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--data",
        r.to_str().unwrap(),
        "--fit",
        "k_w",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("fz_n"), "{err}");
    let arg = format!("{}:fz_n=800,speed_kmh=20", r.display());
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--set",
        "k_w=450000",
        "--data",
        &arg,
        "--fit",
        "k_w",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((j["params"]["k_w"].as_f64().unwrap() - 5e5).abs() < 1e3);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_data_names_the_file_and_the_line() {
    let d = dir("bad");
    let good: String = (0..40)
        .map(|i| {
            format!(
                "{},{}\n",
                -3.0 + 0.15 * i as f64,
                1e-4 * (i as f64 * 0.3).sin()
            )
        })
        .collect();
    let cases: Vec<(&str, String, String)> = vec![
        (
            "nan.csv",
            format!("# fz_n=500\nphi_rad,strain\n{}-0.1,NaN\n", &good[..]),
            "nan.csv:43".into(),
        ),
        (
            "empty.csv",
            String::new(),
            "empty.csv:0: empty record".into(),
        ),
        (
            "nohead.csv",
            "# fz_n=500\nphi_rad,strain\n".into(),
            "empty record".into(),
        ),
        (
            "unsorted.csv",
            format!("# fz_n=500\nphi_rad,strain\n0.5,1e-4\n0.2,1e-4\n{good}"),
            "unsorted.csv:4: unsorted or duplicated".into(),
        ),
        (
            "dup.csv",
            format!(
                "# fz_n=500\nphi_rad,strain\n{}{}",
                "0.1,1e-4\n", "0.1,2e-4\n"
            ),
            "dup.csv:4: unsorted or duplicated".into(),
        ),
        (
            "short.csv",
            "# fz_n=500\nphi_rad,strain\n0.1,1e-4\n0.2,1e-4\n0.3,2e-4\n".into(),
            "short.csv:0: record too short".into(),
        ),
        (
            "text.csv",
            format!("# fz_n=500\nphi_rad,strain\n0.1,abc\n{good}"),
            "text.csv:3: `abc`".into(),
        ),
        (
            "fields.csv",
            format!("# fz_n=500\nphi_rad,strain\n0.1,1e-4,7\n{good}"),
            "fields.csv:3: 3 fields".into(),
        ),
        (
            "cond.csv",
            format!("# fz_n=500\n# tyre=summer\nphi_rad,strain\n{good}"),
            "cond.csv:2: unknown condition `tyre`".into(),
        ),
    ];
    for (name, text, needle) in cases {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let o = flexring(&[
            "fit",
            "--modes",
            "30",
            "--preset",
            "int1",
            "--data",
            p.to_str().unwrap(),
            "--fit",
            "k_w",
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name} should fail");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(err.contains(&needle), "{name}: `{needle}` not in {err}");
    }
    // A parameter that does not exist.
    let p = d.join("ok.csv");
    std::fs::write(&p, format!("# fz_n=500\nphi_rad,strain\n{good}")).unwrap();
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--data",
        p.to_str().unwrap(),
        "--fit",
        "k_w,stiffness",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("stiffness"), "{err}");
    // A file that does not exist.
    let o = flexring(&[
        "fit",
        "--modes",
        "30",
        "--preset",
        "int1",
        "--data",
        "/nonexistent.csv",
        "--fit",
        "k_w",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent.csv"));
    std::fs::remove_dir_all(&d).ok();
}
