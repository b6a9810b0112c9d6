//! File formats of flexring: TOML parameter files, and the CSV and JSON tables that
//! `flexring simulate` and `flexring modes` write.
//!
//! All quantities are SI; column and key names carry their unit (`w_m`, `fz_n`, ...).

use flexring::modes::ModeCoefficients;
use flexring::params::{KEYS, UNITS};
use flexring::sensor::Features;
use flexring::{Curves, Params, Preset, Summary};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

mod cases;
pub mod files;
mod open;
#[cfg(feature = "parquet")]
mod parquet_io;
pub mod reader;
pub mod sweep;
mod table;
pub use files::{check_stdout, write_atomically, write_output};
pub use open::open_record;
#[cfg(feature = "parquet")]
pub use parquet_io::{TableWriter, write_parquet};

/// Errors of the file-format layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The TOML text does not parse.
    #[error("{source_name}: not valid TOML: {message}")]
    Toml {
        /// File name (or `<string>`).
        source_name: String,
        /// Parser message, with line and column.
        message: String,
    },
    /// A parameter key is neither known nor `preset`.
    #[error("{source_name}: unknown key `{key}` (known keys: preset, {known})")]
    UnknownKey {
        /// File name.
        source_name: String,
        /// The key.
        key: String,
        /// The known keys.
        known: String,
    },
    /// A key's value is not a number.
    #[error("{source_name}: key `{key}` must be a number in SI units, got {found}")]
    NotANumber {
        /// File name.
        source_name: String,
        /// The key.
        key: String,
        /// What was found.
        found: String,
    },
    /// Keys are missing and no `preset` supplies them.
    #[error("{source_name}: missing keys {missing} (give them, or a `preset = \"table2\"` base)")]
    MissingKeys {
        /// File name.
        source_name: String,
        /// The missing keys, comma separated.
        missing: String,
    },
    /// The physics core rejected a value.
    #[error("{source_name}: {error}")]
    Core {
        /// File name.
        source_name: String,
        /// The core's error (in the message, not as a `source()`, so that a chain of causes
        /// does not print it twice).
        error: flexring::Error,
    },
    /// A measurement record is malformed: the file, the line (1-based; 0 for the file as a
    /// whole) and what is wrong.
    #[error("{path}:{line}: {message}")]
    Record {
        /// The file.
        path: String,
        /// The line, 1-based (0: the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed. The message says which; the OS's reason is the
    /// source (printed once, after it, by an error chain).
    #[error("{path}: cannot {action}")]
    File {
        /// The path.
        path: String,
        /// `read` or `write`.
        action: &'static str,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, IoError>;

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
         tread is the elastic layer e_t, nu_t, t_t, as in the presets)",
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
        let missing: Vec<&str> = KEYS
            .iter()
            .copied()
            .filter(|k| !table.contains_key(*k))
            .collect();
        let required: Vec<&str> = missing
            .iter()
            .copied()
            .filter(|k| flexring::params::default_of(k).is_none())
            .collect();
        if !required.is_empty() {
            return Err(IoError::MissingKeys {
                source_name: source_name.to_string(),
                missing: required.join(", "),
            });
        }
        for key in missing {
            if let Some(v) = flexring::params::default_of(key) {
                params.set(key, v).map_err(|source| IoError::Core {
                    source_name: source_name.to_string(),
                    error: source,
                })?;
                defaulted.push(key);
            }
        }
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

/// Reads a whole file of at most `max` bytes; a larger one is an error (reads are bounded).
pub fn read_bytes_at_most(path: &Path, max: u64) -> Result<Vec<u8>> {
    use std::io::Read as _;
    let file_error = |source| IoError::File {
        path: path.display().to_string(),
        action: "read",
        source,
    };
    let mut bytes = vec![];
    std::fs::File::open(path)
        .map_err(file_error)?
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(file_error)?;
    if bytes.len() as u64 > max {
        return Err(record_error(
            &path.display().to_string(),
            0,
            format!("larger than the {max} bytes read"),
        ));
    }
    Ok(bytes)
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
pub fn params_from_source(source: &str, base_dir: Option<&Path>) -> Result<TireFile> {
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
            let path = match base_dir {
                Some(dir) if given.is_relative() && !given.exists() => dir.join(given),
                _ => given.to_path_buf(),
            };
            let file = read_params(&path)?;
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

/// The `summary` object of `flexring simulate --format json` and `flexring signal --format
/// json`: the core's [`Summary`] (its fields are the keys), with the context of the run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// The solve.
    #[serde(flatten)]
    pub summary: Summary,
    /// How the ring sits on the road (gap and penetration).
    #[serde(flatten)]
    pub contact: flexring::unilateral::ContactCheck,
    /// Strain or sensor offset from the mid-surface, outward \[m\].
    pub sensor_offset_m: f64,
    /// Where the parameters came from (preset name or file, with `--set` overrides).
    pub params_source: String,
    /// The parameters used, by key.
    pub params: Params,
}

impl RunSummary {
    /// The summary of a solve of `params` (from `params_source`), evaluated at the sensor
    /// offset `sensor_offset_m` \[m\].
    pub fn new(
        summary: &Summary,
        contact: &flexring::unilateral::ContactCheck,
        sensor_offset_m: f64,
        params: &Params,
        params_source: &str,
    ) -> RunSummary {
        RunSummary {
            summary: *summary,
            contact: *contact,
            sensor_offset_m,
            params_source: params_source.to_string(),
            params: *params,
        }
    }

    /// The one-line human summary `flexring simulate` prints to stderr.
    pub fn one_line(&self) -> String {
        let s = &self.summary;
        // The unilateral contact's "load steps" are its grid's points in contact.
        let steps = if s.load == flexring::LoadModel::Unilateral {
            "points in contact"
        } else {
            "load steps"
        };
        let rolling = if s.rolling_resistance != 0.0 {
            format!(", rolling resistance {:.4}", s.rolling_resistance)
        } else {
            String::new()
        };
        format!(
            "{} {} load, Fz {:.1} N, slip {:+.4}, {:.1} km/h: Fx {:.1} N, patch half-angle {:.4} rad \
             ({} rule), contact length {:.1} mm, rim lowering {:.2} mm{rolling} ({} modes, {} {steps})",
            self.params_source,
            s.load.name(),
            s.fz_n,
            s.slip,
            s.speed_kmh,
            s.fx_n,
            s.patch_half_angle_rad,
            s.patch_rule.name(),
            s.contact_length_m * 1e3,
            s.rim_lowering_m * 1e3,
            s.modes,
            s.load_steps,
        )
    }
}

/// The CSV header of a simulation table.
pub const CURVES_HEADER: &str = "phi_rad,w_m,v_m,strain,x_m,z_m";

/// The curves as CSV: a header line, then `phi_rad,w_m,v_m,strain,x_m,z_m` per angle, in
/// shortest round-trip notation.
pub fn curves_to_csv(c: &Curves) -> String {
    let mut out = String::with_capacity(c.phi.len() * 120);
    out.push_str(CURVES_HEADER);
    out.push('\n');
    push_curve_rows(&mut out, None, c);
    out
}

/// Appends one CSV row per angle of `c`, `phi_rad,w_m,v_m,strain,x_m,z_m`, each row led by
/// `label,` when a label is given (the `curve` column of multi-curve tables).
pub fn push_curve_rows(out: &mut String, label: Option<&str>, c: &Curves) {
    for j in 0..c.phi.len() {
        if let Some(l) = label {
            out.push_str(l);
            out.push(',');
        }
        let _ = writeln!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?}",
            c.phi[j], c.w[j], c.v[j], c.strain[j], c.x[j], c.z[j]
        );
    }
}

