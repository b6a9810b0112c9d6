//! Tire files: TOML parameter sets (a missing key takes its documented default), and the
//! tire named in a record's condition lines.

use crate::bounded::{MAX_PARAMS_BYTES, read_text_at_most};
use crate::error::{IoError, Result, record_error};
use flexring::params::{KEYS, UNITS};
use flexring::{Params, Preset};
use std::fmt::Write as _;
use std::path::Path;

/// A tire read from a parameter file: its parameters and the keys the file left out that
/// took their defaults ([`flexring::params::DEFAULTS`]: a file written before the tread keys
/// existed).
#[derive(Debug, Clone, PartialEq)]
pub struct TireFile {
    /// The parameters, validated.
    pub params: Params,
    /// The keys the file did not give, which took their defaults.
    pub defaulted: Vec<&'static str>,
}

impl TireFile {
    /// The note to print once when keys took their defaults, naming the file (`name`).
    pub fn note(&self, name: &str) -> Option<String> {
        defaulted_note(&self.defaulted, name)
    }
}

/// The note for the keys `defaulted` that a tire from `name` left out ([`TireFile::note`]).
pub fn defaulted_note(defaulted: &[&str], name: &str) -> Option<String> {
    if defaulted.is_empty() {
        return None;
    }
    let values: Vec<String> = defaulted
        .iter()
        .filter_map(|k| flexring::params::default_of(k).map(|v| format!("{k} = {v}")))
        .collect();
    Some(format!(
        "{name} gives no {}: they take their defaults ({}; k_t = 0 is no Winkler tread: the \
         tread is the elastic layer e_t, nu_t, t_t, as in the presets; an out-of-plane key \
         ei_lat, gj, k_y, k_theta, k_y_tread = 0 is derived from the in-plane keys)",
        defaulted.join(", "),
        values.join(", ")
    ))
}

/// Parses a parameter file. Keys are those of [`flexring::params::KEYS`], values numbers in
/// SI units. An optional `preset = "NAME"` supplies every key not given; without it every
/// key is required but those of [`flexring::params::DEFAULTS`] (the tread), which take
/// their documented defaults, listed in [`TireFile::defaulted`]. The result is validated.
pub fn tire_from_toml(text: &str, source_name: &str) -> Result<TireFile> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| IoError::Toml {
        source_name: source_name.to_string(),
        message: e.to_string().trim().to_string(),
    })?;
    let mut params = Params::default();
    let base = match table.get("preset") {
        Some(toml::Value::String(name)) => {
            let p = Preset::from_name(name).map_err(|source| IoError::Core {
                source_name: source_name.to_string(),
                error: source,
            })?;
            params = p.params();
            true
        }
        Some(other) => {
            return Err(IoError::NotANumber {
                source_name: source_name.to_string(),
                key: "preset".into(),
                found: format!("{other} (expected a preset name string)"),
            });
        }
        None => false,
    };
    for (key, value) in &table {
        if key == "preset" {
            continue;
        }
        if !KEYS.contains(&key.as_str()) {
            return Err(IoError::UnknownKey {
                source_name: source_name.to_string(),
                key: key.clone(),
                known: KEYS.join(", "),
            });
        }
        let number = match value {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(IoError::NotANumber {
                    source_name: source_name.to_string(),
                    key: key.clone(),
                    found: other.to_string(),
                });
            }
        };
        params.set(key, number).map_err(|source| IoError::Core {
            source_name: source_name.to_string(),
            error: source,
        })?;
    }
    let mut defaulted = vec![];
    if !base {
        let left = flexring::params::left_out(|k| table.contains_key(k));
        if !left.required.is_empty() {
            return Err(IoError::MissingKeys {
                source_name: source_name.to_string(),
                missing: left.required.join(", "),
            });
        }
        params
            .apply_defaults(&left.defaulted)
            .map_err(|source| IoError::Core {
                source_name: source_name.to_string(),
                error: source,
            })?;
        defaulted = left.defaulted;
        // A Winkler tread (k_t given) does not read the layer's keys: no note for them.
        if matches!(params.tread(), flexring::Tread::Winkler(_)) {
            defaulted.retain(|k| !matches!(*k, "e_t" | "nu_t" | "t_t"));
        }
    }
    params.validate().map_err(|source| IoError::Core {
        source_name: source_name.to_string(),
        error: source,
    })?;
    Ok(TireFile { params, defaulted })
}

