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
    #[error("{source_name}: {source}")]
    Core {
        /// File name.
        source_name: String,
        /// The core's error.
        #[source]
        source: flexring::Error,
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

/// Parses a parameter file. Keys are those of [`flexring::params::KEYS`], values numbers in
/// SI units. An optional `preset = "NAME"` supplies every key not given; without it all keys
/// are required. The result is validated.
pub fn params_from_toml(text: &str, source_name: &str) -> Result<Params> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| IoError::Toml {
        source_name: source_name.to_string(),
        message: e.to_string().trim().to_string(),
    })?;
    let mut params = Params::default();
    let base = match table.get("preset") {
        Some(toml::Value::String(name)) => {
            let p = Preset::from_name(name).map_err(|source| IoError::Core {
                source_name: source_name.to_string(),
                source,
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
            source,
        })?;
    }
    if !base {
        let missing: Vec<&str> = KEYS
            .iter()
            .copied()
            .filter(|k| !table.contains_key(*k))
            .collect();
        if !missing.is_empty() {
            return Err(IoError::MissingKeys {
                source_name: source_name.to_string(),
                missing: missing.join(", "),
            });
        }
    }
    params.validate().map_err(|source| IoError::Core {
        source_name: source_name.to_string(),
        source,
    })?;
    Ok(params)
}

/// Reads and parses a parameter file ([`params_from_toml`]).
pub fn read_params(path: &Path) -> Result<Params> {
    params_from_toml(&read_text(path)?, &path.display().to_string())
}

/// A tire named by a source string, as `flexring signal` writes it in a record's
/// `# params=` line: a preset name (`table2`, `int1`, `int2`) or a TOML parameter file,
/// then any `key=value` overrides, space separated, e.g. `int1 p0=200000`. A relative file
/// is looked for as given, then beside the record (`base_dir`). The result is validated.
pub fn params_from_source(source: &str, base_dir: Option<&Path>) -> Result<Params> {
    let name = format!("params={source}");
    let mut tokens = source.split_whitespace();
    let first = tokens.next().ok_or_else(|| IoError::Record {
        path: name.clone(),
        line: 0,
        message: "empty tire source: give a preset name or a parameter file".into(),
    })?;
    let mut params = match Preset::from_name(first) {
        Ok(p) => p.params(),
        Err(_) => {
            let given = Path::new(first);
            let path = match base_dir {
                Some(dir) if given.is_relative() && !given.exists() => dir.join(given),
                _ => given.to_path_buf(),
            };
            read_params(&path)?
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
            source,
        })?;
    }
    params.validate().map_err(|source| IoError::Core {
        source_name: name,
        source,
    })?;
    Ok(params)
}

/// The tire source of one record line, if it is a `# params=SOURCE` or `# preset=SOURCE`
/// line (see [`params_from_source`]).
pub fn tire_line(line: &str) -> Option<&str> {
    let (k, v) = line.trim().strip_prefix('#')?.split_once('=')?;
    matches!(k.trim(), "params" | "preset").then(|| v.trim())
}

/// The value of a record's `# key=value` line for `key` and that line's number, if there is
/// one (the last, if several).
pub fn record_condition(text: &str, key: &str) -> Option<(String, usize)> {
    text.lines()
        .enumerate()
        .filter_map(|(i, l)| {
            let (k, v) = l.trim().strip_prefix('#')?.split_once('=')?;
            (k.trim() == key).then(|| (v.trim().to_string(), i + 1))
        })
        .last()
}

