//! #26: `flexring estimate --track`: a record of a tire at 80 % of its preset's pressure, at
//! loads that change every few revolutions, tracked back; the columns and JSON keys of the
//! tracked values; a saved state read back by the next run; the errors of a bad key.

mod common;
use common::{flexring, stderr_of_failure, stdout_of, temp_dir};
use flexring::{Params, Preset};

/// 40 revolutions of int1 at 80 % of its pressure, a new load every 3 (1000-3000 N), at
/// 60 km/h, with 0.5 % noise, as a CSV record.
fn low_pressure_record(path: &std::path::Path) {
    let mut p = Params::preset(Preset::Int1);
    p.p0 *= 0.8;
    let loads = [1000.0, 2600.0, 1700.0, 3000.0, 1300.0, 2200.0];
    let (y, _) =
        flexring::sensor::record::varying_load_record(|_| p, &loads, 3, 40, |_| 60.0, 0.005, 3)
            .unwrap();
    let mut text = String::from("# sample_rate_hz=10000\nt_s,strain\n");
    for (i, v) in y.iter().enumerate() {
        text.push_str(&format!("{:.6},{v:e}\n", i as f64 / 1e4));
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn estimate_tracks_the_pressure_and_keeps_what_it_learned() {
    let d = temp_dir("track");
    let rec = d.join("low.csv");
    low_pressure_record(&rec);
    let state = d.join("state.json");
    let run = |format: &str| {
        flexring(&[
            "estimate",
            "--preset",
            "int1",
            "--input",
            rec.to_str().unwrap(),
            "--track",
            "p0",
            "--track-state",
            state.to_str().unwrap(),
            "--format",
            format,
        ])
    };
    let o = run("json");
    let lines: Vec<serde_json::Value> = stdout_of(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let truth = 0.8 * Params::preset(Preset::Int1).p0;
    let last = lines.last().unwrap();
    let p0 = last["track_p0"].as_f64().unwrap();
    assert!((p0 - truth).abs() < 0.05 * truth, "{last}");
    assert!(last["track_p0_se"].as_f64().unwrap() > 0.0);
    assert!(String::from_utf8_lossy(&o.stderr).contains("tracked p0 = "));
    // The state went to the file; the next run starts from it (its first revolution is
    // already near the truth).
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&state).unwrap()).unwrap();
    assert_eq!(saved["keys"], serde_json::json!(["p0"]));
    let o = run("csv");
    let out = stdout_of(&o);
    let mut rows = out.lines();
    let header = rows.next().unwrap();
    assert!(header.ends_with(",error,track_p0,track_p0_se"), "{header}");
    let first: Vec<&str> = rows.next().unwrap().split(',').collect();
    let p0: f64 = first[first.len() - 2].parse().unwrap();
    assert!((p0 - truth).abs() < 0.05 * truth, "{first:?}");
    // The figure: the loads, and the tracked pressure with its band.
    let fig = d.join("track.svg");
    let o = flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        rec.to_str().unwrap(),
        "--track",
        "p0",
        "--plot",
        fig.to_str().unwrap(),
    ]);
    stdout_of(&o);
    let svg = std::fs::read_to_string(&fig).unwrap();
    assert!(
        svg.contains("tracked p0 [Pa]") && svg.contains("+2 SE"),
        "{}",
        &svg[..200]
    );
}

#[test]
fn a_key_that_cannot_be_tracked_is_refused() {
    let d = temp_dir("track_bad");
    let rec = d.join("r.csv");
    std::fs::write(&rec, "t_s,strain\n0,0\n0.0001,0\n").unwrap();
    let e = stderr_of_failure(&flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        rec.to_str().unwrap(),
        "--track",
        "radius",
    ]));
    assert!(e.contains("radius") && e.contains("k_w"), "{e}");
    let bad = d.join("state.json");
    std::fs::write(&bad, "{}").unwrap();
    let e = stderr_of_failure(&flexring(&[
        "estimate",
        "--preset",
        "int1",
        "--input",
        rec.to_str().unwrap(),
        "--track",
        "p0",
        "--track-state",
        bad.to_str().unwrap(),
    ]));
    assert!(
        e.contains("state.json") && e.contains("saved tracker state"),
        "{e}"
    );
}
