//! `flexring estimate` on the faults of real streams and bad input: each test is named after
//! a defect of the hardening issue and failed before its fix.

mod common;
use common::{flexring, stderr_of_failure, stdout_of, temp_dir};

/// A 40-revolution INT1 strain record at 60 km/h and 1 % noise (the reproduction).
fn record(d: &std::path::Path) -> (std::path::PathBuf, String) {
    let p = d.join("r.csv");
    common::int1_strain_record(&p, &["--revolutions", "40"]);
    let text = std::fs::read_to_string(&p).unwrap();
    (p, text)
}

/// The CSV rows of an estimate run: (flags column, Fz).
fn rows(out: &str) -> Vec<(String, f64)> {
    out.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[10].to_string(), c[2].parse().unwrap_or(f64::NAN))
        })
        .collect()
}

fn with_lines(text: &str, f: impl Fn(usize, &str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| f(i + 1, l) + "\n")
        .collect()
}

#[test]
fn one_glitch_in_the_first_seconds_does_not_lose_the_record() {
    let d = temp_dir("hard-glitch");
    let (p, text) = record(&d);
    // One strain value on line ~5010 set to 0.006 (some 2.5 times the peak).
    let glitched = with_lines(&text, |n, l| {
        if n == 5010 {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},{},0.006", c[0], c[1])
        } else {
            l.to_string()
        }
    });
    std::fs::write(&p, glitched).unwrap();
    let r = rows(&stdout_of(&flexring(&[
        "estimate",
        "--input",
        p.to_str().unwrap(),
    ])));
    assert!(r.len() >= 36, "{r:?}");
    let ok = r
        .iter()
        .filter(|(f, fz)| f == "ok" && (fz - 1500.0).abs() < 30.0)
        .count();
    assert!(ok >= r.len() - 2, "{r:?}");
    assert!(r.iter().any(|(f, _)| f.contains("glitch")), "{r:?}");
}

#[test]
fn a_standstill_before_rolling_does_not_capture_the_detector() {
    let d = temp_dir("hard-still");
    let (p, text) = record(&d);
    // 3 s of zeros (and noise) before the rolling starts: the times shift by 3 s.
    let mut out = String::new();
    let mut rows_seen = false;
    for l in text.lines() {
        if l.starts_with('#') || l.starts_with('t') {
            out.push_str(l);
            out.push('\n');
            if l.starts_with('t') {
                for j in 0..30_000 {
                    let noise = 2e-5 * (((j * 7919) % 1000) as f64 / 500.0 - 1.0);
                    out.push_str(&format!("{:?},0,{noise:?}\n", j as f64 * 1e-4));
                }
            }
            continue;
        }
        rows_seen = true;
        let c: Vec<&str> = l.split(',').collect();
        let t: f64 = c[0].parse().unwrap();
        out.push_str(&format!("{:?},{},{}\n", t + 3.0, c[1], c[2]));
    }
    assert!(rows_seen);
    std::fs::write(&p, out).unwrap();
    let r = rows(&stdout_of(&flexring(&[
        "estimate",
        "--input",
        p.to_str().unwrap(),
    ])));
    let ok = r
        .iter()
        .filter(|(f, fz)| f == "ok" && (fz - 1500.0).abs() < 30.0)
        .count();
    assert!(ok >= 35, "{ok} ok: {r:?}");
}

/// A flat signal ends with exit status 1 and says so (before: quadratic time, growing
/// memory, no output). Its time and memory at 1 M and 10 M rows are measured in
/// BENCHMARKS.md (a timed test would measure the machine).
#[test]
fn a_flat_signal_ends_with_exit_1() {
    let d = temp_dir("hard-flat");
    let p = d.join("flat.csv");
    let mut text = String::from("# params=int1\nt_s,strain\n");
    for j in 0..200_000 {
        text.push_str(&format!("{:?},0.0001\n", j as f64 * 1e-4));
    }
    std::fs::write(&p, text).unwrap();
    let o = flexring(&["estimate", "--input", p.to_str().unwrap()]);
    let err = stderr_of_failure(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("no revolution estimated"), "{err}");
}