/// The tire a record names in its `# params=` or `# preset=` line ([`tire_line`]) and that
/// line's number, if it names one. Two such lines are an error.
pub fn record_tire(text: &str, name: &str) -> Result<Option<(String, usize)>> {
    let mut found: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let Some(source) = tire_line(line) else {
            continue;
        };
        if let Some((_, first)) = &found {
            return Err(record_error(
                name,
                i + 1,
                format!("a second tire line (the first is line {first})"),
            ));
        }
        found = Some((source.to_string(), i + 1));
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
        let _ = writeln!(out, "{key} = {} # [{unit}]", toml_float(*value));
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
        format!(
            "{} {} load, Fz {:.1} N, slip {:+.4}, {:.1} km/h: Fx {:.1} N, patch half-angle {:.4} rad \
             ({} rule), contact length {:.1} mm, rim lowering {:.2} mm ({} modes, {} load steps)",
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

/// Reads a measurement record (see [`parse_record`]).
pub fn read_record(
    path: &Path,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    parse_record(&read_text(path)?, &path.display().to_string(), overrides)
}

/// The largest text file flexring reads whole \[bytes\] (1 GiB): a record at 10 kHz is some
/// 300 kB per second, so this is about an hour; longer ones go through `estimate`'s stream.
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// A text file's contents, at most [`MAX_TEXT_BYTES`]; the error names the file.
pub fn read_text(path: &Path) -> Result<String> {
    use std::io::Read as _;
    let file_error = |source| IoError::File {
        path: path.display().to_string(),
        action: "read",
        source,
    };
    let mut text = String::new();
    std::fs::File::open(path)
        .map_err(file_error)?
        .take(MAX_TEXT_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(file_error)?;
    if text.len() as u64 > MAX_TEXT_BYTES {
        return Err(record_error(
            &path.display().to_string(),
            0,
            format!("larger than the {MAX_TEXT_BYTES} bytes read whole"),
        ));
    }
    Ok(text)
}

/// Parses a measurement record: a CSV with a header, preceded by optional `# key=value`
/// condition lines (what `flexring signal` writes), e.g. `# fz_n=500`, `# speed_kmh=10`,
/// `# p0=1e5`, `# slip=0` or `# fx_n=-510`, `# signal=strain`. `overrides` (from the command
/// line) win over the file's lines.
///
/// Columns: `phi_rad` (used when present and increasing) or `t_s`, then exactly one signal
/// column: `strain`, `w_m` or `dz_m` (radial displacement), or `a_r_mps2` (`a_t_mps2` may be
/// present and is ignored). Records against time fit their angular offset unless
/// `fit_offset=false`. Every error names the file and the line.
pub fn parse_record(
    text: &str,
    name: &str,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    use flexring::inverse::identify::{Longitudinal, Record};
    let err = |line: usize, message: String| record_error(name, line, message);
    let table = scan_record(text, name)?;
    let cond = Conditions::new(&table.conditions, overrides, name)?;
    let (sig_col, sensor) = signal_column(&table.columns, &cond, name)?;
    let (x_col, x_is_time) = abscissa(&table, name)?;
    if table.rows.len() < 16 {
        return Err(err(
            0,
            format!(
                "record too short: {} samples, at least 16 needed",
                table.rows.len()
            ),
        ));
    }
    let fz_n = cond.number("fz_n")?.ok_or_else(|| {
        err(
            0,
            "missing condition `fz_n` (a `# fz_n=...` line or `FILE:fz_n=...`)".into(),
        )
    })?;
    let longitudinal = match (cond.number("slip")?, cond.number("fx_n")?) {
        (Some(s), _) => Longitudinal::Slip(s),
        (None, Some(f)) => Longitudinal::Force(f),
        (None, None) => Longitudinal::Slip(0.0),
    };
    Ok(Record {
        name: name.to_string(),
        fz_n,
        speed_kmh: cond.number("speed_kmh")?.unwrap_or(0.0),
        longitudinal,
        p0: cond.number("p0")?,
        sensor,
        sensor_offset_m: cond.number("sensor_offset_m")?,
        x_is_time,
        x: table.rows.iter().map(|r| r.1[x_col]).collect(),
        y: table.rows.iter().map(|r| r.1[sig_col]).collect(),
        fit_offset: cond.flag("fit_offset", x_is_time)?,
        fit_patch: cond.flag("fit_patch", false)?,
    })
}

fn record_error(path: &str, line: usize, message: String) -> IoError {
    IoError::Record {
        path: path.to_string(),
        line,
        message,
    }
}

/// A record file split into its parts: the `# key=value` lines (with their line numbers),
/// the header's columns, and the numeric rows (with their line numbers).
struct RecordTable {
    conditions: Vec<(String, String, usize)>,
    columns: Vec<String>,
    rows: Vec<(usize, Vec<f64>)>,
}

/// Reads the lines of a record: conditions, one header of known columns, rows of finite
/// numbers with as many fields as the header.
fn scan_record(text: &str, name: &str) -> Result<RecordTable> {
    let err = |line: usize, message: String| record_error(name, line, message);
    let mut conditions = vec![];
    let mut header: Option<Vec<String>> = None;
    let mut rows: Vec<(usize, Vec<f64>)> = vec![];
    for (i, raw) in text.lines().enumerate() {
        let ln = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            let c = c.trim();
            if c.is_empty() {
                continue;
            }
            let (k, v) = c
                .split_once('=')
                .ok_or_else(|| err(ln, format!("condition line `{line}` is not `# key=value`")))?;
            conditions.push((k.trim().to_string(), v.trim().to_string(), ln));
            continue;
        }
        let Some(cols) = &header else {
            let cols: Vec<String> = line.split(',').map(|c| c.trim().to_string()).collect();
            if let Some(c) = cols.iter().find(|c| !RECORD_COLUMNS.contains(&c.as_str())) {
                return Err(err(
                    ln,
                    format!(
                        "unknown column `{c}` (known: {})",
                        RECORD_COLUMNS.join(", ")
                    ),
                ));
            }
            header = Some(cols);
            continue;
        };
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != cols.len() {
            return Err(err(
                ln,
                format!("{} fields, the header has {}", fields.len(), cols.len()),
            ));
        }
        let mut vals = Vec::with_capacity(fields.len());
        for (f, c) in fields.iter().zip(cols) {
            let v: f64 = f.trim().parse().map_err(|_| {
                err(
                    ln,
                    format!("`{}` in column `{c}` is not a number", f.trim()),
                )
            })?;
            if !v.is_finite() {
                return Err(err(
                    ln,
                    format!("non-finite value `{}` in column `{c}`", f.trim()),
                ));
            }
            vals.push(v);
        }
        rows.push((ln, vals));
    }
    let columns = header.ok_or_else(|| err(0, "empty record: no header line".into()))?;
    if rows.is_empty() {
        return Err(err(0, "empty record: a header but no samples".into()));
    }
    Ok(RecordTable {
        conditions,
        columns,
        rows,
    })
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
                        format!("condition `{key}={v}` is not a finite number"),
                    )
                }),
        }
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

