//! #25, item 9: a speed-dependent output asked of an undamped tire (every preset) says so;
//! the documented damping option (`--damped`) is then the way to a speed that matters.

mod common;
use common::{flexring, stdout_of};

fn summary(args: &[&str]) -> (serde_json::Value, String) {
    let o = flexring(args);
    let v: serde_json::Value = serde_json::from_str(&stdout_of(&o)).unwrap();
    (
        v["summary"].clone(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn an_undamped_tire_at_speed_is_noted_and_damped_is_not() {
    let base = [
        "simulate", "--format", "json", "--preset", "int1", "--fz-n", "1500",
    ];
    let (rest, quiet) = summary(&base);
    assert!(!quiet.contains("undamped"), "{quiet}");
    let (fast, said) = summary(&[&base[..], &["--speed-kmh", "1000"]].concat());
    assert!(
        said.contains("undamped") && said.contains("--damped"),
        "{said}"
    );
    // What the note says: the same as at rest.
    let rel = |k: &str| {
        (fast[k].as_f64().unwrap() - rest[k].as_f64().unwrap()).abs()
            / rest[k].as_f64().unwrap().abs()
    };
    assert!(rel("rim_lowering_m") < 1e-9, "{}", rel("rim_lowering_m"));
    let (damped, quiet) = summary(&[&base[..], &["--speed-kmh", "80", "--damped"]].concat());
    assert!(!quiet.contains("undamped"), "{quiet}");
    assert!(damped["my_nm"].as_f64().unwrap().abs() > 0.1, "{damped}");
}

#[test]
fn a_sweep_over_speed_of_an_undamped_tire_is_noted() {
    let o = flexring(&["sweep", "--grid", "speed_kmh=0,60", "--grid", "fz_n=1000"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("undamped"));
    let o = flexring(&[
        "sweep",
        "--grid",
        "speed_kmh=0,60",
        "--grid",
        "c_w=0,500",
        "--grid",
        "fz_n=1000",
    ]);
    assert!(o.status.success());
    assert!(!String::from_utf8_lossy(&o.stderr).contains("undamped"));
    let o = flexring(&["sweep", "--grid", "fz_n=1000,2000"]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("undamped"));
}