#[test]
fn one_malformed_line_costs_only_its_revolution() {
    let d = temp_dir("hard-line");
    let (p, text) = record(&d);
    let bad = with_lines(&text, |n, l| {
        if n == 20_000 {
            "0.19,garbage".into()
        } else {
            l.to_string()
        }
    });
    std::fs::write(&p, bad).unwrap();
    let o = flexring(&["estimate", "--input", p.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    let r = rows(&stdout_of(&o));
    assert!(err.contains(":20000:") && err.contains("skipped"), "{err}");
    assert!(r.len() >= 36, "{r:?}");
    let flagged: Vec<&(String, f64)> = r.iter().filter(|(f, _)| f != "ok").collect();
    assert_eq!(flagged.len(), 1, "{r:?}");
    assert!(flagged[0].0.contains("parse_error"), "{flagged:?}");
    assert!(err.contains("1 unreadable line"), "{err}");
}

/// Estimates `text` (written to `d/name`) with `args`; the rows and the summary line.
fn estimate_text(
    d: &std::path::Path,
    name: &str,
    text: &str,
    args: &[&str],
) -> (Vec<(String, f64)>, String) {
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    let mut argv = vec!["estimate", "--input", p.to_str().unwrap()];
    argv.extend(args);
    let o = flexring(&argv);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    (rows(&stdout_of(&o)), err)
}

#[test]
fn a_duplicated_or_backward_time_costs_only_its_revolution() {
    let d = temp_dir("hard-time");
    let (_, text) = record(&d);
    let (clean, _) = estimate_text(&d, "clean.csv", &text, &[]);
    assert!(clean.iter().all(|(f, _)| f == "ok"), "{clean:?}");
    let duplicated = with_lines(&text, |n, l| {
        if n == 5000 {
            format!("{l}\n{l}")
        } else {
            l.to_string()
        }
    });
    let backward = with_lines(&text, |n, l| {
        if n == 6000 {
            format!("0.1,0.0,1e-4\n{l}")
        } else {
            l.to_string()
        }
    });
    for (name, text) in [("dup.csv", duplicated), ("back.csv", backward)] {
        let (r, err) = estimate_text(&d, name, &text, &[]);
        assert_eq!(r.len(), clean.len(), "{name}: {err}");
        let flagged: Vec<_> = r.iter().filter(|(f, _)| f != "ok").collect();
        assert_eq!(flagged.len(), 1, "{name}: {r:?}");
        assert_eq!(flagged[0].0, "parse_error", "{name}");
        // The others are estimated as on the clean record.
        for ((f, a), (_, b)) in r.iter().zip(&clean) {
            if f == "ok" {
                assert_eq!(a, b, "{name}");
            }
        }
    }
}

#[test]
fn times_rounded_coarser_than_the_samples_are_a_quantised_clock() {
    let d = temp_dir("hard-quantised");
    let (_, text) = record(&d);
    let (clean, _) = estimate_text(&d, "clean.csv", &text, &[]);
    // Milliseconds at 10 kHz: ten rows share each time.
    let ms = with_lines(&text, |_, l| match l.split_once(',') {
        Some((t, rest)) if t.parse::<f64>().is_ok() => {
            format!("{:.3},{rest}", t.parse::<f64>().unwrap())
        }
        _ => l.to_string(),
    });
    let (r, err) = estimate_text(&d, "ms.csv", &ms, &[]);
    assert_eq!(r.len(), clean.len(), "{err}");
    assert!(r.iter().all(|(f, _)| f == "ok"), "{r:?}");
    for ((_, a), (_, b)) in r.iter().zip(&clean) {
        assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
    }
    // Without the record's rate line the rate must be given.
    let bare = ms.replace("# sample_rate_hz=10000.0\n", "");
    let p = d.join("bare.csv");
    std::fs::write(&p, &bare).unwrap();
    let err = stderr_of_failure(&flexring(&["estimate", "--input", p.to_str().unwrap()]));
    assert!(err.contains("--sample-rate-hz"), "{err}");
    let (r, _) = estimate_text(&d, "bare.csv", &bare, &["--sample-rate-hz", "10000"]);
    assert_eq!(r.len(), clean.len());
    assert!(r.iter().all(|(f, _)| f == "ok"), "{r:?}");
}

#[test]
fn one_overlong_line_is_one_parse_error_and_the_stream_goes_on() {
    let d = temp_dir("hard-long");
    let (_, text) = record(&d);
    let (clean, _) = estimate_text(&d, "clean.csv", &text, &[]);
    let nul = "\0".repeat(2_000_000);
    let long = with_lines(&text, |n, l| {
        if n == 3000 {
            format!("{nul}\n{l}")
        } else {
            l.to_string()
        }
    });
    let (r, err) = estimate_text(&d, "long.csv", &long, &[]);
    assert_eq!(r.len(), clean.len(), "{err}");
    assert!(err.contains("1 unreadable line"), "{err}");
    assert!(err.contains("longer than 1048576 bytes"), "{err}");
    let flagged: Vec<_> = r.iter().filter(|(f, _)| f != "ok").collect();
    assert_eq!(flagged.len(), 1, "{r:?}");
    assert_eq!(flagged[0].0, "parse_error");
}

#[test]
fn no_revolution_is_exit_1_with_a_summary() {
    let d = temp_dir("hard-empty");
    for (name, text) in [
        ("empty.csv", ""),
        ("header.csv", "# params=int1\nt_s,strain\n"),
        ("one.csv", "# params=int1\nt_s,strain\n0,1e-4\n"),
        ("constant.csv", &{
            let mut s = String::from("# params=int1\nt_s,strain\n");
            for j in 0..50_000 {
                s.push_str(&format!("{:?},1e-4\n", j as f64 * 1e-4));
            }
            s
        }),
    ] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let o = flexring(&["estimate", "--input", p.to_str().unwrap()]);
        let err = stderr_of_failure(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

#[test]
fn the_sample_rate_is_checked_against_the_times() {
    let d = temp_dir("hard-rate");
    let (p, text) = record(&d);
    let p = p.to_str().unwrap();
    for bad in ["NaN", "inf", "0", "-1"] {
        let arg = format!("--sample-rate-hz={bad}");
        let err = stderr_of_failure(&flexring(&["estimate", "--input", p, &arg]));
        assert!(err.contains("sample"), "{bad}: {err}");
    }
    let err = stderr_of_failure(&flexring(&[
        "estimate",
        "--input",
        p,
        "--sample-rate-hz",
        "5000",
    ]));
    assert!(err.contains("step by"), "{err}");
    // An irregular first step no longer doubles every time.
    let q = d.join("irregular.csv");
    let shifted = with_lines(&text, |_, l| {
        if l.starts_with("0.0,") {
            l.replacen("0.0,", "-0.0001,", 1)
        } else {
            l.to_string()
        }
    });
    std::fs::write(&q, shifted.replace("# sample_rate_hz=10000.0\n", "")).unwrap();
    let good = stdout_of(&flexring(&["estimate", "--input", p]));
    let irr = stdout_of(&flexring(&["estimate", "--input", q.to_str().unwrap()]));
    let t = |s: &str| -> Vec<f64> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    };
    let (a, b) = (t(&good), t(&irr));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-3, "{x} vs {y}");
    }
}

#[test]
fn a_vanishing_stiffness_is_an_error_not_nan_output() {
    for args in [
        vec!["simulate", "--set", "k_v=1e-170"],
        vec![
            "simulate",
            "--set",
            "k_v=1e-170",
            "--patch-half-angle-rad",
            "0.3",
        ],
        vec!["modes", "--set", "k_v=1e-170"],
    ] {
        let o = flexring(&args);
        let err = stderr_of_failure(&o);
        assert!(err.contains("mode n = 0 is singular"), "{args:?}: {err}");
        assert!(
            !String::from_utf8_lossy(&o.stdout).contains("NaN"),
            "{args:?}"
        );
    }
}

#[test]
fn estimate_with_one_mode_or_an_overflowing_signal_is_no_ok_estimate() {
    let d = temp_dir("hard-modes");
    let (p, text) = record(&d);
    let err = stderr_of_failure(&flexring(&[
        "estimate",
        "--input",
        p.to_str().unwrap(),
        "--modes",
        "1",
    ]));
    assert!(err.contains("at least 4 harmonics"), "{err}");
    // The signal scaled by 1e300: no `ok` line with an infinite rms.
    let huge = with_lines(&text, |_, l| {
        if l.starts_with('#') || l.starts_with('t') {
            l.to_string()
        } else {
            let c: Vec<&str> = l.split(',').collect();
            let y: f64 = c[2].parse().unwrap();
            format!("{},{},{:e}", c[0], c[1], y * 1e300)
        }
    });
    std::fs::write(&p, huge).unwrap();
    let o = flexring(&["estimate", "--input", p.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    for l in out.lines().skip(1) {
        assert!(!l.ends_with(",ok,") || !l.contains("inf"), "{l}");
    }
}

#[test]
fn reads_are_bounded_and_errors_name_the_place() {
    // A parameter file without end, and a record without line ends.
    let err = stderr_of_failure(&flexring(&["simulate", "--params", "/dev/zero"]));
    assert!(err.contains("larger than the 1048576 bytes"), "{err}");
    let err = stderr_of_failure(&flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        "/dev/zero",
    ]));
    assert!(err.contains("a line longer than 1048576 bytes"), "{err}");
    // A condition given twice.
    let d = temp_dir("hard-cond");
    let p = d.join("twice.csv");
    let mut text = String::from("# fz_n=500\n# fz_n=600\nt_s,strain\n");
    for j in 0..20 {
        text.push_str(&format!("{},1e-4\n", j as f64 * 1e-3));
    }
    std::fs::write(&p, text).unwrap();
    let err = stderr_of_failure(&flexring(&[
        "features",
        "--preset",
        "int1",
        "--speed-kmh",
        "30",
        "--input",
        p.to_str().unwrap(),
    ]));
    assert!(
        err.contains("twice.csv:2") && err.contains("given twice"),
        "{err}"
    );
}

#[test]
fn options_out_of_range_and_clashing_outputs_are_refused() {
    for args in [
        vec!["bench", "--samples", "18446744073709551615"],
        vec!["bench", "--samples", "0"],
        vec!["fit", "--starts", "0", "--data", "x.csv", "--fit", "ei"],
        vec!["fit", "--starts", "1000", "--data", "x.csv", "--fit", "ei"],
        vec!["simulate", "--out", "same.png", "--plot", "same.png"],
    ] {
        let o = flexring(&args);
        let err = stderr_of_failure(&o);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(
            o.status.code(),
            if args[0] == "simulate" {
                Some(1)
            } else {
                Some(2)
            },
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_failed_plot_leaves_the_old_file() {
    let d = temp_dir("hard-atomic");
    let p = d.join("plot.png");
    std::fs::write(&p, b"old").unwrap();
    // A plot into a folder that does not exist fails before anything is written; a plot of
    // a run that fails leaves the old file too.
    let o = flexring(&["simulate", "--fz-n", "-5", "--plot", p.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read(&p).unwrap(), b"old");
    // A good plot replaces it whole, and no temporary file is left.
    stdout_of(&flexring(&["simulate", "--plot", p.to_str().unwrap()]));
    assert!(std::fs::read(&p).unwrap().starts_with(b"\x89PNG"));
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn record_conditions_out_of_range_name_the_file_and_line_and_long_values_are_quoted() {
    let d = temp_dir("hard-cond-range");
    for (cond, needle) in [
        ("# fz_n=0", ":1: condition `fz_n`"),
        ("# speed_kmh=1e300", ":1: condition `speed_kmh`"),
    ] {
        let p = d.join("c.csv");
        let mut text = format!("{cond}\n# fz_n_placeholder=1\nt_s,strain\n").replace(
            "# fz_n_placeholder=1\n",
            if cond.contains("fz_n") {
                ""
            } else {
                "# fz_n=500\n"
            },
        );
        for j in 0..20 {
            text.push_str(&format!("{},1e-4\n", j as f64 * 1e-3));
        }
        std::fs::write(&p, text).unwrap();
        let err = stderr_of_failure(&flexring(&[
            "fit",
            "--preset",
            "int1",
            "--data",
            p.to_str().unwrap(),
            "--fit",
            "ei",
        ]));
        assert!(err.contains(needle), "{cond}: {err}");
        assert!(!err.contains("000000000000"), "{cond}: {err}");
    }
    let long = format!("k_w={}", "x".repeat(100_000));
    let err = stderr_of_failure(&flexring(&["simulate", "--set", &long]));
    assert!(err.len() < 1000, "{} bytes", err.len());
}

#[test]
fn a_zero_signal_names_its_file() {
    let d = temp_dir("hard-zero");
    let p = d.join("z.csv");
    let mut text = String::from("# fz_n=500\n# speed_kmh=30\nt_s,strain\n");
    for j in 0..2000 {
        text.push_str(&format!("{},0\n", j as f64 * 1e-4));
    }
    std::fs::write(&p, text).unwrap();
    let err = stderr_of_failure(&flexring(&[
        "fit",
        "--preset",
        "int1",
        "--data",
        p.to_str().unwrap(),
        "--fit",
        "ei",
    ]));
    assert!(err.contains("z.csv") && err.contains("constant"), "{err}");
}

/// A closed standard output (`>&-`) is an error; a redirection to /dev/null and a reader
/// that stops early (`| head`) are not.
#[test]
fn a_closed_stdout_is_an_error() {
    let bin = env!("CARGO_BIN_EXE_flexring");
    let run = |script: &str| {
        std::process::Command::new("sh")
            .args(["-c", script, "sh", bin])
            .output()
            .unwrap()
    };
    let o = run("\"$1\" simulate --modes 30 >&-");
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("standard output is closed"));
    assert!(
        run("\"$1\" simulate --modes 30 > /dev/null")
            .status
            .success()
    );
    let o = run("\"$1\" simulate --modes 30 | head -1 > /dev/null; exit ${PIPESTATUS:-0}");
    assert!(o.status.success());
}

/// `signal` refuses gravity for a sensor that does not read it (#24, item 19): `estimate`
/// refused the records it wrote.
#[test]
fn signal_refuses_gravity_for_a_strain_gauge() {
    let e = stderr_of_failure(&flexring(&[
        "signal",
        "--sensor",
        "strain",
        "--gravity",
        "--revolutions",
        "1",
        "--sample-rate-hz",
        "5000",
        "--speed-kmh",
        "40",
    ]));
    assert!(
        e.contains("gravity is read by the accelerometer only"),
        "{e}"
    );
    let ok = flexring(&[
        "signal",
        "--sensor",
        "accel",
        "--gravity",
        "--revolutions",
        "1",
        "--sample-rate-hz",
        "5000",
        "--speed-kmh",
        "40",
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

/// Numbers outside the model's range are errors naming the culprit, not results (#24, items
/// 14-16 and 21): infinite modal coefficients, an overflowing quantisation, a rim lowering
/// beyond the linear theory, features at a speed the record does not have, a vanishing patch.
#[test]
fn out_of_range_outputs_are_errors_naming_their_cause() {
    let d = temp_dir("hardening-range");
    let rec = d.join("r.csv");
    common::int1_strain_record(&rec, &["--revolutions", "2"]);
    // Without its speed line, so that --speed-kmh gives the speed (a record's own speed and
    // another on the command line conflict).
    let norate = d.join("s.csv");
    common::copy_without(&rec, &norate, "# speed_kmh=");
    let r = norate.to_str().unwrap();
    for (args, says) in [
        (&["modes", "--set", "ei=1e300"][..], "k_n_n_per_m2"),
        (&["simulate", "--set", "radius=1e300"], "overflows"),
        (
            &["modes", "--set", "rho_a=1e-300", "--format", "json"],
            "natural_frequency_hz",
        ),
        (
            &[
                "signal",
                "--sensor",
                "strain",
                "--sample-rate-hz",
                "5000",
                "--speed-kmh",
                "40",
                "--quantize",
                "1e-320",
            ],
            "quantisation step",
        ),
        (
            &["simulate", "--load", "concentrated", "--fz-n", "150000"],
            "linear ring theory",
        ),
        (
            &["features", "--input", r, "--speed-kmh", "1e-9"],
            "not one revolution",
        ),
        (
            &["estimate", "--input", r, "--min-speed-kmh", "0.001"],
            "raise min_speed_kmh",
        ),
        (
            &[
                "simulate",
                "--load",
                "distributed",
                "--patch-half-angle-rad",
                "1e-300",
            ],
            "patch_half_angle_rad",
        ),
    ] {
        let e = stderr_of_failure(&flexring(args));
        assert!(e.contains(says), "{args:?}: {e}");
        assert!(!e.contains("`load case`"), "{args:?}: {e}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A record's `# params=` may name a preset, or a file beside the record, unless
/// --trust-record-params (#24, item 20): `# params=/etc/passwd` was read and its first line
/// echoed. And a record made from a tire file names its whole tire, so it needs no file.
#[test]
fn a_records_tire_line_reads_no_file_outside_its_folder() {
    let d = temp_dir("hardening-params");
    let tire = d.join("mine.toml");
    std::fs::write(
        &tire,
        stdout_of(&flexring(&[
            "params",
            "--preset",
            "int1",
            "--set",
            "k_w=5.5e5",
        ])),
    )
    .unwrap();
    let rec = d.join("r.csv");
    stdout_of(&flexring(&[
        "signal",
        "--sensor",
        "strain",
        "--params",
        tire.to_str().unwrap(),
        "--fz-n",
        "1500",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--revolutions",
        "3",
        "--out",
        rec.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&rec).unwrap();
    let line = text.lines().find(|l| l.starts_with("# params=")).unwrap();
    assert!(
        line.starts_with("# params=table2 b=") && line.contains("k_w=550000.0"),
        "{line}"
    );
    // The record needs no file: the tire file gone, estimate reads the record's tire.
    std::fs::remove_file(&tire).unwrap();
    let out = stdout_of(&flexring(&["estimate", "--input", rec.to_str().unwrap()]));
    assert!(out.lines().count() >= 2, "{out}");
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with("# params="))
        .map(|l| format!("{l}\n"))
        .collect();
    let secret = d.join("secret.txt");
    std::fs::write(&secret, "root:x:0:0:secret line\n").unwrap();
    for (source, says) in [
        (secret.to_str().unwrap().to_string(), "plain relative path"),
        ("../secret.txt".to_string(), "plain relative path"),
        ("secret.txt".to_string(), "not valid TOML"),
    ] {
        let r = d.join("bad.csv");
        std::fs::write(&r, format!("# params={source}\n{body}")).unwrap();
        let e = stderr_of_failure(&flexring(&["estimate", "--input", r.to_str().unwrap()]));
        assert!(e.contains(says), "{source}: {e}");
        assert!(!e.contains("root:x"), "{source}: the file is echoed: {e}");
    }
    // Trusted, a TOML file anywhere is read.
    std::fs::write(&tire, stdout_of(&flexring(&["params", "--preset", "int1"]))).unwrap();
    let r = d.join("trusted.csv");
    std::fs::write(&r, format!("# params={}\n{body}", tire.display())).unwrap();
    let e = stderr_of_failure(&flexring(&["estimate", "--input", r.to_str().unwrap()]));
    assert!(e.contains("--trust-record-params"), "{e}");
    let o = flexring(&[
        "estimate",
        "--input",
        r.to_str().unwrap(),
        "--trust-record-params",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&d);
}

/// A record's condition and a command-line override that disagree are refused (#24, item
/// 11): `fit --data r.csv:fz_n=700` on a `# fz_n=500` record fitted ei = 0.47 (true 0.03) and
/// said converged. The same value is no conflict; a fit that does not fit says so.
#[test]
fn a_record_and_the_command_line_that_disagree_are_refused() {
    let d = temp_dir("hardening-conflict");
    let rec = d.join("r.csv");
    common::int1_strain_record(&rec, &["--revolutions", "2"]);
    let r = rec.to_str().unwrap();
    let e = stderr_of_failure(&flexring(&[
        "fit",
        "--data",
        &format!("{r}:fz_n=700"),
        "--fit",
        "ei",
    ]));
    assert!(
        e.contains("fz_n=1500") && e.contains("fz_n=700") && e.contains("conflict"),
        "{e}"
    );
    let o = flexring(&[
        "fit",
        "--data",
        &format!("{r}:fz_n=1500"),
        "--fit",
        "ei",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["converged"], true, "{j}");
    assert!(
        j["stop_reason"]
            .as_str()
            .unwrap()
            .chars()
            .all(|c| c.is_ascii_lowercase() || c == '_'),
        "{j}"
    );
    // A record without its load line, given a wrong load: the fit cannot fit it, and says so.
    let noload = d.join("n.csv");
    common::copy_without(&rec, &noload, "# fz_n=");
    let o = flexring(&[
        "fit",
        "--data",
        &format!("{}:fz_n=700", noload.display()),
        "--fit",
        "ei",
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["converged"], false, "{j}");
    assert!(j["warnings"].to_string().contains("is not fitted"), "{j}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A plot that cannot be made fails before --out is written (#24, item 21): the output
/// already there is left as it was.
#[test]
fn a_plot_that_cannot_be_made_leaves_out_untouched() {
    let d = temp_dir("hardening-plot");
    let out = d.join("o.csv");
    let nodir = d.join("missing").join("p.svg");
    for args in [
        vec!["simulate", "--modes", "30", "--load-steps", "100"],
        vec![
            "signal",
            "--sensor",
            "strain",
            "--sample-rate-hz",
            "5000",
            "--speed-kmh",
            "40",
        ],
    ] {
        std::fs::write(&out, "mine\n").unwrap();
        let mut a = args.clone();
        a.extend([
            "--out",
            out.to_str().unwrap(),
            "--plot",
            nodir.to_str().unwrap(),
        ]);
        let e = stderr_of_failure(&flexring(&a));
        assert!(e.contains("does not exist"), "{args:?}: {e}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine\n", "{args:?}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