#[derive(Serialize)]
struct CurvesJson<'a> {
    phi_rad: &'a [f64],
    w_m: &'a [f64],
    v_m: &'a [f64],
    strain: &'a [f64],
    x_m: &'a [f64],
    z_m: &'a [f64],
    pressure_n_per_m: &'a [f64],
    summary: &'a RunSummary,
}

/// The curves and summary as a JSON object (arrays named like the CSV columns, the road's
/// vertical pressure `pressure_n_per_m` \[N/m\] at the same angles, and `summary`).
pub fn curves_to_json(c: &Curves, pressure_n_per_m: &[f64], summary: &RunSummary) -> String {
    let j = CurvesJson {
        pressure_n_per_m,
        phi_rad: &c.phi,
        w_m: &c.w,
        v_m: &c.v,
        strain: &c.strain,
        x_m: &c.x,
        z_m: &c.z,
        summary,
    };
    serde_json::to_string_pretty(&j).expect("plain numbers and strings serialise")
}

/// A sampled sensor record: times, fixed-frame angles and one or two signal channels.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalTable<'a> {
    /// Condition lines written as `# key=value` comments before the header (`fz_n`,
    /// `speed_kmh`, `p0`, `slip`, `signal`, ...), so that the file documents itself and can be
    /// read back as a measurement record.
    pub conditions: Vec<(String, String)>,
    /// Sample times \[s\].
    pub t_s: &'a [f64],
    /// Fixed-frame sensor angles \[rad\].
    pub phi_rad: &'a [f64],
    /// `(column name, values)`: `strain`, `dz_m`, or `a_r_mps2` and `a_t_mps2`.
    pub channels: Vec<(&'static str, &'a [f64])>,
}

