//! `flexring sweep` end to end: CSV rows against `flexring simulate` for their case, the
//! documented order, a case table, and clean refusals of bad arguments and tables. (The
//! Parquet files, signals, thread counts, Ctrl-C and Dask are checked from Python with
//! pyarrow: tests/python/test_sweep.py.)

mod common;
use common::{flexring, stderr_of_failure, stdout_of, temp_dir};

/// Standard output and error of a run that must succeed.
fn run(args: &[&str]) -> (String, String) {
    let out = flexring(args);
    (
        stdout_of(&out),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Standard error of a run that must fail cleanly (no panic).
fn fails(args: &[&str]) -> String {
    let err = stderr_of_failure(&flexring(args));
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// The CSV's rows as maps of column to cell.
fn rows(csv: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.splitn(header.len(), ',').map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn csv_rows_equal_simulate_in_the_documented_order() {
    let (out, err) = run(&[
        "sweep",
        "--grid",
        "fz_n=1000,4000",
        "--grid",
        "slip=-0.1,0.05",
        "--modes",
        "40",
    ]);
    assert!(err.contains("4 cases (0 error rows)"), "{err}");
    let r = rows(&out);
    let order: Vec<(&str, &str)> = r
        .iter()
        .map(|m| (m["fz_n"].as_str(), m["slip"].as_str()))
        .collect();
    assert_eq!(
        order,
        [
            ("1000.0", "-0.1"),
            ("1000.0", "0.05"),
            ("4000.0", "-0.1"),
            ("4000.0", "0.05")
        ]
    );
    for m in &r {
        let (json, _) = run(&[
            "simulate", "--fz-n", &m["fz_n"], "--slip", &m["slip"], "--modes", "40", "--format",
            "json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        for key in [
            "fx_n",
            "rim_lowering_m",
            "contact_length_m",
            "patch_trail_rad",
        ] {
            let a: f64 = m[key].parse().unwrap();
            let b = v["summary"][key].as_f64().unwrap();
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{key}: {a} vs {b}");
        }
        assert_eq!(m["modes"], "40");
    }
}

#[test]
fn a_case_table_and_a_target_force() {
    let dir = temp_dir("sweep-cases");
    let cases = dir.join("cases.csv");
    std::fs::write(
        &cases,
        "preset,fz_n,fx_n\ntable2,3000,-800\nint2,2000,500\n",
    )
    .unwrap();
    let (out, _) = run(&["sweep", "--cases", cases.to_str().unwrap(), "--modes", "30"]);
    let r = rows(&out);
    assert_eq!(r.len(), 2);
    assert_eq!(r[1]["preset"], "int2");
    for (m, target) in r.iter().zip([-800.0, 500.0]) {
        let fx: f64 = m["fx_n"].parse().unwrap();
        assert!((fx - target).abs() < 1e-6 * target.abs(), "{fx}");
        assert!(m["slip"].parse::<f64>().unwrap() * target > 0.0);
    }
    std::fs::write(&cases, "fz_n,nope\n3000,1\n").unwrap();
    let err = fails(&["sweep", "--cases", cases.to_str().unwrap()]);
    assert!(err.contains("nope") && err.contains("cases.csv"), "{err}");
    std::fs::write(&cases, "fz_n\n3000\nabc\n").unwrap();
    let err = fails(&["sweep", "--cases", cases.to_str().unwrap()]);
    assert!(err.contains("cases.csv:3") && err.contains("abc"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_are_refused_cleanly() {
    for (args, says) in [
        (vec!["--grid", "fz_n=1:2"], "start:stop:count"),
        (vec!["--grid", "k_q=1"], "k_q"),
        (vec!["--grid", "slip=0", "--grid", "fx_n=0"], "not both"),
        (vec!["--grid", "fz_n=1", "--grid", "fz_n=2"], "twice"),
        (vec!["--format", "parquet"], "--out"),
        (vec!["--signal", "strain"], "--format parquet"),
        (
            vec!["--sample-rate-hz", "-1", "--features"],
            "sample_rate_hz",
        ),
    ] {
        let mut a = vec!["sweep"];
        a.extend(args);
        let err = fails(&a);
        assert!(err.contains(says), "{a:?}: {err}");
    }
}

#[test]
fn a_plot_has_one_curve_per_combination_of_the_other_axes() {
    let dir = temp_dir("sweep-plot");
    let svg = dir.join("fx.svg");
    run(&[
        "sweep",
        "--grid",
        "fz_n=1000,3000",
        "--grid",
        "slip=-0.2:0.2:9",
        "--modes",
        "30",
        "--plot",
        svg.to_str().unwrap(),
        "--out",
        dir.join("fx.csv").to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("fz_n=1000") && text.contains("fz_n=3000"));
    let png = dir.join("x.png");
    let p = png.to_str().unwrap();
    for (args, says) in [
        (
            vec![
                "--grid",
                "fz_n=1:4:4",
                "--grid",
                "slip=0:1:13",
                "--plot-x",
                "fz_n",
            ],
            "13 curves",
        ),
        (vec!["--grid", "slip=0,1", "--plot-x", "p0"], "--plot-x p0"),
        (
            vec!["--grid", "slip=0,1", "--plot-y", "nope"],
            "--plot-y nope",
        ),
    ] {
        let mut a = vec!["sweep", "--plot", p];
        a.extend(args);
        let err = fails(&a);
        assert!(err.contains(says), "{a:?}: {err}");
    }
    assert!(!png.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--threads` is checked by the rule every interface uses (`flexring::rules::THREADS`).
#[test]
fn threads_outside_the_rule_are_refused() {
    for t in ["0", "1025"] {
        let e = stderr_of_failure(&flexring(&["sweep", "--grid", "fz_n=1000", "--threads", t]));
        assert!(e.contains("threads") && e.contains("1024"), "{e}");
    }
}

/// The hidden temporary files beside `out`.
#[cfg(unix)]
fn temporaries(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

/// SIGTERM and SIGINT leave nothing unfinished (#24, item 8): the first stops the sweep
/// after its cases in progress and finishes the Parquet file with them, status 143 (or 130);
/// a second stops at once and removes the temporary file, which a killed sweep left behind
/// (12 MB), so the destination keeps what it had.
#[cfg(unix)]
#[test]
fn a_signal_finishes_or_removes_the_output_and_says_so() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let d = temp_dir("sweep-signal");
    for (signals, want) in [
        (&["-TERM"][..], 143),
        (&["-INT"][..], 130),
        (&["-TERM", "-TERM"][..], 143),
    ] {
        let out = d.join("x.parquet");
        let _ = std::fs::remove_file(&out);
        let mut child = Command::new(env!("CARGO_BIN_EXE_flexring"))
            .args([
                "sweep",
                "--grid",
                "fz_n=500:5000:1000000",
                "--grid",
                "slip=-0.1,0.1",
                "--threads",
                "1",
                // A short chunk for one signal (it finishes the chunk), a long one for two
                // (the second must come while the first chunk is under way).
                "--chunk-size",
                if signals.len() == 1 {
                    "4096"
                } else {
                    "1000000"
                },
                "--out",
            ])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait for the write to be under way.
        let start = Instant::now();
        while temporaries(&d).is_empty() && start.elapsed() < Duration::from_secs(60) {
            if let Some(status) = child.try_wait().unwrap() {
                let mut err = String::new();
                std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).ok();
                panic!("the sweep ended before writing: {status}: {err}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(!temporaries(&d).is_empty(), "no temporary file appeared");
        std::thread::sleep(Duration::from_millis(300));
        for s in signals {
            Command::new("kill")
                .args([*s, &child.id().to_string()])
                .status()
                .unwrap();
            std::thread::sleep(Duration::from_millis(50));
        }
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(want), "{signals:?}: {err}");
        assert!(
            temporaries(&d).is_empty(),
            "{signals:?}: {:?}",
            temporaries(&d)
        );
        if signals.len() == 1 {
            // A valid partial file: fewer rows than cases, read back by the case reader's
            // Parquet path.
            let bytes = std::fs::read(&out).unwrap();
            assert_eq!(&bytes[..4], b"PAR1", "{signals:?}");
            assert_eq!(&bytes[bytes.len() - 4..], b"PAR1", "{signals:?}: no footer");
            assert!(
                err.contains("interrupted:") && err.contains("holds them"),
                "{err}"
            );
        } else {
            assert!(!out.exists(), "a second signal leaves no partial file");
            assert!(err.contains("removed 1 unfinished file"), "{err}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A command that cannot stop half-way (`figures`, writing its files one by one) ends at the
/// first SIGTERM with status 143, removing the file it was writing (#24, item 8).
#[cfg(unix)]
#[test]
fn a_signal_stops_a_command_and_leaves_no_unfinished_file() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let d = temp_dir("figures-signal");
    let out = d.join("figs");
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexring"))
        .args(["figures", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !out.is_dir() || std::fs::read_dir(&out).unwrap().count() < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no figure written"
        );
        assert!(child.try_wait().unwrap().is_none(), "figures ended first");
        std::thread::sleep(Duration::from_millis(5));
    }
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
    let _ = std::fs::remove_dir_all(&d);
}
