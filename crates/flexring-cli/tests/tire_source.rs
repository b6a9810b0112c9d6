//! No silent tire: `fit`, `estimate` and `features` take the tire from the command line or
//! from the record's `# params=` line, fail when there is none, and fail when the two
//! disagree. And a record written by `signal` says everything needed to make it again.

mod common;
use common::{
    copy_without, flexring, int1_strain_record, stderr_of_failure as err, stdout_of as ok, temp_dir,
};

use std::path::{Path, PathBuf};

/// An INT1 strain record at 1500 N, 60 km/h, 6.3 revolutions.
fn int1_record(d: &Path) -> PathBuf {
    let p = d.join("int1.csv");
    int1_strain_record(&p, &["--revolutions", "6.3", "--seed", "3"]);
    p
}

/// The Fz column of `estimate`'s CSV output.
fn fz(out: &str) -> Vec<f64> {
    let mut lines = out.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = head
        .iter()
        .position(|h| *h == "fz_n")
        .expect("an fz_n column");
    lines
        .filter_map(|l| l.split(',').nth(c)?.parse().ok())
        .collect()
}

#[test]
fn estimate_takes_the_records_tire() {
    let d = temp_dir("tire-est");
    let p = int1_record(&d);
    let out = ok(&flexring(&["estimate", "--input", p.to_str().unwrap()]));
    let fz = fz(&out);
    assert!(fz.len() >= 4, "{out}");
    for f in fz {
        assert!(
            (f - 1500.0).abs() < 0.05 * 1500.0,
            "Fz {f} N for a 1500 N record"
        );
    }
}

#[test]
fn a_tire_that_disagrees_with_the_record_is_an_error() {
    let d = temp_dir("tire-disagree");
    let p = int1_record(&d);
    let p = p.to_str().unwrap();
    for cmd in [
        vec!["estimate", "--input", p, "--preset", "table2"],
        vec!["features", "--input", p, "--preset", "table2"],
        vec!["fit", "--data", p, "--fit", "k_w", "--preset", "table2"],
    ] {
        let e = err(&flexring(&cmd));
        assert!(
            e.contains("disagrees") && e.contains("int1") && e.contains("table2"),
            "{cmd:?}: {e}"
        );
    }
    // The same tire named twice is fine, and so is changing the record's tire by --set.
    ok(&flexring(&["features", "--input", p, "--preset", "int1"]));
    ok(&flexring(&["features", "--input", p, "--set", "k_w=5e5"]));
}

#[test]
fn a_fit_may_start_elsewhere_on_the_fitted_keys_only() {
    let d = temp_dir("tire-fit");
    let p = int1_record(&d);
    let p = p.to_str().unwrap();
    let (_, int1) = preset_value("int1", "k_w");
    let start = format!("k_w={}", 1.3 * int1);
    let o = flexring(&[
        "fit", "--data", p, "--fit", "k_w", "--preset", "int1", "--set", &start,
    ]);
    let toml = ok(&o);
    let k_w: f64 = toml
        .lines()
        .find_map(|l| l.strip_prefix("k_w = "))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .expect("k_w in the report");
    assert!((k_w - int1).abs() < 0.02 * int1, "k_w {k_w} vs {int1}");
    let e = err(&flexring(&[
        "fit", "--data", p, "--fit", "ei", "--preset", "int1", "--set", &start,
    ]));
    assert!(e.contains("k_w"), "{e}");
}

fn preset_value(preset: &str, key: &str) -> (String, f64) {
    let toml = ok(&flexring(&["params", "--preset", preset]));
    let v = toml
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{key} = ")))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .expect("the key");
    (toml, v)
}

