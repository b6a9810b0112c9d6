//! `flexring signal` end to end.

mod common;
use common::flexring;

fn ok(args: &[&str]) -> (String, String) {
    let out = flexring(args);
    assert!(
        out.status.success(),
        "flexring {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Data rows (after the `#` conditions and the header) as numbers.
fn rows(csv: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn csv_columns_per_sensor() {
    for (sensor, header) in [
        ("strain", "t_s,phi_rad,strain"),
        ("laser", "t_s,phi_rad,dz_m"),
        ("accel", "t_s,phi_rad,a_r_mps2,a_t_mps2"),
    ] {
        let (csv, _) = ok(&[
            "signal",
            "--sensor",
            sensor,
            "--speed-kmh",
            "60",
            "--sample-rate-hz",
            "10000",
        ]);
        assert!(csv.starts_with("# signal="), "{sensor}: conditions first");
        assert!(csv.contains("# fz_n=3000.0") && csv.contains("# speed_kmh=60.0"));
        let (h, r) = rows(&csv);
        assert_eq!(h, header);
        // 10 kHz at 60 km/h on Table 2: 1131 samples per revolution.
        assert_eq!(r.len(), 1131, "{sensor}");
        approx::assert_relative_eq!(r[1][0] - r[0][0], 1e-4, max_relative = 1e-9);
    }
}

#[test]
fn strain_signal_matches_simulate_at_the_same_angles() {
    // Fixed-frame angles -pi + 2 pi j / 360 are passed at t_j = j / (360 f_rev).
    let speed_kmh = 36.0;
    let period = 2.0 * std::f64::consts::PI * 0.3 / 10.0;
    let fs = 360.0 / period;
    let (sig, _) = ok(&[
        "signal",
        "--sensor",
        "strain",
        "--speed-kmh",
        &speed_kmh.to_string(),
        "--sample-rate-hz",
        &fs.to_string(),
    ]);
    // Both take the same default modes (the converged rule).
    let (sim, _) = ok(&["simulate", "--speed-kmh", "36"]);
    let (_, s) = rows(&sig);
    let (_, m) = rows(&sim);
    assert_eq!(s.len(), 360);
    let scale = m.iter().fold(0.0f64, |a, r| a.max(r[3].abs()));
    for j in 0..360 {
        assert!(
            (s[j][2] - m[j][3]).abs() < 1e-9 * scale,
            "j {j}: {} vs {}",
            s[j][2],
            m[j][3]
        );
    }
}

#[test]
fn json_has_arrays_summary_and_features() {
    // The features' contact length is calibrated on the paper's parabola (its strain minima
    // sit at the patch edges); the unilateral contact's lie 10-15 % outside them.
    let (text, _) = ok(&[
        "signal",
        "--load",
        "distributed",
        "--sensor",
        "strain",
        "--preset",
        "int1",
        "--fz-n",
        "1000",
        "--speed-kmh",
        "30",
        "--sample-rate-hz",
        "10000",
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    let n = j["t_s"].as_array().unwrap().len();
    assert_eq!(j["strain"].as_array().unwrap().len(), n);
    assert_eq!(j["phi_rad"].as_array().unwrap().len(), n);
    assert_eq!(j["summary"]["fz_n"], 1000.0);
    let f = &j["features"];
    for key in [
        "entry_t_s",
        "exit_t_s",
        "entry_angle_rad",
        "exit_angle_rad",
        "contact_length_m",
        "peak_strain",
    ] {
        assert!(f[key].is_number(), "features.{key}");
    }
    let lc = f["contact_length_m"].as_f64().unwrap();
    let model = j["summary"]["contact_length_m"].as_f64().unwrap();
    assert!(
        (lc - model).abs() < 0.05 * model,
        "features {lc} vs model {model}"
    );
    let (acc, _) = ok(&[
        "signal",
        "--sensor",
        "accel",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_str(&acc).unwrap();
    assert!(j["features"]["peak_to_peak_a_r_mps2"].as_f64().unwrap() > 100.0);
}

#[test]
fn noise_seed_quantize_and_features_flag() {
    let base = [
        "signal",
        "--sensor",
        "strain",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
    ];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        ok(&a)
    };
    let (clean, _) = with(&[]);
    let (n1, _) = with(&["--noise", "1e-4", "--seed", "3"]);
    let (n2, _) = with(&["--noise", "1e-4", "--seed", "3"]);
    let (n3, _) = with(&["--noise", "1e-4", "--seed", "4"]);
    assert_eq!(n1, n2, "same seed, same noise");
    assert_ne!(n1, n3);
    let (_, c) = rows(&clean);
    let (_, r) = rows(&n1);
    let d: Vec<f64> = c.iter().zip(&r).map(|(a, b)| b[2] - a[2]).collect();
    let std = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    assert!((std - 1e-4).abs() < 0.1e-4, "noise std {std}");
    let (q, _) = with(&["--quantize", "1e-4"]);
    let (_, r) = rows(&q);
    assert!(
        r.iter()
            .all(|row| ((row[2] / 1e-4) - (row[2] / 1e-4).round()).abs() < 1e-6)
    );
    let (_, err) = with(&["--features"]);
    let f: serde_json::Value = serde_json::from_str(err.lines().last().unwrap()).unwrap();
    assert!(f["contact_length_m"].as_f64().unwrap() > 0.1);
}

#[test]
fn plot_and_bad_input() {
    let dir = std::env::temp_dir().join(format!("flexring-signal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("acc.png");
    ok(&[
        "signal",
        "--sensor",
        "accel",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--gravity",
        "--plot",
        png.to_str().unwrap(),
        "--out",
        dir.join("a.csv").to_str().unwrap(),
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    std::fs::remove_dir_all(&dir).ok();
    for (args, needle) in [
        (vec!["--sample-rate-hz", "0"], "sample_rate_hz"),
        (vec!["--sample-rate-hz", "-100"], "sample_rate_hz"),
        // (The default unilateral patch is 93 mm long; the paper's parabola's is 187 mm.)
        (vec!["--sample-rate-hz", "300"], "use at least 1438 Hz"),
        (vec!["--sample-rate-hz", "1e4", "--fz-n", "-3"], "fz_n"),
        (
            vec!["--sample-rate-hz", "1e4", "--revolutions", "0"],
            "revolutions",
        ),
        (vec!["--sample-rate-hz", "1e4", "--noise", "-1"], "noise"),
        (
            vec!["--sample-rate-hz", "1e4", "--quantize", "0"],
            "quantis",
        ),
    ] {
        let mut a = vec!["signal", "--sensor", "strain", "--speed-kmh", "60"];
        a.extend(args.iter());
        let out = flexring(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{a:?}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{a:?}: {err}"
        );
    }
    // Without a speed, the error says which option gives it; with speed 0, that it must be
    // positive.
    let out = flexring(&["signal", "--sensor", "laser", "--sample-rate-hz", "1e4"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("give --speed-kmh"),
        "{err}"
    );
    let out = flexring(&[
        "signal",
        "--sensor",
        "laser",
        "--sample-rate-hz",
        "1e4",
        "--speed-kmh",
        "0",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("positive rolling speed"),
        "{err}"
    );
}

#[test]
fn features_of_a_measured_file() {
    let dir = std::env::temp_dir().join(format!("flexring-features-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rec = dir.join("s.csv");
    let (_, err) = ok(&[
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "int1",
        "--fz-n",
        "1000",
        "--speed-kmh",
        "30",
        "--sample-rate-hz",
        "10000",
        "--revolutions",
        "2.5",
        "--mount-angle-rad",
        "1.0",
        "--features",
        "--format",
        "csv",
        "--out",
        rec.to_str().unwrap(),
    ]);
    let from_signal: serde_json::Value = serde_json::from_str(err.lines().last().unwrap()).unwrap();
    // The same file as a bare measurement: time and strain only, speed on the command line.
    let text = std::fs::read_to_string(&rec).unwrap();
    let bare: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            format!("{},{}\n", f[0], f[2])
        })
        .collect();
    let measured = dir.join("measured.csv");
    std::fs::write(&measured, bare).unwrap();
    let (out, _) = ok(&[
        "features",
        "--preset",
        "int1",
        "--input",
        measured.to_str().unwrap(),
        "--speed-kmh",
        "30",
    ]);
    let f: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (a, b) = (
        f["contact_length_m"].as_f64().unwrap(),
        from_signal["contact_length_m"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 0.02 * b, "{a} vs {b}");
    assert!(
        f["entry_angle_rad"].as_f64().unwrap() < 0.0 && f["exit_angle_rad"].as_f64().unwrap() > 0.0
    );
    assert!(f["peak_strain"].as_f64().unwrap() > 0.0);
    // Without a speed it says so.
    let o = flexring(&[
        "features",
        "--preset",
        "int1",
        "--input",
        measured.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("speed"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
