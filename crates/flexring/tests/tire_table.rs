//! The shared table of valid and invalid tires (`tests/data/tires.json`, also run through
//! Python, the CLI, the C ABI and the FMU by `tests/python/test_tire_table.py`):
//! [`Params::validate`] accepts exactly the tires the table calls valid, and refuses the
//! others whatever the order in which their keys are set.

use flexring::{Params, Preset};
use serde_json::Value;

fn table() -> Vec<Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/tires.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    v["cases"].as_array().expect("a list of cases").clone()
}

/// A value of the table: a number, or "inf", "-inf", "nan".
fn number(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().expect("a float"),
        Value::String(s) => match s.as_str() {
            "inf" => f64::INFINITY,
            "-inf" => f64::NEG_INFINITY,
            "nan" => f64::NAN,
            other => panic!("not a value: {other:?}"),
        },
        other => panic!("not a value: {other}"),
    }
}

/// The keys a case sets, in the table's order.
fn overrides(case: &Value) -> Vec<(String, f64)> {
    case["set"]
        .as_object()
        .expect("`set` is an object")
        .iter()
        .map(|(k, v)| (k.clone(), number(v)))
        .collect()
}

/// The case's tire, its keys set in `order`; `Err` where a key is unknown.
fn tire(case: &Value, order: &[(String, f64)]) -> flexring::Result<Params> {
    let preset = Preset::from_name(case["preset"].as_str().expect("a preset name"))?;
    let mut p = preset.params();
    for (k, v) in order {
        p.set(k, *v)?;
    }
    // Keys left out take their defaults; only those that may be left out are in `omit`.
    for k in case["omit"].as_array().into_iter().flatten() {
        let k = k.as_str().expect("a key");
        let default = flexring::params::default_of(k)
            .unwrap_or_else(|| panic!("{}: `{k}` may not be left out", case["name"]));
        p.set(k, default)?;
    }
    Ok(p)
}

#[test]
fn validate_agrees_with_the_table() {
    let cases = table();
    assert!(cases.len() >= 30, "{} cases", cases.len());
    let mut wrong = vec![];
    for case in &cases {
        let name = case["name"].as_str().expect("a name");
        let valid = case["valid"].as_bool().expect("`valid` is a bool");
        let forward = overrides(case);
        let mut backward = forward.clone();
        backward.reverse();
        for (order, keys) in [("forward", forward), ("backward", backward)] {
            let result = tire(case, &keys).and_then(|p| p.validate().map(|()| p));
            if result.is_ok() != valid {
                wrong.push(format!(
                    "{name} ({order}): the table says {}, validate says {}",
                    if valid { "valid" } else { "invalid" },
                    match &result {
                        Ok(_) => "ok".to_string(),
                        Err(e) => e.to_string(),
                    }
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_table_has_both_kinds_and_unique_names() {
    let cases = table();
    let mut names: Vec<&str> = cases.iter().map(|c| c["name"].as_str().unwrap()).collect();
    let valid = cases
        .iter()
        .filter(|c| c["valid"] == Value::Bool(true))
        .count();
    assert!(valid >= 10 && cases.len() - valid >= 10, "{valid} valid");
    names.sort_unstable();
    let n = names.len();
    names.dedup();
    assert_eq!(names.len(), n, "duplicate names");
}
