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
    // A point's error names its line; values that cannot be are refused.
    let e = fit("d.csv", "mode,natural_frequency_hz\n2,80\n3,-5\n");
    assert!(e.contains("d.csv:3") && e.contains("positive"), "{e}");
    let e = fit("e.csv", "fz_n,deflection_m\n500,0.004\n700,0\n");
    assert!(e.contains("e.csv:3") && e.contains("positive"), "{e}");
    let e = fit("f.csv", "mode,natural_frequency_hz\n2,80\n80,90\n");
    assert!(e.contains("f.csv") && e.contains("mode"), "{e}");
    // A header alone has no points; a load condition belongs to slip curves only.
    let e = fit("g.csv", "fz_n,deflection_m\n");
    assert!(e.contains("no points"), "{e}");
    let e = fit("h.csv", "# fz_n=1500\nfz_n,deflection_m\n500,0.004\n");
    assert!(e.contains("slip curve"), "{e}");
    // An override that contradicts the sheet's condition is refused, naming both.
    let p = d.join("i.csv");
    std::fs::write(&p, "# fz_n=1500\nslip,fx_n\n0.01,100\n0.02,200\n").unwrap();
    let e = stderr_of_failure(&flexring(&[
        "fit",
        "--preset",
        "int1",
        "--fit",
        "k_x",
        "--data",
        &format!("{}:fz_n=3000", p.display()),
    ]));
    assert!(e.contains("fz_n=3000") && e.contains("fz_n=1500"), "{e}");
    // Decimal commas, with semicolons.
    let p = d.join("j.csv");
    std::fs::write(&p, "slip;fx_n\n0,01;100,5\n0,02;200,5\n").unwrap();
    let o = flexring(&[
        "fit",
        "--preset",
        "int1",
        "--fit",
        "k_x",
        "--data",
        &format!("{}:fz_n=1500", p.display()),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("not a finite number"), "{err}");
}

/// A lab-only fit has no overall RMS in one unit: it says so rather than print 0.
#[test]
fn a_lab_only_fit_reports_its_sheets_rmse() {
    let d = temp_dir("lab_only");
    let p = d.join("s.csv");
    std::fs::write(
        &p,
        "slip,fx_n\n-0.02,-300\n-0.01,-150\n0.01,150\n0.02,300\n",
    )
    .unwrap();
    let o = flexring(&[
        "fit",
        "--preset",
        "int1",
        "--fit",
        "k_x",
        "--data",
        &format!("{}:fz_n=1500", p.display()),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("lab sheets only") && !err.contains("overall rmse 0"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn characterize_refuses_a_dangling_link_where_a_sheet_goes() {
    let d = temp_dir("lab_link");
    std::os::unix::fs::symlink(d.join("nowhere.csv"), d.join("deflection.csv")).unwrap();
    let e = stderr_of_failure(&flexring(&[
        "characterize",
        "--preset",
        "int1",
        "--out-dir",
        d.to_str().unwrap(),
    ]));
    assert!(e.contains("deflection.csv") && e.contains("exists"), "{e}");
    assert!(!d.join("nowhere.csv").exists());
}
