//! `flexring estimate` end to end, on records made by `flexring signal`.

mod common;
use common::flexring;

use std::io::Write;
use std::process::{Command, Stdio};

fn record(dir: &std::path::Path, name: &str, extra: &[&str]) -> std::path::PathBuf {
    let p = dir.join(name);
    let mut a = vec![
        "--slip",
        "-0.08",
        "--revolutions",
        "7.3",
        "--mount-angle-rad",
        "0.7",
        "--seed",
        "3",
    ];
    a.extend_from_slice(extra);
    common::int1_strain_record(&p, &a);
    p
}

fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn one_line_per_revolution_from_a_file_and_from_stdin() {
    let dir = std::env::temp_dir().join(format!("flexring-est-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = record(&dir, "long.csv", &[]);
    let o = flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        p.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "rev,t_s,fz_n,fz_se_n,fx_n,fx_se_n,slip,contact_length_m,rim_lowering_m,rms,flags,error"
    );
    let r = rows(&text);
    assert!(r.len() >= 5, "{text}");
    // The record's own Fx (its `# fx_n=` line).
    let truth: f64 = std::fs::read_to_string(&p)
        .unwrap()
        .lines()
        .find_map(|l| l.strip_prefix("# fx_n="))
        .unwrap()
        .parse()
        .unwrap();
    assert!(truth < -100.0, "braking: {truth}");
    for row in &r {
        let fz: f64 = row[2].parse().unwrap();
        let fx: f64 = row[4].parse().unwrap();
        assert!((fz - 1500.0).abs() < 0.02 * 1500.0, "{row:?}");
        assert!((fx - truth).abs() < 0.03 * 1500.0, "{row:?} vs {truth}");
        assert_eq!(row[10], "ok");
    }
    // The same record streamed on stdin, without the speed.
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexring"))
        .args(["estimate", "--preset", "int1", "--format", "json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let data = std::fs::read(&p).unwrap();
    child.stdin.take().unwrap().write_all(&data).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), r.len());
    assert!(
        lines
            .iter()
            .all(|j| (j["speed_kmh"].as_f64().unwrap() - 60.0).abs() < 0.18)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_bad_revolution_is_flagged_and_the_stream_goes_on() {
    let dir = std::env::temp_dir().join(format!("flexring-est-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = record(&dir, "long.csv", &[]);
    // Clip the third revolution's patch passage (a saturated gauge).
    let text = std::fs::read_to_string(&p).unwrap();
    let mut out = String::new();
    for l in text.lines() {
        if l.starts_with('#') || l.starts_with('t') {
            out.push_str(l);
        } else {
            let f: Vec<&str> = l.split(',').collect();
            let (t, y): (f64, f64) = (f[0].parse().unwrap(), f[2].parse().unwrap());
            let y = if (0.24..0.26).contains(&t) {
                y.min(8e-4)
            } else {
                y
            };
            out.push_str(&format!("{t},{},{y}", f[1]));
        }
        out.push('\n');
    }
    std::fs::write(&p, out).unwrap();
    let o = flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        p.to_str().unwrap(),
        "--speed-kmh",
        "60",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = rows(&String::from_utf8(o.stdout).unwrap());
    assert!(r.len() >= 5);
    let flagged: Vec<&Vec<String>> = r.iter().filter(|row| row[10] != "ok").collect();
    assert_eq!(flagged.len(), 1, "{r:?}");
    assert!(flagged[0][10].contains("clipped"), "{:?}", flagged[0]);
    // Errors in the input are named.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t_s,temperature\n0.0,1\n").unwrap();
    let o = flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        bad.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("bad.csv:1") && err.contains("signal column"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_record_made_with_gravity_is_estimated_with_it() {
    let dir = common::temp_dir("est-gravity");
    let p = dir.join("accel.csv");
    let o = flexring(&[
        "signal",
        "--sensor",
        "accel",
        "--preset",
        "int1",
        "--fz-n",
        "1500",
        "--speed-kmh",
        "30",
        "--sample-rate-hz",
        "10000",
        "--revolutions",
        "5.3",
        "--gravity",
        "--noise",
        "0.5",
        "--out",
        p.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Its `# gravity=true` line turns gravity on; without the line, --gravity does.
    let q = dir.join("bare.csv");
    common::copy_without(&p, &q, "# gravity");
    let (p, q) = (p.to_str().unwrap(), q.to_str().unwrap());
    for (args, misfit) in [
        (vec!["estimate", "--input", p], false),
        (vec!["estimate", "--input", q, "--gravity"], false),
        (vec!["estimate", "--input", q], true),
    ] {
        let out = common::stdout_of(&flexring(&args));
        let rows = rows(&out);
        assert!(rows.len() >= 3, "{out}");
        for r in rows {
            let fz: f64 = r[2].parse().unwrap();
            assert!((fz - 1500.0).abs() < 0.03 * 1500.0, "{args:?}: {r:?}");
            assert_eq!(r[10].contains("misfit"), misfit, "{args:?}: {r:?}");
        }
    }
}

/// The first estimate of a stream comes out after two revolutions of samples (and one block
/// of 64 more), with or without a known speed: the samples after that are not sent until it
/// has.
#[test]
fn the_first_estimate_comes_early() {
    use std::io::{BufRead, BufReader};
    let dir = common::temp_dir("est-first");
    let p = record(&dir, "long.csv", &[]);
    let text = std::fs::read_to_string(&p).unwrap();
    // 60 km/h at 10 kHz: 867 samples per revolution.
    let per_rev = (2.0 * std::f64::consts::PI * 0.23 / (60.0 / 3.6) * 10_000.0) as usize;
    let (head, samples): (Vec<&str>, Vec<&str>) = text
        .lines()
        .partition(|l| l.starts_with('#') || l.starts_with('t'));
    for speed in [None, Some("60")] {
        let mut args = vec!["estimate"];
        if let Some(v) = speed {
            args.extend(["--speed-kmh", v]);
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_flexring"))
            .args(&args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                if tx.send(line.unwrap()).is_err() {
                    break;
                }
            }
        });
        // Within two revolutions (and a block of 64 samples), with or without the speed.
        // Without, the first revolution's angle map comes from two passages and their widths:
        // this record's first passage is 0.88 revolutions in, its revolution (0.38-1.38) is
        // whole, and the passage at 1.88 closes it.
        let sent = 2 * per_rev + 64;
        let mut chunk = head.join("\n") + "\n";
        for l in &samples[..sent] {
            chunk.push_str(l);
            chunk.push('\n');
        }
        stdin.write_all(chunk.as_bytes()).unwrap();
        stdin.flush().unwrap();
        let wait = std::time::Duration::from_secs(30);
        assert!(rx.recv_timeout(wait).unwrap().starts_with("rev,"));
        let first = rx.recv_timeout(wait).unwrap_or_else(|_| {
            panic!("speed {speed:?}: no estimate after {sent} samples ({per_rev} per revolution)")
        });
        let fz: f64 = first.split(',').nth(2).unwrap().parse().unwrap();
        assert!((fz - 1500.0).abs() < 0.02 * 1500.0, "{first}");
        drop(stdin);
        child.wait().unwrap();
    }
}