#[test]
fn no_tire_anywhere_is_an_error_that_says_how_to_give_one() {
    let d = temp_dir("tire-none");
    let p = int1_record(&d);
    let q = d.join("bare.csv");
    copy_without(&p, &q, "# params=");
    let q = q.to_str().unwrap();
    for cmd in [
        vec!["estimate", "--input", q],
        vec!["features", "--input", q],
        vec!["fit", "--data", q, "--fit", "k_w"],
    ] {
        let e = err(&flexring(&cmd));
        assert!(
            e.contains("no tire") && e.contains("--preset") && e.contains("--params"),
            "{cmd:?}: {e}"
        );
    }
    ok(&flexring(&["features", "--input", q, "--preset", "int1"]));
}

#[test]
fn records_of_two_tires_are_not_fitted_together() {
    let d = temp_dir("tire-two");
    let a = int1_record(&d);
    let b = d.join("int2.csv");
    ok(&flexring(&[
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "int2",
        "--fz-n",
        "1500",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--out",
        b.to_str().unwrap(),
    ]));
    let e = err(&flexring(&[
        "fit",
        "--data",
        a.to_str().unwrap(),
        "--data",
        b.to_str().unwrap(),
        "--fit",
        "k_w",
    ]));
    assert!(e.contains("int1") && e.contains("int2"), "{e}");
}

/// The CLI flags that make a record again from its `# key=value` lines.
fn flags_of(header: &[(String, String)]) -> Vec<String> {
    let mut a = vec!["signal".to_string()];
    for (k, v) in header {
        let flag = |f: &str| vec![format!("--{f}"), v.clone()];
        a.extend(match k.as_str() {
            "params" => {
                let mut t = v.split_whitespace();
                let mut f = vec!["--preset".into(), t.next().unwrap().into()];
                for kv in t {
                    f.extend(["--set".into(), kv.into()]);
                }
                f
            }
            "gravity" if v == "true" => vec!["--gravity".into()],
            "noise" | "quantize" if v.parse::<f64>().unwrap() == 0.0 => vec![],
            "gravity" | "signal" | "p0_pa" | "fx_n" => vec![],
            "sensor" => flag("sensor"),
            other => flag(&other.replace('_', "-")),
        });
    }
    a
}

