//! #25, item 10: `flexring characterize` and the lab sheets `flexring fit` reads: the round
//! trip (a tire's sheets fitted back from a start 20-40 % off, within 1 %), the sheets'
//! documented columns, and the errors of a bad sheet.

mod common;
use common::{flexring, stderr_of_failure, stdout_of, temp_dir};

const SHEETS: [&str; 4] = ["deflection", "footprint", "modes", "slip_curve"];

#[test]
fn characterize_then_fit_gives_back_the_tire_within_1_percent() {
    let d = temp_dir("lab_round_trip");
    let o = flexring(&[
        "characterize",
        "--preset",
        "int1",
        "--fz-n",
        "1500",
        "--format",
        "json",
        "--out-dir",
        d.to_str().unwrap(),
    ]);
    let c: serde_json::Value = serde_json::from_str(&stdout_of(&o)).unwrap();
    assert!(
        c["vertical_stiffness_n_per_m"].as_f64().unwrap() > 1e4,
        "{c}"
    );
    let header = |s: &str| {
        let t = std::fs::read_to_string(d.join(format!("{s}.csv"))).unwrap();
        t.lines().find(|l| !l.starts_with('#')).unwrap().to_string()
    };
    assert_eq!(header("deflection"), "fz_n,deflection_m");
    assert_eq!(header("footprint"), "fz_n,p0_pa,contact_length_m");
    assert_eq!(header("modes"), "mode,natural_frequency_hz");
    assert_eq!(header("slip_curve"), "slip,fx_n");
    let mut args: Vec<String> = [
        "fit",
        "--preset",
        "int1",
        "--set",
        "ei=0.039",
        "--set",
        "k_w=4e5",
        "--set",
        "k_v=1.2e5",
        "--set",
        "k_x=3.8e5",
        "--fit",
        "ei,k_w,k_v,k_x",
        "--format",
        "json",
    ]
    .map(String::from)
    .to_vec();
    for s in SHEETS {
        args.push("--data".into());
        args.push(d.join(format!("{s}.csv")).display().to_string());
    }
    let o = flexring(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let r: serde_json::Value = serde_json::from_str(&stdout_of(&o)).unwrap();
    assert_eq!(r["converged"], true, "{r}");
    for (k, truth) in [("ei", 0.03), ("k_w", 5e5), ("k_v", 1e5), ("k_x", 5.43e5)] {
        let v = r["values"][k].as_f64().unwrap();
        assert!((v - truth).abs() < 0.01 * truth, "{k}: {v} for {truth}");
    }
    // The sheets are never replaced.
    let o = flexring(&[
        "characterize",
        "--preset",
        "int1",
        "--out-dir",
        d.to_str().unwrap(),
    ]);
    assert!(stderr_of_failure(&o).contains("exists"));
}

#[test]
fn a_bad_lab_sheet_is_an_error_naming_its_line() {
    let d = temp_dir("lab_bad");
    let fit = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        stderr_of_failure(&flexring(&[
            "fit",
            "--preset",
            "int1",
            "--fit",
            "k_x",
            "--data",
            p.to_str().unwrap(),
        ]))
    };
    let e = fit("a.csv", "fz_n,deflection_m\n500,0.004\n700,x\n");
    assert!(e.contains("a.csv:3") && e.contains("`x`"), "{e}");
    let e = fit("b.csv", "slip,fx_n\n0.01,100\n0.02,200\n");
    assert!(e.contains("fz_n"), "{e}");
    let e = fit("c.csv", "mode,natural_frequency_hz\n-1,50\n");
    assert!(e.contains("mode"), "{e}");
    // An override gives the load, as `--data FILE:key=value` gives a record's conditions.
    let p = d.join("b.csv");
    let o = flexring(&[
        "fit",
        "--preset",
        "int1",
        "--fit",
        "k_x",
        "--data",
        &format!("{}:fz_n=1500", p.display()),
    ]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("needs its load"));
}