/// [`tire_from_toml`]'s parameters alone (for text whose defaulted keys need no note).
pub fn params_from_toml(text: &str, source_name: &str) -> Result<Params> {
    tire_from_toml(text, source_name).map(|t| t.params)
}

/// Reads and parses a parameter file ([`tire_from_toml`]).
pub fn read_params(path: &Path) -> Result<TireFile> {
    tire_from_toml(
        &read_text_at_most(path, MAX_PARAMS_BYTES)?,
        &path.display().to_string(),
    )
}

/// A tire named by a source string, as `flexring signal` writes it in a record's
/// `# params=` line: a preset name (`table2`, `int1`, `int2`) or a TOML parameter file,
/// then any `key=value` overrides, space separated, e.g. `int1 p0=200000`. A relative file
/// is looked for as given, then beside the record (`base_dir`). The result is validated.
/// The source is trusted (a tire the user named): see [`params_from_record`] for a
/// record's.
pub fn params_from_source(source: &str, base_dir: Option<&Path>) -> Result<TireFile> {
    tire_of_source(source, base_dir, true)
}

/// A record's tire line ([`params_from_source`]'s syntax), read as records from others are:
/// a file it names must be a plain relative path (no root, no `..`), read beside the record
/// (`record_dir`; the working folder for standard input), and a file that is not TOML is
/// refused without quoting it. `trusted` (`--trust-record-params`) reads it as
/// [`params_from_source`] does.
pub fn params_from_record(
    source: &str,
    record_dir: Option<&Path>,
    trusted: bool,
) -> Result<TireFile> {
    tire_of_source(source, record_dir, trusted)
}

fn tire_of_source(source: &str, base_dir: Option<&Path>, trusted: bool) -> Result<TireFile> {
    let name = format!("params={source}");
    let mut tokens = source.split_whitespace();
    let first = tokens.next().ok_or_else(|| IoError::Record {
        path: name.clone(),
        line: 0,
        message: "empty tire source: give a preset name or a parameter file".into(),
    })?;
    let mut defaulted = vec![];
    let mut params = match Preset::from_name(first) {
        Ok(p) => p.params(),
        Err(_) => {
            let given = Path::new(first);
            let path = if trusted {
                match base_dir {
                    Some(dir) if given.is_relative() && !given.exists() => dir.join(given),
                    _ => given.to_path_buf(),
                }
            } else {
                let plain = given
                    .components()
                    .all(|c| matches!(c, std::path::Component::Normal(_)));
                if !plain {
                    return Err(IoError::Record {
                        path: name,
                        line: 0,
                        message: "a record's tire file must be a plain relative path beside the \
                                  record (no absolute path, no `..`): records come from others; \
                                  pass --trust-record-params to read it, or --params FILE"
                            .into(),
                    });
                }
                base_dir.map_or_else(|| given.to_path_buf(), |dir| dir.join(given))
            };
            let file = match read_params(&path) {
                // A file that is not TOML is not quoted (it may be anything).
                Err(IoError::Toml { message, .. }) if !trusted => {
                    return Err(IoError::Toml {
                        source_name: path.display().to_string(),
                        message: message.lines().next().unwrap_or("").to_string(),
                    });
                }
                other => other?,
            };
            defaulted = file.defaulted;
            file.params
        }
    };
    for kv in tokens {
        let (key, value) = kv.split_once('=').ok_or_else(|| IoError::Record {
            path: name.clone(),
            line: 0,
            message: format!("`{kv}` is not key=value"),
        })?;
        let number: f64 = value.parse().map_err(|_| IoError::NotANumber {
            source_name: name.clone(),
            key: key.to_string(),
            found: value.to_string(),
        })?;
        params.set(key, number).map_err(|source| IoError::Core {
            source_name: name.clone(),
            error: source,
        })?;
    }
    params.validate().map_err(|source| IoError::Core {
        source_name: name,
        error: source,
    })?;
    Ok(TireFile { params, defaulted })
}