/// The record as CSV: `# key=value` condition lines, then the header
/// `t_s,phi_rad,<channels>` and one row per sample.
pub fn signal_to_csv(s: &SignalTable) -> String {
    let mut out = String::with_capacity(s.t_s.len() * 64);
    for (k, v) in &s.conditions {
        let _ = writeln!(out, "# {k}={v}");
    }
    out.push_str("t_s,phi_rad");
    for (name, _) in &s.channels {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for j in 0..s.t_s.len() {
        let _ = write!(out, "{:?},{:?}", s.t_s[j], s.phi_rad[j]);
        for (_, c) in &s.channels {
            let _ = write!(out, ",{:?}", c[j]);
        }
        out.push('\n');
    }
    out
}

/// The record as Apache Parquet (feature `parquet`): the columns of [`signal_to_csv`] as
/// float64 columns, the condition lines as the file's key–value metadata. Atomic.
#[cfg(feature = "parquet")]
pub fn signal_to_parquet(s: &SignalTable, path: &Path) -> Result<()> {
    let mut columns: Vec<(&str, &[f64])> = vec![("t_s", s.t_s), ("phi_rad", s.phi_rad)];
    columns.extend(s.channels.iter().map(|(n, c)| (*n, *c)));
    write_parquet(path, &s.conditions, &columns)
}

/// The record, summary and features as one JSON object: `t_s`, `phi_rad`, the channels by
/// name, `summary` and `features` (null when none were extracted).
pub fn signal_to_json(
    s: &SignalTable,
    summary: &RunSummary,
    features: Option<&Features>,
) -> String {
    let mut map = serde_json::Map::new();
    map.insert("t_s".into(), serde_json::json!(s.t_s));
    map.insert("phi_rad".into(), serde_json::json!(s.phi_rad));
    for (name, c) in &s.channels {
        map.insert((*name).into(), serde_json::json!(c));
    }
    map.insert(
        "conditions".into(),
        serde_json::Value::Object(
            s.conditions
                .iter()
                .map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
                .collect(),
        ),
    );
    map.insert(
        "summary".into(),
        serde_json::to_value(summary).expect("plain numbers and strings serialise"),
    );
    map.insert(
        "features".into(),
        features.map_or(serde_json::Value::Null, |f| {
            serde_json::to_value(f).expect("plain numbers serialise")
        }),
    );
    serde_json::to_string_pretty(&serde_json::Value::Object(map)).expect("serialisable")
}

/// The columns a record may have.
pub const RECORD_COLUMNS: [&str; 7] = [
    "t_s", "phi_rad", "strain", "w_m", "dz_m", "a_r_mps2", "a_t_mps2",
];

/// The condition keys a record may give as `# key=value` lines or overrides.
pub const RECORD_CONDITIONS: [&str; 24] = [
    "fz_n",
    "speed_kmh",
    "p0",
    "slip",
    "fx_n",
    "signal",
    "sensor",
    "sensor_offset_m",
    "params",
    "preset",
    "fit_offset",
    "fit_patch",
    // Written by `flexring signal` so that a record says how to make it again; of these
    // `gravity` is read back by `flexring estimate`, `modes` and `load_steps` by `flexring fit`.
    "sample_rate_hz",
    "revolutions",
    "mount_angle_rad",
    "gravity",
    "noise",
    "seed",
    "quantize",
    "modes",
    "load_steps",
    "load",
    "patch_half_angle_rad",
    "patch_length_m",
];

/// Reads a measurement record file ([`open_record`]: CSV, or Parquet with the
/// `parquet` feature) with the default column options (see [`record_from_reader`]).
pub fn read_record(
    path: &Path,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    let mut r = open_record(
        &path.display().to_string(),
        &reader::ColumnOptions::default(),
    )?;
    record_from_reader(&mut r, overrides)
}

/// The largest text file flexring reads whole \[bytes\] (1 GiB): a record at 10 kHz is some
/// 300 kB per second, so this is about an hour; longer ones go through `estimate`'s stream.
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// A text file's contents, at most [`MAX_TEXT_BYTES`]; the error names the file.
pub fn read_text(path: &Path) -> Result<String> {
    read_text_at_most(path, MAX_TEXT_BYTES)
}

/// The largest parameter file read \[bytes\] (1 MB; a parameter file is some 500 bytes).
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// A text file's contents, at most `max` bytes (a larger file is an error, read no
/// further); the error names the file.
pub fn read_text_at_most(path: &Path, max: u64) -> Result<String> {
    let bytes = read_bytes_at_most(path, max)?;
    String::from_utf8(bytes).map_err(|e| {
        record_error(
            &path.display().to_string(),
            0,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// Parses a measurement record: a CSV with a header, preceded by optional `# key=value`
/// condition lines (what `flexring signal` writes), e.g. `# fz_n=500`, `# speed_kmh=10`,
/// `# p0=1e5`, `# slip=0` or `# fx_n=-510`, `# signal=strain`. `overrides` (from the command
/// line) win over the file's lines. Read by [`reader::RecordReader`] with the default
/// column options (see [`record_from_reader`]).
pub fn parse_record(
    text: &str,
    name: &str,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    let mut r =
        reader::RecordReader::csv(text.as_bytes(), name, &reader::ColumnOptions::default())?;
    record_from_reader(&mut r, overrides)
}

/// Reads a whole record for a fit or the features from `reader` ([`reader`]: CSV or
/// Parquet, any column names and units). The abscissa is `phi_rad` when present and
/// increasing, else the time; it must increase strictly. Records against time fit their
/// angular offset unless `fit_offset=false`. Every value must be finite, and at least 16
/// rows are needed. Every error names the file and the line.
pub fn record_from_reader<R: std::io::BufRead>(
    reader: &mut reader::RecordReader<R>,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    use flexring::inverse::identify::{Longitudinal, Record};
    let name = reader.name().to_string();
    let err = |line: usize, message: String| record_error(&name, line, message);
    let cond = Conditions::new(&reader.conditions, overrides, &name)?;
    let h = reader.header.clone();
    let sensor = h.kind;
    if let Some((v, ln)) = cond.get("signal") {
        // `w_m` and `dz_m` are the same reading.
        let col = h.columns[h.signal].trim();
        let same = flexring::sensor::SensorKind::from_signal_column(v) == Some(sensor)
            && (v == col
                || sensor == flexring::sensor::SensorKind::Laser
                || !flexring::sensor::SIGNAL_COLUMNS
                    .iter()
                    .any(|(c, _)| *c == col));
        if !same {
            return Err(err(
                *ln,
                format!(
                    "`signal={v}` but the signal column is `{}`",
                    reader::quote(col)
                ),
            ));
        }
    }
    let mut rows = vec![];
    while let Some(row) = reader.next_row()? {
        for (v, what) in [
            (row.t_s, "time"),
            (row.phi_rad, "phi_rad"),
            (Some(row.y), "signal"),
        ] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err(err(row.line, format!("non-finite {what} value {v}")));
            }
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(err(0, "empty record: a header but no samples".into()));
    }
    let increasing = |f: &Abscissa| -> std::result::Result<(), usize> {
        for w in rows.windows(2) {
            match (f(&w[0]), f(&w[1])) {
                (Some(a), Some(b)) if b > a => {}
                _ => return Err(w[1].line),
            }
        }
        Ok(())
    };
    let angle = |r: &reader::Row| r.phi_rad;
    let time = |r: &reader::Row| r.t_s;
    let x_is_time = match (h.angle, h.time) {
        (Some(_), Some(_)) => increasing(&angle).is_err(),
        (Some(_), None) => false,
        _ => true,
    };
    let (x_name, x_of): (&str, &Abscissa) = if x_is_time {
        (h.time.map_or("t_s", |t| h.columns[t].as_str()), &time)
    } else {
        ("phi_rad", &angle)
    };
    if let Err(ln) = increasing(x_of) {
        return Err(err(
            ln,
            format!(
                "unsorted or duplicated `{}`: values must increase strictly",
                reader::quote(x_name)
            ),
        ));
    }
    if rows.len() < 16 {
        return Err(err(
            0,
            format!(
                "record too short: {} samples, at least 16 needed",
                rows.len()
            ),
        ));
    }
    let fz_n = cond.checked(&flexring::rules::FZ_N)?.ok_or_else(|| {
        err(
            0,
            "missing condition `fz_n` (a `# fz_n=...` line or `FILE:fz_n=...`)".into(),
        )
    })?;
    let longitudinal = match (cond.checked(&flexring::rules::SLIP)?, cond.number("fx_n")?) {
        (Some(s), _) => Longitudinal::Slip(s),
        (None, Some(f)) => Longitudinal::Force(f),
        (None, None) => Longitudinal::Slip(0.0),
    };
    let speed_kmh = cond.checked(&flexring::rules::SPEED_KMH)?.unwrap_or(0.0);
    if rows.iter().all(|r| r.y == rows[0].y) {
        return Err(err(
            0,
            format!(
                "the signal `{}` is constant ({}): nothing to fit",
                reader::quote(&h.columns[h.signal]),
                rows[0].y
            ),
        ));
    }
    Ok(Record {
        name: name.clone(),
        fz_n,
        speed_kmh,
        longitudinal,
        p0: cond.number("p0")?,
        sensor,
        sensor_offset_m: cond.number("sensor_offset_m")?,
        x_is_time,
        x: rows.iter().map(|r| x_of(r).unwrap_or(f64::NAN)).collect(),
        y: rows.iter().map(|r| r.y).collect(),
        fit_offset: cond.flag("fit_offset", x_is_time)?,
        fit_patch: cond.flag("fit_patch", false)?,
    })
}

/// Which value of a row is the abscissa.
type Abscissa = dyn Fn(&reader::Row) -> Option<f64>;

pub(crate) fn record_error(path: &str, line: usize, message: String) -> IoError {
    IoError::Record {
        path: path.to_string(),
        line,
        message,
    }
}

/// The record's conditions by key: its `# key=value` lines, then the overrides (which win),
/// each with the line it came from (0 for an override). Unknown keys are errors.
struct Conditions<'a> {
    by_key: std::collections::BTreeMap<String, (String, usize)>,
    name: &'a str,
}

impl<'a> Conditions<'a> {
    fn new(
        lines: &[(String, String, usize)],
        overrides: &[(String, String)],
        name: &'a str,
    ) -> Result<Conditions<'a>> {
        let mut by_key = std::collections::BTreeMap::new();
        // A key given twice in the file is ambiguous (an override may replace it).
        let mut seen: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
        for (k, _, ln) in lines {
            if let Some(first) = seen.insert(k.as_str(), *ln) {
                return Err(record_error(
                    name,
                    *ln,
                    format!("condition `{k}` given twice (first on line {first})"),
                ));
            }
        }
        let given = lines
            .iter()
            .cloned()
            .chain(overrides.iter().map(|(k, v)| (k.clone(), v.clone(), 0)));
        for (k, v, ln) in given {
            if !RECORD_CONDITIONS.contains(&k.as_str()) {
                return Err(record_error(
                    name,
                    ln,
                    format!(
                        "unknown condition `{k}` (known: {})",
                        RECORD_CONDITIONS.join(", ")
                    ),
                ));
            }
            by_key.insert(k, (v, ln));
        }
        Ok(Conditions { by_key, name })
    }

    fn get(&self, key: &str) -> Option<&(String, usize)> {
        self.by_key.get(key)
    }

    /// A finite number, if the key is given.
    fn number(&self, key: &str) -> Result<Option<f64>> {
        match self.get(key) {
            None => Ok(None),
            Some((v, ln)) => v
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| {
                    record_error(
                        self.name,
                        *ln,
                        format!(
                            "condition `{key}={}` is not a finite number",
                            reader::quote(v)
                        ),
                    )
                }),
        }
    }

    /// The number under the key of `rule` ([`flexring::rules`]), if given, within the rule;
    /// the error names the file and the line.
    fn checked(&self, rule: &flexring::rules::Rule) -> Result<Option<f64>> {
        let key = rule.name;
        let Some(v) = self.number(key)? else {
            return Ok(None);
        };
        let ln = self.get(key).map_or(0, |(_, l)| *l);
        rule.check(v)
            .map(Some)
            .map_err(|e| record_error(self.name, ln, format!("condition `{key}`: {e}")))
    }

    /// A boolean, or `default` when the key is not given.
    fn flag(&self, key: &str, default: bool) -> Result<bool> {
        match self.get(key) {
            None => Ok(default),
            Some((v, ln)) => v.parse::<bool>().map_err(|_| {
                record_error(
                    self.name,
                    *ln,
                    format!("condition `{key}={v}` must be true or false"),
                )
            }),
        }
    }
}

/// The modes as CSV: one row per mode, the columns named as [`ModeCoefficients`]
/// serialises them (with units; the same keys as [`modes_to_json`]).
pub fn modes_to_csv(modes: &[ModeCoefficients]) -> String {
    let mut w = csv::Writer::from_writer(vec![]);
    for c in modes {
        w.serialize(c).expect("numbers serialise to CSV");
    }
    String::from_utf8(w.into_inner().expect("a Vec does not fail"))
        .expect("CSV of numbers is UTF-8")
}

/// The modes as an aligned text table for people.
pub fn modes_to_table(modes: &[ModeCoefficients]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:>4} {:>11} {:>9} {:>11} {:>9} {:>11} {:>11} {:>10} {:>11} {:>11} {:>9} {:>8}",
        "n", "k_n", "m_n", "g_n", "c_n", "M_n", "G_n", "C_n", "A_n1", "A_n2", "n*gam_n", "f_n"
    );
    let _ = writeln!(
        out,
        "{:>4} {:>11} {:>9} {:>11} {:>9} {:>11} {:>11} {:>10} {:>11} {:>11} {:>9} {:>8}",
        "",
        "[N/m^2]",
        "[kg/m]",
        "[kg/(m s)]",
        "[N s/m^2]",
        "[N/m^2]",
        "[N/m^2]",
        "[N/m^2]",
        "[m^2/N]",
        "[m^2/N]",
        "[rad]",
        "[Hz]"
    );
    for c in modes {
        let _ = writeln!(
            out,
            "{:>4} {:>11.4e} {:>9.3} {:>11.4e} {:>9.2} {:>11.4e} {:>11.4e} {:>10.3e} {:>11.4e} {:>11.4e} {:>9.5} {:>8.2}",
            c.n,
            c.k_n,
            c.m_n,
            c.g_n,
            c.c_n,
            c.big_m_n,
            c.big_g_n,
            c.big_c_n,
            c.a_n1,
            c.a_n2,
            c.n_gamma_n,
            c.natural_frequency_hz
        );
    }
    out
}