/// The one signal column ([`flexring::sensor::SIGNAL_COLUMNS`]) and its sensor, checked
/// against a `signal=` condition.
fn signal_column(
    columns: &[String],
    cond: &Conditions,
    name: &str,
) -> Result<(usize, flexring::sensor::SensorKind)> {
    use flexring::sensor::{SIGNAL_COLUMNS, SensorKind};
    let err = |line: usize, message: String| record_error(name, line, message);
    let col = |c: &str| columns.iter().position(|x| x == c);
    let signals: Vec<(usize, SensorKind, &str)> = SIGNAL_COLUMNS
        .iter()
        .filter_map(|(c, s)| col(c).map(|i| (i, *s, *c)))
        .collect();
    let (sig_col, sensor, sig_name) = match signals.as_slice() {
        [one] => *one,
        [] => {
            return Err(err(
                0,
                "no signal column (strain, w_m, dz_m or a_r_mps2)".into(),
            ));
        }
        _ => return Err(err(0, "more than one signal column".into())),
    };
    if let Some((v, ln)) = cond.get("signal") {
        // `w_m` and `dz_m` are the same reading.
        let same = SensorKind::from_signal_column(v) == Some(sensor)
            && (v == sig_name || sensor == SensorKind::Laser);
        if !same {
            return Err(err(
                *ln,
                format!("`signal={v}` but the signal column is `{sig_name}`"),
            ));
        }
    }
    Ok((sig_col, sensor))
}

/// The abscissa column and whether it holds times: `phi_rad` when present and increasing,
/// else `t_s`; it must increase strictly.
fn abscissa(table: &RecordTable, name: &str) -> Result<(usize, bool)> {
    let err = |line: usize, message: String| record_error(name, line, message);
    let rows = &table.rows;
    let col = |c: &str| table.columns.iter().position(|x| x == c);
    let increasing = |c: usize| -> std::result::Result<(), usize> {
        for w in rows.windows(2) {
            if w[1].1[c] <= w[0].1[c] {
                return Err(w[1].0);
            }
        }
        Ok(())
    };
    let (x_col, x_is_time) = match (col("phi_rad"), col("t_s")) {
        (Some(p), Some(t)) => match increasing(p) {
            Ok(()) => (p, false),
            Err(_) => (t, true),
        },
        (Some(p), None) => (p, false),
        (None, Some(t)) => (t, true),
        (None, None) => return Err(err(0, "no abscissa column (phi_rad or t_s)".into())),
    };
    if let Err(ln) = increasing(x_col) {
        return Err(err(
            ln,
            format!(
                "unsorted or duplicated `{}`: values must increase strictly",
                table.columns[x_col]
            ),
        ));
    }
    Ok((x_col, x_is_time))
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

/// Writes `text` to `path`, or to stdout when `path` is `None`.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => std::fs::write(p, text).map_err(|source| IoError::File {
            path: p.display().to_string(),
            action: "write",
            source,
        }),
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                // A reader that stops early (`| head`) is not an error of ours.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(|source| IoError::File {
                    path: "<stdout>".into(),
                    action: "write",
                    source,
                }),
            }
        }
    }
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
    fn a_tire_source_names_a_preset_or_a_file_then_overrides() {
        let p = params_from_source("int1 p0=200000 k_t=inf", None).unwrap();
        let mut want = Preset::Int1.params();
        want.p0 = 200000.0;
        want.k_t = f64::INFINITY;
        assert_eq!(p, want);
        // A relative file is found beside the record.
        let dir = std::env::temp_dir().join(format!("flexring-io-src-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("mine.toml"), "preset = \"int2\"\nk_w = 5e5\n").unwrap();
        let q = params_from_source("mine.toml ei=0.05", Some(&dir)).unwrap();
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
