//! The `flexring` binary end to end.

mod common;
use common::flexring;

fn ok(args: &[&str]) -> String {
    let out = flexring(args);
    assert!(
        out.status.success(),
        "flexring {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs a command that must fail cleanly: exit code 1, an `error:` line, no panic.
fn fails(args: &[&str]) -> String {
    let out = flexring(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "flexring {args:?} should fail");
    assert!(
        !err.contains("panicked"),
        "flexring {args:?} panicked: {err}"
    );
    err
}

#[test]
fn simulate_default_writes_the_documented_csv() {
    let out = flexring(&["simulate"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("phi_rad,w_m,v_m,strain,x_m,z_m"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 360);
    assert!(rows.iter().all(|r| r.len() == 6));
    approx::assert_relative_eq!(rows[0][0], -std::f64::consts::PI);
    approx::assert_relative_eq!(rows[180][0], 0.0, epsilon = 1e-15);
    assert!(rows[180][1] < 0.0, "the patch centre moves inward");
    assert!(
        rows[180][3] > 0.0,
        "the inner liner is in tension at the centre"
    );
    let summary = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        summary.lines().count(),
        1,
        "one human summary line: {summary}"
    );
    // The default is the unilateral contact (the numbers of the README).
    assert!(summary.contains("unilateral load"), "{summary}");
    assert!(summary.contains("rim lowering 16.92 mm"), "{summary}");
    // The paper's model on its geometric patch: the paper's figure.
    let out = flexring(&["simulate", "--load", "distributed"]);
    let summary = String::from_utf8(out.stderr).unwrap();
    assert!(summary.contains("0.3173 rad"), "{summary}");
}

#[test]
fn simulate_json_has_arrays_and_summary() {
    let text = ok(&[
        "simulate",
        "--format",
        "json",
        "--points",
        "90",
        "--slip",
        "-0.15",
        "--speed-kmh",
        "30",
    ]);
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in ["phi_rad", "w_m", "v_m", "strain", "x_m", "z_m"] {
        assert_eq!(j[key].as_array().unwrap().len(), 90, "{key}");
    }
    let s = &j["summary"];
    for key in [
        "fz_n",
        "fx_n",
        "patch_half_angle_rad",
        "contact_length_m",
        "rim_lowering_m",
        "modes",
        "load_steps",
        "speed_kmh",
        "slip",
    ] {
        assert!(!s[key].is_null(), "summary.{key} missing");
    }
    assert_eq!(s["fz_n"], 3000.0);
    assert!(s["fx_n"].as_f64().unwrap() < 0.0, "braking gives Fx < 0");
    approx::assert_relative_eq!(s["speed_kmh"].as_f64().unwrap(), 30.0, max_relative = 1e-12);
    // The default set-up is the converged rule (121 modes for table2), not the paper's 30.
    let rule = flexring::ModelConfig::converged(&flexring::Preset::Table2.params(), 30.0);
    assert_eq!(s["modes"], rule.modes);
    assert_eq!(s["modes"], 121);
    // The unilateral contact's load steps are its points in contact.
    assert_eq!(s["load"], "unilateral");
    assert!(s["load_steps"].as_u64().unwrap() > 20, "{s}");
    let text = ok(&["simulate", "--format", "json", "--load", "distributed"]);
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(j["summary"]["load_steps"], rule.load_steps);
}

#[test]
fn simulate_options_reach_the_model() {
    let dir = std::env::temp_dir().join(format!("flexring-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.json");
    ok(&[
        "simulate",
        "--preset",
        "int1",
        "--fz",
        "1000",
        "--load",
        "concentrated",
        "--patch-length",
        "0.1",
        "--modes",
        "40",
        "--load-steps",
        "50",
        "--points",
        "100",
        "--sensor-offset",
        "0.001",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let s = &j["summary"];
    assert_eq!(s["load"], "concentrated");
    assert_eq!(s["modes"], 40);
    assert_eq!(s["load_steps"], 1);
    assert_eq!(s["patch_rule"], "length");
    approx::assert_relative_eq!(
        s["contact_length_m"].as_f64().unwrap(),
        0.1,
        max_relative = 1e-12
    );
    assert_eq!(s["sensor_offset_m"], 0.001);
    assert_eq!(s["params"]["radius"], 0.23);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn params_file_round_trips_through_simulate() {
    let dir = std::env::temp_dir().join(format!("flexring-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("int2.toml");
    ok(&[
        "params",
        "--preset",
        "int2",
        "--out",
        file.to_str().unwrap(),
    ]);
    let from_file = ok(&[
        "simulate",
        "--params",
        file.to_str().unwrap(),
        "--points",
        "36",
    ]);
    let from_preset = ok(&["simulate", "--preset", "int2", "--points", "36"]);
    assert_eq!(from_file, from_preset);
    // --set overrides a key.
    let stiffer = ok(&[
        "simulate", "--preset", "int2", "--points", "36", "--set", "k_w=9e5",
    ]);
    assert_ne!(stiffer, from_preset);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn modes_prints_the_coefficient_table() {
    let text = ok(&["modes", "--preset", "table2"]);
    assert!(text.contains("k_n") && text.contains("[Hz]"));
    // Header, units, 31 modes and the line that says at which speed.
    assert_eq!(text.lines().count(), 2 + 31 + 1);
    assert!(text.lines().last().unwrap().contains("at rest"), "{text}");
    let csv = ok(&[
        "modes", "--preset", "table2", "--format", "csv", "--modes", "4",
    ]);
    let row1: Vec<f64> = csv
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row1[0], 1.0);
    assert!((row1[11] - 57.4).abs() < 0.1, "f_1 = {}", row1[11]);
    assert!(!text.contains("-0.0000e0"), "no negative zeros:\n{text}");
    // One vocabulary: the CSV columns are the JSON keys.
    let json: serde_json::Value = serde_json::from_str(&ok(&[
        "modes", "--preset", "table2", "--format", "json", "--modes", "4",
    ]))
    .unwrap();
    let mut keys: Vec<&str> = json[0]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    keys.sort_unstable();
    header.sort_unstable();
    assert_eq!(keys, header);
    assert!(header.contains(&"natural_frequency_hz"));
}

#[test]
fn presets_lists_one_line_each_and_json() {
    let text = ok(&["presets"]);
    assert_eq!(text.lines().count(), 3);
    for name in ["table2", "int1", "int2"] {
        assert!(text.lines().any(|l| l.starts_with(name)), "{text}");
    }
    let j: serde_json::Value = serde_json::from_str(&ok(&["presets", "--format", "json"])).unwrap();
    assert_eq!(j[1]["name"], "int1");
    assert_eq!(j[1]["params"]["p0"], 1e5);
}

#[test]
fn every_command_takes_format_json() {
    for args in [
        vec!["simulate", "--points", "8"],
        vec!["params", "--preset", "int1"],
        vec!["presets"],
        vec!["modes", "--modes", "3"],
        vec!["bench", "--samples", "1"],
    ] {
        let mut a = args.clone();
        a.extend(["--format", "json"]);
        let text = ok(&a);
        let v: serde_json::Value = serde_json::from_str(&text)
            .unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}):\n{text}"));
        assert!(v.is_object() || v.is_array(), "{args:?}");
        if args[0] == "bench" {
            // The documented keys (one bench run serves both checks: it is the slowest
            // command of the debug build).
            for key in [
                "fast_ns",
                "direct_ns",
                "ratio",
                "patch_solve_ns",
                "unilateral_solve_ns",
            ] {
                assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
            }
        }
    }
}

#[test]
fn old_flag_names_still_work() {
    // The names before the one-vocabulary change are hidden aliases.
    let new = ok(&[
        "simulate",
        "--fz-n",
        "1500",
        "--patch-half-angle-rad",
        "0.2",
        "--points",
        "8",
    ]);
    let old = ok(&[
        "simulate",
        "--fz",
        "1500",
        "--patch-half-angle",
        "0.2",
        "--points",
        "8",
    ]);
    assert_eq!(new, old);
}

#[test]
fn bad_input_gives_a_clear_error() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--fz", "-5"], "fz_n"),
        (&["simulate", "--fz", "nan"], "fz_n"),
        (&["simulate", "--slip", "3"], "slip"),
        (&["simulate", "--speed-kmh", "-10"], "speed"),
        (&["simulate", "--modes", "0"], "modes"),
        (&["simulate", "--load-steps", "0"], "load_steps"),
        (&["simulate", "--points", "0"], "points"),
        (
            &["simulate", "--patch-half-angle", "2"],
            "patch_half_angle_rad",
        ),
        (&["simulate", "--patch-length", "1"], "patch_length_m"),
        (&["simulate", "--sensor-offset", "1"], "sensor_offset_m"),
        (&["simulate", "--set", "k_w=-1"], "k_w"),
        (&["simulate", "--set", "k_q=1"], "k_q"),
        (&["simulate", "--set", "k_w"], "KEY=VALUE"),
        (&["simulate", "--set", "k_w=stiff"], "not a number"),
        (&["simulate", "--preset", "table9"], "table9"),
        (
            &["simulate", "--params", "/nonexistent/file.toml"],
            "/nonexistent/file.toml",
        ),
        (&["simulate", "--fz", "1e6"], "patch"),
        (&["simulate", "--fz", "1e9"], "at most 1e7 N"),
        (&["params"], "--preset"),
    ];
    for (args, needle) in cases {
        let err = fails(args);
        assert!(
            err.contains(needle),
            "flexring {args:?}: `{needle}` not in: {err}"
        );
    }
}

#[test]
fn a_missing_file_is_reported_once() {
    for args in [
        vec!["simulate", "--params", "/nonexistent/p.toml"],
        vec!["features", "--input", "/nonexistent/r.csv"],
        vec![
            "estimate",
            "--preset",
            "int1",
            "--input",
            "/nonexistent/r.csv",
        ],
        vec![
            "fit",
            "--preset",
            "int1",
            "--data",
            "/nonexistent/r.csv",
            "--fit",
            "ei",
        ],
    ] {
        let out = flexring(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(
            err.contains("/nonexistent/") && err.contains("cannot read"),
            "{args:?}: {err}"
        );
        assert_eq!(err.matches("No such file").count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn every_command_with_a_load_model_names_its_default() {
    for cmd in ["simulate", "signal", "fit", "estimate", "sweep"] {
        let help = ok(&[cmd, "--help"]);
        let load = help
            .split("--load <")
            .nth(1)
            .unwrap_or_else(|| panic!("{cmd} has no --load"));
        let text: String = load.chars().take(400).collect();
        assert!(
            text.contains("unilateral") && text.contains("default"),
            "{cmd}: {text}"
        );
    }
}

/// `flexring help estimate` names every flag of the core's one table and the CSV columns the
/// command writes (the help is made from them, so the two cannot drift).
#[test]
fn help_estimate_lists_every_flag_and_column() {
    let help = ok(&["help", "estimate"]);
    for (_, name) in flexring::inverse::estimate::flags::NAMES {
        let name = name.to_str().unwrap();
        assert!(help.contains(name), "{name} missing from help estimate");
    }
    assert!(help.contains("rev,t_s,fz_n,fz_se_n,fx_n,fx_se_n,slip,contact_length_m"));
}
