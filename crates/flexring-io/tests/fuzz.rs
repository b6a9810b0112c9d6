//! Property-based fuzzing of the readers (seeded proptest, stable Rust): the TOML parameter
//! reader, the record reader, the sweep's case tables and its `KEY=SPEC` axes, on random text
//! and on random mutations of good inputs. No panic; what is accepted is finite and valid.

use flexring_io::reader::{ColumnOptions, RecordReader};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261214),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

const GOOD_TOML: &str = "preset = \"int1\"\nei = 3.5\nk_w = 4.2e5\np0 = 1.1e5\n";

const GOOD_CSV: &str =
    "# fz_n=1500\n# speed_kmh=60\nt_s,strain\n0.0,1e-4\n0.0001,2e-4\n0.0002,3e-4\n";

/// Replaces the byte at `at` (modulo the length) by `b`, or inserts or deletes there.
fn mutate(text: &str, edits: &[(usize, u8, u8)]) -> String {
    let mut v = text.as_bytes().to_vec();
    for &(at, b, op) in edits {
        if v.is_empty() {
            v.push(b);
            continue;
        }
        let i = at % v.len();
        match op % 3 {
            0 => v[i] = b,
            1 => v.insert(i, b),
            _ => {
                v.remove(i);
            }
        }
    }
    String::from_utf8_lossy(&v).into_owned()
}

fn read_all(text: &str) -> Result<Vec<flexring_io::reader::Row>, flexring_io::IoError> {
    let mut r = RecordReader::csv(text.as_bytes(), "fuzz.csv", &ColumnOptions::default())?;
    let mut rows = vec![];
    while let Some(row) = r.next_row()? {
        rows.push(row);
    }
    Ok(rows)
}

proptest! {
    #![proptest_config(config(std::env::var("FLEXRING_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(400)))]

    #[test]
    fn toml_reader_never_panics_and_accepts_only_valid_tires(
        edits in proptest::collection::vec((0usize..200, any::<u8>(), any::<u8>()), 0..8)
    ) {
        let text = mutate(GOOD_TOML, &edits);
        if let Ok(p) = flexring_io::params_from_toml(&text, "fuzz.toml") {
            prop_assert!(p.validate().is_ok());
            prop_assert!(p.values().iter().all(|(_, v)| !v.is_nan()));
        }
    }

    #[test]
    fn toml_reader_on_random_text(text in "\\PC{0,200}") {
        let _ = flexring_io::params_from_toml(&text, "fuzz.toml");
    }

    #[test]
    fn record_reader_never_panics_on_mutated_records(
        edits in proptest::collection::vec((0usize..200, any::<u8>(), any::<u8>()), 0..8)
    ) {
        let text = mutate(GOOD_CSV, &edits);
        if let Ok(rows) = read_all(&text) {
            for r in rows {
                prop_assert!(r.line >= 1);
            }
        }
        // The whole-record path too.
        let _ = flexring_io::parse_record(&text, "fuzz.csv", &[]);
    }

    #[test]
    fn record_reader_on_random_text(text in "[\\PC\\r\\n;,\\t\"#=]{0,300}") {
        let _ = read_all(&text);
        let _ = flexring_io::parse_record(&text, "fuzz.csv", &[]);
    }
}

const GOOD_CASES: &str =
    "preset,fz_n,slip,k_w\n# a comment\ntable2,1000,0.05,6e5\nint2,3000,-0.1,4e5\n";

proptest! {
    #![proptest_config(config(std::env::var("FLEXRING_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(400)))]

    #[test]
    fn case_tables_never_panic_and_give_finite_cases(
        edits in proptest::collection::vec((0usize..200, any::<u8>(), any::<u8>()), 0..8)
    ) {
        let text = mutate(GOOD_CASES, &edits);
        if let Ok(cases) = flexring_io::cases_from_csv(text.as_bytes(), "fuzz.csv") {
            prop_assert!(!cases.is_empty());
            let base = flexring_sweep::Base::new(flexring::Preset::Table2.params());
            for i in 0..cases.len() {
                let c = cases.case(i, &base).unwrap();
                prop_assert!(c.fz_n.is_finite() && c.slip.is_finite() && c.speed_kmh.is_finite());
            }
        }
    }

    #[test]
    fn case_tables_on_random_text(text in "[\\PC\\r\\n;,\\t\"#=]{0,300}") {
        let _ = flexring_io::cases_from_csv(text.as_bytes(), "fuzz.csv");
    }

    #[test]
    fn sweep_axes_never_panic_and_give_finite_values(
        key in prop_oneof![
            Just("fz_n".to_string()),
            Just("slip".to_string()),
            Just("preset".to_string()),
            Just("p0".to_string()),
            "[a-z_]{0,6}",
        ],
        spec in "[0-9eE+\\-.,:a-z ]{0,24}",
    ) {
        if let Ok(axis) = flexring_sweep::Axis::of(&key, &spec) {
            prop_assert!(!axis.values.is_empty());
            if let flexring_sweep::Values::Numbers(v) = &axis.values {
                prop_assert!(v.iter().all(|x| x.is_finite()));
                prop_assert!(v.len() <= 1_000_000);
            }
        }
    }
}
