//! Files as people have them: a semicolon CSV with a byte-order mark, CRLF, quoted headers,
//! `Time [ms]` and `Strain [ue]` columns and an extra column, and a Parquet copy, give the
//! same estimates and features as the plain file `flexring signal` writes.

mod common;
use common::{flexring, stdout_of, temp_dir};

fn numbers(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').filter_map(|f| f.parse::<f64>().ok()).collect())
        .collect()
}

fn close(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    assert!(!a.is_empty(), "{what}");
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.len(), y.len(), "{what}");
        for (u, v) in x.iter().zip(y) {
            assert!(
                (u - v).abs() <= 1e-6 * u.abs().max(1e-9),
                "{what}: {x:?} vs {y:?}"
            );
        }
    }
}

#[test]
fn odd_csv_and_parquet_give_the_plain_files_estimates_and_features() {
    let d = temp_dir("files");
    let plain = d.join("plain.csv");
    let pq = d.join("copy.parquet");
    for out in [&plain, &pq] {
        common::int1_strain_record(
            out,
            &["--slip", "-0.05", "--revolutions", "6.3", "--seed", "9"],
        );
    }
    // The odd copy: BOM, CRLF, semicolons, quoted headers with units, ms and µε, a
    // decimal comma, an extra column.
    let text = std::fs::read_to_string(&plain).unwrap();
    let mut odd = String::from("\u{feff}");
    for l in text.lines() {
        if l.starts_with('#') {
            odd.push_str(l);
        } else if l.starts_with("t_s") {
            odd.push_str("\"Time [ms]\";\"Strain [ue]\";\"Temperature [C]\"");
        } else {
            let f: Vec<&str> = l.split(',').collect();
            let t: f64 = f[0].parse().unwrap();
            let y: f64 = f[2].parse().unwrap();
            odd.push_str(&format!("{};{};21,5", t * 1e3, y * 1e6).replace('.', ","));
        }
        odd.push_str("\r\n");
    }
    let oddp = d.join("odd.csv");
    std::fs::write(&oddp, odd).unwrap();
    let est = |p: &std::path::Path| {
        let o = flexring(&["estimate", "--input", p.to_str().unwrap()]);
        (
            stdout_of(&o),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (a, _) = est(&plain);
    let (b, note) = est(&oddp);
    let (c, _) = est(&pq);
    assert!(
        note.contains("ignoring column(s) Temperature [C]"),
        "{note}"
    );
    let (a, b, c) = (numbers(&a), numbers(&b), numbers(&c));
    assert!(a.len() >= 4);
    close(&a, &b, "odd CSV");
    close(&a, &c, "Parquet");
    // The features read the same.
    let feat = |p: &std::path::Path| {
        stdout_of(&flexring(&[
            "features",
            "--input",
            p.to_str().unwrap(),
            "--format",
            "csv",
        ]))
    };
    close(
        &numbers(&feat(&plain)),
        &numbers(&feat(&oddp)),
        "features, odd CSV",
    );
    close(
        &numbers(&feat(&plain)),
        &numbers(&feat(&pq)),
        "features, Parquet",
    );
    // Units and columns given on the command line instead of in brackets.
    let named = d.join("named.csv");
    let text = std::fs::read_to_string(&oddp)
        .unwrap()
        .replace("\"Time [ms]\";\"Strain [ue]\"", "zeit;dehnung");
    std::fs::write(&named, text).unwrap();
    let o = flexring(&[
        "estimate",
        "--input",
        named.to_str().unwrap(),
        "--time-column",
        "zeit",
        "--time-unit",
        "ms",
        "--signal-column",
        "dehnung",
        "--signal-unit",
        "ue",
        "--sensor",
        "strain",
    ]);
    close(&a, &numbers(&stdout_of(&o)), "named columns");
    // Without the sensor, a custom column is an error that says what to give.
    let o = flexring(&[
        "estimate",
        "--input",
        named.to_str().unwrap(),
        "--time-column",
        "zeit",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--signal-column"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// A record with the wheel's speed (`speed_kmh`) or angle (`wheel_angle_rad`) per sample: on
/// a 40 → 100 km/h ramp every revolution within 2 %, unflagged, the first revolution (whose
/// window starts at the record's first passage) estimated too.
#[test]
fn a_speed_or_wheel_angle_column_gives_the_revolutions_their_angle() {
    let d = temp_dir("files-speed");
    let p = flexring::Preset::Int1.params();
    let fs = 10_000.0;
    let kmh = |t: f64| 40.0 + 20.0 * t.clamp(0.0, 3.0);
    let y = flexring::sensor::record::strain_record(&p, 1500.0, kmh, 3.0, fs, 0.01).unwrap();
    let angle = flexring::sensor::record::wheel_angle(p.radius, &kmh, 3.0, fs);
    for (column, holes) in [
        ("speed_kmh", false),
        ("wheel_angle_rad", false),
        ("speed_kmh", true),
        ("wheel_angle_rad", true),
    ] {
        // flexring::sensor::record::strain_record is the paper's model: the record says so.
        let mut text = format!(
            "# params=int1\n# load=distributed\n# sample_rate_hz=10000\nt_s,strain,{column}\n"
        );
        for (j, v) in y.iter().enumerate() {
            let t = j as f64 / fs;
            // With holes: a NaN cell every 997 rows (#24 item 18: every revolution was an
            // error), which costs no revolution.
            let extra = if holes && j % 997 == 500 {
                f64::NAN
            } else if column == "speed_kmh" {
                kmh(t)
            } else {
                angle[j]
            };
            text.push_str(&format!("{t:?},{v:?},{extra:?}\n"));
        }
        let f = d.join(format!("{column}-{holes}.csv"));
        std::fs::write(&f, text).unwrap();
        let o = flexring(&[
            "estimate",
            "--input",
            f.to_str().unwrap(),
            "--patch-modes",
            "120",
        ]);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(
            err.contains("took their angle from the patch passages"),
            holes,
            "{err}"
        );
        let out = stdout_of(&o);
        let rows = numbers(&out);
        assert!(rows.len() >= 38, "{column}: {out}");
        for (r, line) in rows.iter().zip(out.lines().skip(1)) {
            assert!((r[2] - 1500.0).abs() < 0.02 * 1500.0, "{column}: {line}");
            assert!(line.ends_with(",ok,"), "{column}: {line}");
        }
    }
    std::fs::remove_dir_all(&d).ok();
}
