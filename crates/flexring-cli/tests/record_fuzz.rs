//! Property-based fuzzing of `flexring estimate` on records as they arrive from the field
//! (#24, "how to keep them fixed"): a clean record, then one mutation at a random line
//! (duplicated, reversed with its neighbour, its time jittered, dropped, replaced by
//! garbage, or made over-long). The property: every revolution clear of the mutated line (by
//! more than a revolution and a fifth: a revolution's angle map uses the passages on either
//! side of it, so a mutation at a passage touches both neighbours) is
//! estimated as on the clean record (the same load within 4 of its standard errors: the
//! detection level, fixed from the first samples, may move by a sample's worth, and the
//! revolutions' patches with it), unflagged, and a revolution that holds it is estimated as
//! on the clean record, flagged, or without an estimate; none is lost but the ones the line
//! was in.

mod common;
use common::{flexring, stdout_of, temp_dir};
use proptest::prelude::*;
use std::sync::OnceLock;

/// The clean record's text (12 revolutions of INT1 at 60 km/h, 10 kHz) and its estimates.
fn clean() -> &'static (String, Vec<Row>) {
    static CLEAN: OnceLock<(String, Vec<Row>)> = OnceLock::new();
    CLEAN.get_or_init(|| {
        let d = temp_dir("record-fuzz-clean");
        let p = d.join("r.csv");
        common::int1_strain_record(&p, &["--revolutions", "12"]);
        let text = std::fs::read_to_string(&p).unwrap();
        let rows = estimate(&text, "clean");
        let _ = std::fs::remove_dir_all(&d);
        (text, rows)
    })
}

/// One revolution: its time, its load (None without an estimate) and the load's standard
/// error, and whether it is flagged.
#[derive(Debug, Clone)]
struct Row {
    t_s: f64,
    fz_n: Option<f64>,
    fz_se_n: f64,
    flagged: bool,
}

fn estimate(text: &str, name: &str) -> Vec<Row> {
    let d = temp_dir(&format!("record-fuzz-{name}"));
    let p = d.join("m.csv");
    std::fs::write(&p, text).unwrap();
    let out = stdout_of(&flexring(&[
        "estimate",
        "--input",
        p.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let _ = std::fs::remove_dir_all(&d);
    out.lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            Row {
                t_s: v["t_s"].as_f64().unwrap(),
                fz_n: v["fz_n"].as_f64(),
                fz_se_n: v["fz_se_n"].as_f64().unwrap_or(f64::NAN),
                flagged: v["flags"].as_array().is_some_and(|f| !f.is_empty()),
            }
        })
        .collect()
}

/// The mutations, each at a data line.
#[derive(Debug, Clone, Copy)]
enum Mutation {
    Duplicate,
    Swap,
    Jitter(f64),
    Drop,
    Garbage,
    OverLong,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        Just(Mutation::Duplicate),
        Just(Mutation::Swap),
        (-0.45f64..0.45).prop_map(Mutation::Jitter),
        Just(Mutation::Drop),
        Just(Mutation::Garbage),
        Just(Mutation::OverLong),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(24),
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_mutated_line_costs_only_its_revolution(m in mutation(), at in 0.05f64..0.95) {
        let (text, clean) = clean();
        let lines: Vec<&str> = text.lines().collect();
        let first = lines.iter().position(|l| l.starts_with("t_s")).unwrap() + 1;
        let k = first + ((lines.len() - first - 2) as f64 * at) as usize;
        let t_at: f64 = lines[k].split(',').next().unwrap().parse().unwrap();
        let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        match m {
            Mutation::Duplicate => out.insert(k, lines[k].to_string()),
            Mutation::Swap => out.swap(k, k + 1),
            Mutation::Jitter(f) => {
                let mut c: Vec<String> = lines[k].split(',').map(String::from).collect();
                c[0] = format!("{:?}", t_at + f * 1e-4);
                out[k] = c.join(",");
            }
            Mutation::Drop => {
                out.remove(k);
            }
            Mutation::Garbage => out[k] = "0.5,#x!,--".to_string(),
            Mutation::OverLong => out[k] = "9".repeat(3 << 20),
        }
        let text: String = out.iter().map(|l| format!("{l}\n")).collect();
        let got = estimate(&text, "mutated");
        // A revolution spans ±0.5 of its period (87 ms) around its passage, and its map uses
        // the passages a period before and after.
        let period = clean[1].t_s - clean[0].t_s;
        let touched = |t: f64| (t - t_at).abs() < 1.2 * period;
        for c in clean.iter().filter(|c| !touched(c.t_s)) {
            let g = got.iter().find(|g| (g.t_s - c.t_s).abs() < 1e-3);
            prop_assert!(g.is_some(), "{m:?} at {t_at}: the revolution at {} is lost", c.t_s);
            let g = g.unwrap();
            prop_assert!(!g.flagged, "{m:?} at {t_at}: {g:?}");
            let (a, b) = (g.fz_n.unwrap(), c.fz_n.unwrap());
            prop_assert!((a - b).abs() <= 4.0 * c.fz_se_n, "{m:?} at {t_at}: {a} vs {b} ± {}", c.fz_se_n);
        }
        for g in got.iter().filter(|g| touched(g.t_s)) {
            let c = clean.iter().find(|c| (g.t_s - c.t_s).abs() < 1e-3);
            let as_clean = c.is_some_and(|c| {
                matches!((g.fz_n, c.fz_n), (Some(a), Some(b)) if (a - b).abs() <= 4.0 * c.fz_se_n)
            });
            prop_assert!(g.flagged || g.fz_n.is_none() || as_clean, "{m:?} at {t_at}: {g:?} vs {c:?}");
        }
    }
}