/// The tire line a record made from `params` writes (`# params=`), so that the record names
/// its whole tire wherever it goes: `source` itself when it is a preset with overrides (as
/// [`params_from_source`] reads it), else (a tire file, whose path means nothing on another
/// machine and that a reader will not open: [`params_from_record`]) the preset `table2`
/// with every key of `params` as an override, in round-trip notation.
pub fn self_contained_source(params: &Params, source: &str) -> String {
    let first = source.split_whitespace().next().unwrap_or("");
    if Preset::from_name(first).is_ok() {
        return source.to_string();
    }
    let mut out = Preset::Table2.name().to_string();
    for (key, value) in params.values() {
        out.push_str(&format!(" {key}={value:?}"));
    }
    out
}

/// The tire source of one record line, if it is a `# params=SOURCE` or `# preset=SOURCE`
/// line (see [`params_from_source`]).
pub fn tire_line(line: &str) -> Option<&str> {
    let (k, v) = line.trim().strip_prefix('#')?.split_once('=')?;
    matches!(k.trim(), "params" | "preset").then(|| v.trim())
}

/// The tire a record names in its `# params=` or `# preset=` line ([`tire_line`]) and that
/// line's number, if it names one. Two such lines are an error.
pub fn record_tire(text: &str, name: &str) -> Result<Option<(String, usize)>> {
    let lines: Vec<(String, String, usize)> = text
        .lines()
        .enumerate()
        .filter_map(|(i, l)| {
            let (k, v) = l.trim().strip_prefix('#')?.split_once('=')?;
            Some((k.trim().to_string(), v.trim().to_string(), i + 1))
        })
        .collect();
    tire_of(&lines, name)
}

/// The tire among a record's conditions (`params` or `preset`, see [`params_from_source`])
/// with its line, if there is one. Two are an error.
pub fn tire_of(
    conditions: &[(String, String, usize)],
    name: &str,
) -> Result<Option<(String, usize)>> {
    let mut found: Option<(String, usize)> = None;
    for (k, v, line) in conditions {
        if !matches!(k.as_str(), "params" | "preset") {
            continue;
        }
        if let Some((_, first)) = &found {
            return Err(record_error(
                name,
                *line,
                format!("a second tire line (the first is line {first})"),
            ));
        }
        found = Some((v.clone(), *line));
    }
    Ok(found)
}

/// Writes parameters as a TOML file with every key, commented with units; loadable by
/// [`params_from_toml`]. `header` lines become leading comments.
pub fn params_to_toml(params: &Params, header: &[&str]) -> String {
    let mut out = String::new();
    for line in header {
        let _ = writeln!(out, "# {line}");
    }
    for ((key, value), unit) in params.values().iter().zip(UNITS) {
        let note = match (*key, params.tread()) {
            ("k_t", flexring::Tread::Layer { .. }) => {
                " 0: no Winkler tread, the tread is the layer e_t, nu_t, t_t"
            }
            ("e_t" | "nu_t" | "t_t", flexring::Tread::Winkler(_)) => " (unused: k_t is given)",
            _ => "",
        };
        let _ = writeln!(out, "{key} = {} # [{unit}]{note}", toml_float(*value));
    }
    out
}

/// A float in TOML syntax that round-trips exactly.
fn toml_float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("nan") {
        s
    } else {
        format!("{s}.0")
    }
}