#[test]
fn a_signal_record_says_how_to_make_it_again() {
    let d = temp_dir("tire-again");
    let first = d.join("first.csv");
    ok(&flexring(&[
        "signal",
        "--sensor",
        "accel",
        "--preset",
        "int2",
        "--set",
        "p0=210000",
        "--fz-n",
        "2500",
        "--slip",
        "0.03",
        "--speed-kmh",
        "45",
        "--sample-rate-hz",
        "8000",
        "--revolutions",
        "1.5",
        "--mount-angle-rad",
        "0.4",
        "--gravity",
        "--noise",
        "0.5",
        "--seed",
        "11",
        "--load",
        "unilateral",
        "--modes",
        "150",
        "--out",
        first.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&first).unwrap();
    let header: Vec<(String, String)> = text
        .lines()
        .filter_map(|l| l.strip_prefix("# ")?.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    for key in [
        "params",
        "sample_rate_hz",
        "noise",
        "seed",
        "mount_angle_rad",
        "modes",
        "load_steps",
        "load",
        "gravity",
    ] {
        assert!(
            header.iter().any(|(k, _)| k == key),
            "no `{key}` in {header:?}"
        );
    }
    let again = d.join("again.csv");
    let mut args = flags_of(&header);
    args.extend(["--out".into(), again.to_str().unwrap().into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(&flexring(&args));
    assert_eq!(
        std::fs::read_to_string(&again).unwrap(),
        text,
        "made again with {args:?}"
    );
}

/// A tire at 1.3 bar, estimated with int1's parameters at their 1.0 bar and the pressure
/// given: by the record's own tire line, or by `--set p0=` on a record without one. Without
/// the pressure the estimate is off; with it, within 2 %.
#[test]
fn the_pressure_reaches_the_estimate() {
    let d = temp_dir("tire-p0");
    let p = d.join("p13.csv");
    ok(&flexring(&[
        "signal",
        "--sensor",
        "strain",
        "--preset",
        "int1",
        "--set",
        "p0=130000",
        "--fz-n",
        "1500",
        "--speed-kmh",
        "60",
        "--sample-rate-hz",
        "10000",
        "--revolutions",
        "5.3",
        "--noise",
        "2e-5",
        "--out",
        p.to_str().unwrap(),
    ]));
    let q = d.join("bare.csv");
    copy_without(&p, &q, "# params=");
    let (p, q) = (p.to_str().unwrap(), q.to_str().unwrap());
    for args in [
        vec!["estimate", "--input", p],
        vec![
            "estimate", "--input", q, "--preset", "int1", "--set", "p0=1.3e5",
        ],
        vec![
            "estimate", "--input", q, "--preset", "int1", "--p0", "1.3e5",
        ],
    ] {
        let f = fz(&ok(&flexring(&args)));
        assert!(f.len() >= 3);
        for v in f {
            assert!((v - 1500.0).abs() < 0.02 * 1500.0, "{args:?}: Fz {v}");
        }
    }
    let wrong = fz(&ok(&flexring(&[
        "estimate", "--input", q, "--preset", "int1",
    ])));
    let worst = wrong.iter().map(|v| (v - 1500.0).abs()).fold(0.0, f64::max);
    eprintln!(
        "at int1's own 1.0 bar: worst Fz error {:.1} %",
        100.0 * worst / 1500.0
    );
    assert!(worst > 0.02 * 1500.0, "{wrong:?}");
}

/// A TPMS `p0_pa` column: a record at 1.0 bar followed by one at 1.3 bar, estimated with
/// int1's parameters at 1.0 bar: with the column, every revolution away from the join within
/// 2 %; without it, those at 1.3 bar are off.
#[test]
fn a_pressure_column_reaches_each_revolution() {
    let d = temp_dir("tire-p0-column");
    let mut rows: Vec<String> = vec![];
    let mut t_end = 0.0;
    for (k, p0) in ["100000", "130000"].iter().enumerate() {
        let f = d.join(format!("part{k}.csv"));
        ok(&flexring(&[
            "signal",
            "--sensor",
            "strain",
            "--preset",
            "int1",
            "--set",
            &format!("p0={p0}"),
            "--fz-n",
            "1500",
            "--speed-kmh",
            "60",
            "--sample-rate-hz",
            "10000",
            "--revolutions",
            "8",
            "--noise",
            "2e-5",
            "--out",
            f.to_str().unwrap(),
        ]));
        let text = std::fs::read_to_string(&f).unwrap();
        let mut last = 0.0;
        for l in text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        {
            let c: Vec<&str> = l.split(',').collect();
            let t: f64 = c[0].parse::<f64>().unwrap() + t_end;
            last = t;
            rows.push(format!("{t},{},{p0}", c[2]));
        }
        t_end = last + 1e-4;
    }
    let join_t = t_end / 2.0;
    let with = d.join("tpms.csv");
    std::fs::write(&with, format!("t_s,strain,p0_pa\n{}\n", rows.join("\n"))).unwrap();
    let without = d.join("bare.csv");
    let bare: Vec<String> = rows
        .iter()
        .map(|r| r.rsplit_once(',').unwrap().0.to_string())
        .collect();
    std::fs::write(&without, format!("t_s,strain\n{}\n", bare.join("\n"))).unwrap();
    for (file, matched) in [(&with, true), (&without, false)] {
        let out = ok(&flexring(&[
            "estimate",
            "--preset",
            "int1",
            "--sample-rate-hz",
            "10000",
            "--input",
            file.to_str().unwrap(),
        ]));
        let (mut low, mut high) = (0, 0);
        for l in out.lines().skip(1) {
            let c: Vec<&str> = l.split(',').collect();
            let (t, fz): (f64, f64) = (c[1].parse().unwrap(), c[2].parse().unwrap());
            if (t - join_t).abs() < 0.15 {
                continue; // the revolutions around the join (a jump in phase)
            }
            let err = (fz - 1500.0).abs() / 1500.0;
            if t < join_t {
                low += 1;
                assert!(err < 0.02, "{l}");
            } else {
                high += 1;
                assert_eq!(err < 0.02, matched, "{matched}: {l}");
            }
        }
        assert!(low >= 4 && high >= 4, "{out}");
    }
}

/// The 13 keys of the paper, as a file written before the tread keys existed.
fn old_tire_file(d: &Path, preset: &str) -> PathBuf {
    let toml = ok(&flexring(&["params", "--preset", preset]));
    let text: String = toml
        .lines()
        .filter(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            !l.starts_with('#')
                && !["k_t", "e_t", "nu_t", "t_t"].contains(&key)
                && !flexring::params::LATERAL_KEYS.contains(&key)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(text.lines().count(), 13, "{text}");
    let p = d.join(format!("{preset}-13.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_tire_file_with_the_papers_13_keys_works_everywhere_and_says_so_once() {
    let d = temp_dir("tire-13");
    let file = old_tire_file(&d, "int1");
    let f = file.to_str().unwrap();
    let json = |args: &[&str]| -> serde_json::Value {
        let o = flexring(args);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(o.status.success(), "{args:?}: {e}");
        assert_eq!(e.matches("gives no k_t, e_t, nu_t, t_t").count(), 1, "{e}");
        serde_json::from_slice(&o.stdout).unwrap()
    };
    for load in ["distributed", "concentrated", "unilateral"] {
        let with_file = json(&[
            "simulate", "--params", f, "--load", load, "--format", "json",
        ]);
        let o = flexring(&[
            "simulate", "--preset", "int1", "--load", load, "--format", "json",
        ]);
        let preset: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(
            with_file["summary"]["rim_lowering_m"], preset["summary"]["rim_lowering_m"],
            "{load}: the 13-key file is the preset with its tread"
        );
    }
    // estimate and fit take it too.
    let rec = int1_record(&d);
    let o = flexring(&["estimate", "--input", rec.to_str().unwrap(), "--params", f]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{e}");
    assert_eq!(e.matches("gives no k_t").count(), 1, "{e}");
    assert!(fz(&String::from_utf8(o.stdout).unwrap()).len() >= 4);
    let o = flexring(&[
        "fit",
        "--data",
        rec.to_str().unwrap(),
        "--fit",
        "k_w",
        "--params",
        f,
        "--format",
        "json",
    ]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{e}");
    assert_eq!(e.matches("gives no k_t").count(), 1, "{e}");
}

/// `--tread winkler` is the Winkler bed of e_t·b/t_t (what `--set k_t=` of that value gives),
/// `--tread layer` the presets' own layer; with a k_t of its own, `layer` is refused.
#[test]
fn the_tread_option_chooses_the_tread_model() {
    let json = |args: &[&str]| -> serde_json::Value {
        let mut a = vec!["simulate", "--preset", "int1", "--format", "json"];
        a.extend_from_slice(args);
        serde_json::from_str(&ok(&flexring(&a))).unwrap()
    };
    let (_, e_t) = preset_value("int1", "e_t");
    let (_, b) = preset_value("int1", "b");
    let (_, t_t) = preset_value("int1", "t_t");
    let k_t = format!("k_t={}", e_t * b / t_t);
    let winkler = json(&["--tread", "winkler"]);
    let set = json(&["--set", &k_t]);
    assert_eq!(
        winkler["summary"]["rim_lowering_m"],
        set["summary"]["rim_lowering_m"]
    );
    assert_eq!(json(&["--tread", "layer"])["summary"], json(&[])["summary"]);
    assert_ne!(
        winkler["summary"]["rim_lowering_m"],
        json(&[])["summary"]["rim_lowering_m"]
    );
    let e = err(&flexring(&[
        "simulate", "--preset", "int1", "--set", "k_t=5e7", "--tread", "layer",
    ]));
    assert!(e.contains("--tread layer") && e.contains("k_t"), "{e}");
}
