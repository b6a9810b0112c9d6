//! The README's Names table covers every column and key that flexring writes: the sweep's
//! columns (from the column table itself), the record's columns and conditions, and what
//! `simulate`, `modes`, `characterize` and `estimate` write, in CSV and JSON, and the lab
//! sheets' columns. A name is covered when it
//! stands in backticks in the table, or matches a pattern there (`features_*`, `*_se_n`).

mod common;
use common::{flexring, int1_strain_record, stdout_of, temp_dir};

/// The names in backticks in the README's Names table.
fn table_names() -> Vec<String> {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let start = readme.find("\n## Names\n").expect("a Names section");
    let section = &readme[start + 1..];
    let end = section[3..].find("\n## ").map_or(section.len(), |e| e + 3);
    let mut names = vec![];
    for line in section[..end].lines().filter(|l| l.starts_with('|')) {
        for (i, part) in line.split('`').enumerate() {
            if i % 2 == 1 {
                names.push(part.to_string());
            }
        }
    }
    names
}

fn covered(name: &str, table: &[String]) -> bool {
    table.iter().any(|t| match t.split_once('*') {
        Some((head, tail)) => {
            name.len() >= head.len() + tail.len() && name.starts_with(head) && name.ends_with(tail)
        }
        None => t == name,
    })
}

fn json_keys(v: &serde_json::Value, out: &mut Vec<String>) {
    if let Some(m) = v.as_object() {
        for (k, x) in m {
            out.push(k.clone());
            // The tire (`params`) and the conditions are tables of their own keys.
            if k != "params" && k != "conditions" {
                json_keys(x, out);
            }
        }
    } else if let Some(a) = v.as_array() {
        for x in a.iter().take(1) {
            json_keys(x, out);
        }
    }
}

fn csv_header(text: &str) -> Vec<String> {
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap_or("");
    header.split(',').map(str::to_string).collect()
}

#[test]
fn every_written_name_is_in_the_names_table() {
    let table = table_names();
    assert!(table.len() > 40, "{table:?}");
    let mut names: Vec<(String, &str)> = vec![];
    let mut add = |from: &'static str, list: Vec<String>| {
        names.extend(list.into_iter().map(|n| (n, from)));
    };
    // The sweep's columns with every option on.
    let sweep = flexring_sweep::Sweep {
        cases: flexring_sweep::Cases::grid(vec![
            flexring_sweep::Axis::parse("fz_n=1000").unwrap(),
            flexring_sweep::Axis::parse("preset=int1").unwrap(),
            flexring_sweep::Axis::parse("k_w=5e5").unwrap(),
            flexring_sweep::Axis::parse("slip_angle_rad=0.01").unwrap(),
        ])
        .unwrap(),
        base: flexring_sweep::Base::new(flexring::Preset::Table2.params()),
        options: flexring_sweep::SweepOptions {
            features: true,
            signal: Some(flexring::sensor::SensorKind::Accelerometer),
            curves_points: 8,
            ..Default::default()
        },
    };
    let params: Vec<String> = flexring::params::KEYS
        .iter()
        .map(|k| k.to_string())
        .collect();
    add(
        "sweep",
        sweep
            .columns()
            .into_iter()
            .filter(|c| !params.contains(c))
            .collect(),
    );
    add(
        "record columns",
        flexring_io::RECORD_COLUMNS
            .iter()
            .map(|s| s.to_string())
            .collect(),
    );
    add(
        "record conditions",
        flexring_io::RECORD_CONDITIONS
            .iter()
            .map(|s| s.to_string())
            .collect(),
    );
    for args in [
        &[
            "simulate",
            "--modes",
            "30",
            "--load-steps",
            "100",
            "--format",
            "json",
        ][..],
        &[
            "simulate",
            "--slip-angle-rad",
            "0.02",
            "--points",
            "8",
            "--format",
            "json",
        ],
        &["modes", "--modes", "4", "--format", "json"],
        &["characterize", "--preset", "int1", "--format", "json"],
    ] {
        let v: serde_json::Value = serde_json::from_str(&stdout_of(&flexring(args))).unwrap();
        let mut keys = vec![];
        json_keys(&v, &mut keys);
        add(
            match args[0] {
                "simulate" => "simulate JSON",
                "modes" => "modes JSON",
                _ => "characterize JSON",
            },
            keys,
        );
    }
    // The lab sheets' columns and conditions.
    for kind in flexring::inverse::identify::LabKind::ALL {
        add(
            "lab sheet",
            kind.columns().iter().map(|s| s.to_string()).collect(),
        );
    }
    add(
        "lab conditions",
        flexring_io::LAB_CONDITIONS
            .iter()
            .map(|s| s.to_string())
            .collect(),
    );
    for args in [
        &[
            "simulate",
            "--modes",
            "30",
            "--load-steps",
            "100",
            "--format",
            "csv",
        ][..],
        &["modes", "--modes", "4", "--format", "csv"],
    ] {
        add("CSV", csv_header(&stdout_of(&flexring(args))));
    }
    let d = temp_dir("names");
    let rec = d.join("r.csv");
    int1_strain_record(&rec, &["--revolutions", "3"]);
    // And a record with a gauge pair's lateral channel (estimate's lateral columns).
    let pair = d.join("pair.csv");
    int1_strain_record(
        &pair,
        &[
            "--revolutions",
            "3",
            "--slip-angle-rad",
            "0.02",
            "--sensor-offset-lat-m",
            "0.04",
        ],
    );
    for r in [rec.to_str().unwrap(), pair.to_str().unwrap()] {
        add(
            "estimate CSV",
            csv_header(&stdout_of(&flexring(&["estimate", "--input", r]))),
        );
        let lines = stdout_of(&flexring(&["estimate", "--input", r, "--format", "json"]));
        let mut keys = vec![];
        for l in lines.lines().take(1) {
            json_keys(&serde_json::from_str(l).unwrap(), &mut keys);
        }
        add("estimate JSON", keys);
    }
    let signal = std::fs::read_to_string(&rec).unwrap();
    add("signal CSV", csv_header(&signal));
    let _ = std::fs::remove_dir_all(&d);

    let mut missing: Vec<String> = names
        .iter()
        .filter(|(n, _)| !covered(n, &table))
        .map(|(n, from)| format!("{n} ({from})"))
        .collect();
    missing.sort();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "not in README's Names table:\n{}",
        missing.join("\n")
    );
}
