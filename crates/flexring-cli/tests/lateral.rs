//! `simulate --slip-angle-rad`: the lateral brush's summary keys and columns, ISO signs, the
//! out-of-plane keys through `--set`, and the errors that name what the user gave.

mod common;
use common::{flexring, stdout_of};

#[test]
fn simulate_with_a_slip_angle_reports_the_lateral_force() {
    let json = |alpha: &str, extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "simulate",
            "--slip-angle-rad",
            alpha,
            "--points",
            "16",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        serde_json::from_str(&stdout_of(&flexring(&args))).unwrap()
    };
    let v = json("0.03", &[]);
    let s = &v["summary"];
    let fy = s["fy_n"].as_f64().unwrap();
    assert!(fy < 0.0, "ISO: a positive slip angle gives Fy < 0: {fy}");
    assert!(s["mz_nm"].as_f64().unwrap() > 0.0);
    assert!(s["pneumatic_trail_m"].as_f64().unwrap() > 0.0);
    assert!(s["cornering_stiffness_n_per_rad"].as_f64().unwrap() > 0.0);
    assert_eq!(s["slip_angle_rad"].as_f64().unwrap(), 0.03);
    assert_eq!(v["u_m"].as_array().unwrap().len(), 16);
    assert_eq!(v["theta_rad"].as_array().unwrap().len(), 16);
    assert!(s["lateral_params"]["k_y"].as_f64().unwrap() > 0.0);
    // Odd in α.
    let m = json("-0.03", &[]);
    approx::assert_relative_eq!(
        m["summary"]["fy_n"].as_f64().unwrap(),
        -fy,
        max_relative = 1e-9
    );
    // A softer carcass (--set k_y) moves the patch more and lowers the cornering stiffness.
    let soft = json("0.03", &["--set", "k_y=5e4"]);
    assert!(
        soft["summary"]["cornering_stiffness_n_per_rad"]
            .as_f64()
            .unwrap()
            < s["cornering_stiffness_n_per_rad"].as_f64().unwrap()
    );
    assert_eq!(
        soft["summary"]["lateral_params"]["k_y"].as_f64().unwrap(),
        5e4
    );
    assert!(
        soft["summary"]["params_source"]
            .as_str()
            .unwrap()
            .contains("k_y=50000")
    );
    // Without a slip angle the output is as before.
    let plain: serde_json::Value = serde_json::from_str(&stdout_of(&flexring(&[
        "simulate", "--points", "4", "--format", "json",
    ])))
    .unwrap();
    assert!(plain.get("u_m").is_none() && plain["summary"].get("fy_n").is_none());
    // CSV: two more columns.
    let csv = stdout_of(&flexring(&[
        "simulate",
        "--slip-angle-rad",
        "0.01",
        "--points",
        "4",
    ]));
    assert!(
        csv.starts_with("phi_rad,w_m,v_m,strain,x_m,z_m,u_m,theta_rad\n"),
        "{csv}"
    );
}