/// The modes as JSON (an array of objects, keys as the CSV columns).
pub fn modes_to_json(modes: &[ModeCoefficients]) -> String {
    serde_json::to_string_pretty(modes).expect("plain numbers serialise")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_round_trips_through_toml_exactly() {
        for preset in Preset::ALL {
            let p = preset.params();
            let text = params_to_toml(&p, &[preset.description()]);
            let q = params_from_toml(&text, "test.toml").unwrap();
            assert_eq!(p, q, "{text}");
        }
    }

    #[test]
    fn preset_base_with_overrides() {
        let p = params_from_toml("preset = \"int2\"\nk_w = 5e5\np0 = 200000\n", "t").unwrap();
        assert_eq!(p.k_w, 5e5);
        assert_eq!(p.p0, 2e5);
        assert_eq!(p.ei, Preset::Int2.params().ei);
    }

    #[test]
    fn bad_files_name_the_problem() {
        let e = params_from_toml("k_w = 5e5\n", "f.toml").unwrap_err();
        assert!(matches!(&e, IoError::MissingKeys { missing, .. } if missing.contains("ei")));
        let e = params_from_toml("preset = \"table2\"\nk_q = 1\n", "f.toml").unwrap_err();
        assert!(
            matches!(&e, IoError::UnknownKey { key, .. } if key == "k_q"),
            "{e}"
        );
        let e = params_from_toml("preset = \"table2\"\nk_w = \"stiff\"\n", "f.toml").unwrap_err();
        assert!(
            matches!(&e, IoError::NotANumber { key, .. } if key == "k_w"),
            "{e}"
        );
        let e = params_from_toml("preset = \"table2\"\nk_w = -1.0\n", "f.toml").unwrap_err();
        assert!(e.to_string().contains("k_w"), "{e}");
        assert!(e.to_string().starts_with("f.toml"), "{e}");
        let e = params_from_toml("preset = \"table7\"\n", "f.toml").unwrap_err();
        assert!(e.to_string().contains("table7"), "{e}");
        let e = params_from_toml("k_w = = 1", "f.toml").unwrap_err();
        assert!(matches!(e, IoError::Toml { .. }), "{e}");
    }

    #[test]
    fn csv_has_the_documented_columns() {
        let c = Curves {
            phi: vec![0.0, 1.0],
            w: vec![1e-3, 2e-3],
            v: vec![0.0; 2],
            strain: vec![0.0; 2],
            x: vec![0.0; 2],
            z: vec![0.0; 2],
        };
        let text = curves_to_csv(&c);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("phi_rad,w_m,v_m,strain,x_m,z_m"));
        assert_eq!(lines.next(), Some("0.0,0.001,0.0,0.0,0.0,0.0"));
        assert_eq!(lines.count(), 1);
    }

    #[test]
    fn a_file_without_the_tread_keys_takes_their_defaults_and_says_so() {
        // The 13 keys of the paper (a file from before the tread existed).
        let p = Preset::Int1.params();
        let text: String = p
            .values()
            .iter()
            .take(13)
            .map(|(k, v)| format!("{k} = {v:?}\n"))
            .collect();
        let file = tire_from_toml(&text, "old.toml").unwrap();
        assert_eq!(file.params, p, "the presets' tread");
        assert_eq!(file.defaulted, ["k_t", "e_t", "nu_t", "t_t"]);
        let note = file.note("old.toml").unwrap();
        assert!(
            note.contains("old.toml gives no k_t, e_t, nu_t, t_t"),
            "{note}"
        );
        // A file with its k_t keeps its meaning: a Winkler tread of that stiffness.
        let file = tire_from_toml(&format!("{text}k_t = 7e7\n"), "winkler.toml").unwrap();
        assert_eq!(file.params.tread(), flexring::Tread::Winkler(7e7));
        assert!(file.defaulted.is_empty(), "{:?}", file.defaulted);
        // A key that has no default is still required.
        let short: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
        let err = tire_from_toml(&short, "short.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("missing keys b"), "{err}");
    }

    #[test]
    fn a_tire_source_names_a_preset_or_a_file_then_overrides() {
        let p = params_from_source("int1 p0=200000 k_t=inf", None)
            .unwrap()
            .params;
        let mut want = Preset::Int1.params();
        want.p0 = 200000.0;
        want.k_t = f64::INFINITY;
        assert_eq!(p, want);
        // A relative file is found beside the record.
        let dir = std::env::temp_dir().join(format!("flexring-io-src-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("mine.toml"), "preset = \"int2\"\nk_w = 5e5\n").unwrap();
        let q = params_from_source("mine.toml ei=0.05", Some(&dir))
            .unwrap()
            .params;
        assert_eq!((q.k_w, q.ei), (5e5, 0.05));
        assert!(params_from_source("", None).is_err());
        assert!(params_from_source("int1 k_w", None).is_err());
        assert!(params_from_source("int1 k_w=soft", None).is_err());
        assert!(params_from_source("int1 nope=1", None).is_err());
        assert!(params_from_source("no-such-file.toml", Some(&dir)).is_err());
    }

    #[test]
    fn a_record_names_at_most_one_tire() {
        let one = "# fz_n=1\n# params=int1 p0=2e5\nt_s,strain\n0,0\n";
        assert_eq!(
            record_tire(one, "r").unwrap(),
            Some(("int1 p0=2e5".to_string(), 2))
        );
        assert_eq!(
            record_tire("# preset = int2\nt_s,strain\n", "r")
                .unwrap()
                .unwrap()
                .0,
            "int2"
        );
        assert_eq!(record_tire("# fz_n=1\nt_s,strain\n", "r").unwrap(), None);
        let e = record_tire("# params=int1\n# preset=int2\n", "r").unwrap_err();
        assert!(e.to_string().contains("r:2"), "{e}");
    }
}