#[test]
fn lateral_errors_name_what_was_given() {
    for (args, says) in [
        (
            &["simulate", "--slip-angle-rad", "0.1", "--set", "k_y=-1"][..],
            "`k_y` = -1",
        ),
        (
            &["simulate", "--slip-angle-rad", "2"],
            "`slip_angle_rad` = 2",
        ),
        (
            &["simulate", "--slip-angle-rad", "nan"],
            "`slip_angle_rad` = NaN",
        ),
        (
            &[
                "simulate",
                "--slip-angle-rad",
                "0.1",
                "--load",
                "concentrated",
            ],
            "distributed contact pressure",
        ),
    ] {
        let out = flexring(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

/// `signal --slip-angle-rad`: the gauge at a lateral offset adds its bending strain (half the
/// left-minus-right pair's), the accelerometer adds a_y_mps2, the record says how it was
/// made, and `estimate` still reads it (its in-plane channel).
#[test]
fn signal_with_a_slip_angle_records_the_lateral_channels() {
    let dir = common::temp_dir("lateral-signal");
    let base = [
        "signal",
        "--sensor",
        "strain",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "2000",
        "--revolutions",
        "3",
    ];
    let rows = |text: &str| -> Vec<Vec<f64>> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let plain = stdout_of(&flexring(&base));
    let mut args = base.to_vec();
    args.extend(["--slip-angle-rad", "0.03", "--sensor-offset-lat-m", "0.04"]);
    let lat = stdout_of(&flexring(&args));
    assert!(lat.contains("# slip_angle_rad=0.03") && lat.contains("# sensor_offset_lat_m=0.04"));
    assert!(
        lat.lines().any(|l| l == "t_s,phi_rad,strain,strain_diff"),
        "{}",
        &lat[..300]
    );
    let (p, l) = (rows(&plain), rows(&lat));
    assert_eq!(p.len(), l.len());
    let mut biggest = 0.0f64;
    for (a, b) in p.iter().zip(&l) {
        // The strain is the pair's mean: the in-plane strain, as without a slip angle.
        assert_eq!(b[2], a[2], "{a:?} {b:?}");
        biggest = biggest.max(b[3].abs());
    }
    assert!(biggest > 1e-5, "a lateral strain: {biggest}");
    // The accelerometer's lateral axis.
    let acc = stdout_of(&flexring(&[
        "signal",
        "--sensor",
        "accel",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "2000",
        "--slip-angle-rad",
        "0.03",
    ]));
    assert!(
        acc.lines()
            .any(|l| l == "t_s,phi_rad,a_r_mps2,a_t_mps2,a_y_mps2")
    );
    // The record reads back.
    let rec = dir.join("lateral.csv");
    std::fs::write(&rec, &lat).unwrap();
    let out = flexring(&[
        "estimate",
        "--input",
        rec.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `estimate` on a `signal` record with a lateral channel: every revolution's slip angle,
/// Fy and Mz beside its loads, in CSV and JSON, for the gauge pair (from its record line or
/// --sensor-offset-lat-m) and the accelerometer; what cannot be used is an error that says
/// so.
#[test]
fn estimate_reads_the_slip_angle_from_a_lateral_record() {
    let dir = common::temp_dir("lateral-estimate");
    let make = |sensor: &str, name: &str, extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec![
            "signal",
            "--sensor",
            sensor,
            "--preset",
            "int1",
            "--fz-n",
            "3000",
            "--speed-kmh",
            "60",
            "--sample-rate-hz",
            "10000",
            "--revolutions",
            "5",
            "--slip-angle-rad",
            "0.02",
            "--out",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = flexring(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        path
    };
    let pair = make(
        "strain",
        "pair.csv",
        &["--sensor-offset-lat-m", "0.04", "--noise", "5e-6"],
    );
    let accel = make("accel", "accel.csv", &["--noise", "0.5"]);
    let csv = stdout_of(&flexring(&["estimate", "--input", pair.to_str().unwrap()]));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
    let mut n = 0;
    for l in lines {
        let cells: Vec<&str> = l.split(',').collect();
        let get = |k: &str| cells[col(k)].parse::<f64>().unwrap();
        assert!((get("fz_n") - 3000.0).abs() < 15.0, "{l}");
        assert!((get("slip_angle_rad") - 0.02).abs() < 5e-4, "{l}");
        assert!((get("fy_n") + 911.7).abs() < 0.02 * 911.7, "{l}");
        assert!(get("mz_nm") > 0.0 && get("slip_angle_se_rad") > 0.0, "{l}");
        assert_eq!(cells[col("lateral_error")], "", "{l}");
        n += 1;
    }
    assert!(n >= 3, "{csv}");
    let json = stdout_of(&flexring(&[
        "estimate",
        "--input",
        accel.to_str().unwrap(),
        "--format",
        "json",
    ]));
    for l in json.lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let a = v["slip_angle_rad"].as_f64().unwrap();
        assert!((a - 0.02).abs() < 5e-4, "{l}");
        assert!(v["fy_n"].as_f64().unwrap() < 0.0 && v["lateral_rms"].as_f64().is_some());
    }
    // The pair's offset from the command line when the record has no line for it; errors.
    let bare = dir.join("bare.csv");
    let text = std::fs::read_to_string(&pair).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| !l.starts_with("# sensor_offset_lat_m="))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&bare, kept).unwrap();
    let (bare, accel) = (bare.to_str().unwrap(), accel.to_str().unwrap());
    let given = stdout_of(&flexring(&[
        "estimate",
        "--input",
        bare,
        "--sensor-offset-lat-m",
        "0.04",
    ]));
    assert_eq!(given, csv);
    for (args, says) in [
        (&["estimate", "--input", bare][..], "--sensor-offset-lat-m"),
        (
            &["estimate", "--input", bare, "--sensor-offset-lat-m=-0.04"],
            "offset is positive",
        ),
        (
            &[
                "estimate",
                "--input",
                accel,
                "--sensor-offset-lat-m",
                "0.04",
            ],
            "a_y_mps2",
        ),
    ] {
        let out = flexring(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `fit` on lateral records `signal` made: the out-of-plane keys come back from the gauge
/// pair's difference beside the strain (a stiffer lateral bending and foundation than
/// int1's derived keys; 2 µm/m noise), and the misfit of a record without its slip angle is
/// named.
#[test]
fn fit_recovers_the_out_of_plane_keys_from_signal_records() {
    let dir = common::temp_dir("lateral_fit");
    let mut data = vec![];
    for (fz, alpha) in [("1500", "0.01"), ("3000", "0.03"), ("4500", "-0.02")] {
        let path = dir.join(format!("r{fz}.csv"));
        let out = flexring(&[
            "signal",
            "--sensor",
            "strain",
            "--preset",
            "int1",
            "--set",
            "ei_lat=388.17",
            "--set",
            "k_y=390625",
            "--fz-n",
            fz,
            "--speed-kmh",
            "60",
            "--sample-rate-hz",
            "5000",
            "--slip-angle-rad",
            alpha,
            "--sensor-offset-lat-m",
            "0.04",
            "--noise",
            "2e-6",
            "--seed",
            "3",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", common::stderr_of_failure(&out));
        data.push(path.to_str().unwrap().to_string());
    }
    let mut args = vec![
        "fit",
        "--preset",
        "int1",
        "--set",
        "ei_lat=250",
        "--fit",
        "ei_lat,k_y,k_y_tread",
        "--format",
        "json",
    ];
    for d in &data {
        args.extend(["--data", d.as_str()]);
    }
    let v: serde_json::Value = serde_json::from_str(&stdout_of(&flexring(&args))).unwrap();
    assert_eq!(v["converged"], true, "{v}");
    let got = |k: &str| v["values"][k].as_f64().unwrap();
    // Truth: ei_lat 388.17, k_y 390625, k_y_tread int1's derived 3.0172e7.
    approx::assert_relative_eq!(got("ei_lat"), 388.17, max_relative = 2e-3);
    approx::assert_relative_eq!(got("k_y"), 390625.0, max_relative = 2e-3);
    approx::assert_relative_eq!(got("k_y_tread"), 3.0172414e7, max_relative = 2e-3);
    // Six records: each file's strain and its strain_diff.
    assert_eq!(v["records"].as_array().unwrap().len(), 6, "{v}");
    // A lateral column without the record's slip angle is refused by name.
    let bare = dir.join("bare.csv");
    let text = std::fs::read_to_string(&data[0]).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| !l.starts_with("# slip_angle_rad="))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&bare, kept).unwrap();
    let out = flexring(&[
        "fit",
        "--preset",
        "int1",
        "--fit",
        "ei_lat",
        "--data",
        bare.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = common::stderr_of_failure(&out);
    assert!(err.contains("slip_angle_rad"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
