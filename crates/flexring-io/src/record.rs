//! Measurement records: the columns and condition lines of a record, read into samples.

use crate::error::{Result, record_error};
use crate::open::open_record;
use crate::reader;
use std::path::Path;

/// The columns a record may have.
pub const RECORD_COLUMNS: [&str; 9] = [
    "t_s",
    "phi_rad",
    "strain",
    "w_m",
    "dz_m",
    "a_r_mps2",
    "a_t_mps2",
    // The lateral channels of `flexring signal --slip-angle-rad` (issue #27).
    flexring::sensor::lateral::LATERAL_COLUMNS[0].0,
    flexring::sensor::lateral::LATERAL_COLUMNS[1].0,
];

/// The condition keys a record may give as `# key=value` lines or overrides. The pressure of
/// the record is `p0_pa` (a condition with its unit, as `fz_n`; `p0` is the tire's key).
pub const RECORD_CONDITIONS: [&str; 26] = [
    "fz_n",
    "speed_kmh",
    "p0_pa",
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
    // A lateral record's (`flexring signal --slip-angle-rad`).
    "slip_angle_rad",
    "sensor_offset_lat_m",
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

/// Parses a measurement record: a CSV with a header, preceded by optional `# key=value`
/// condition lines (what `flexring signal` writes), e.g. `# fz_n=500`, `# speed_kmh=10`,
/// `# p0_pa=1e5`, `# slip=0` or `# fx_n=-510`, `# signal=strain`. `overrides` (from the
/// command line) add conditions; one that contradicts the file's is an error. Read by
/// [`reader::RecordReader`] with the default column options (see [`record_from_reader`]);
/// lines may end in LF, CR LF or CR.
pub fn parse_record(
    text: &str,
    name: &str,
    overrides: &[(String, String)],
) -> Result<flexring::inverse::identify::Record> {
    let bytes = std::io::BufReader::new(reader::LineEnds::new(text.as_bytes()));
    let mut r = reader::RecordReader::csv(bytes, name, &reader::ColumnOptions::default())?;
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
    let y: Vec<f64> = rows.iter().map(|r| r.y).collect();
    let lateral = lateral_of(&h, &cond, &rows, &name, &y)?;
    Ok(Record {
        name: name.clone(),
        fz_n,
        speed_kmh,
        longitudinal,
        p0_pa: cond.number("p0_pa")?,
        sensor,
        sensor_offset_m: cond.number("sensor_offset_m")?,
        x_is_time,
        x: rows.iter().map(|r| x_of(r).unwrap_or(f64::NAN)).collect(),
        y,
        fit_offset: cond.flag("fit_offset", x_is_time)?,
        fit_patch: cond.flag("fit_patch", false)?,
        lateral,
    })
}

/// The record's lateral channel (`strain_diff` beside a strain, `a_y_mps2` beside an
/// acceleration), with its `slip_angle_rad` and, for a gauge pair, `sensor_offset_lat_m`
/// conditions ([`lateral_record`]); None without a lateral column.
fn lateral_of(
    h: &reader::Header,
    cond: &Conditions,
    rows: &[reader::Row],
    name: &str,
    y: &[f64],
) -> Result<Option<flexring::inverse::identify::LateralRecord>> {
    let Some(col) = h.lateral else {
        return Ok(None);
    };
    let channel: Vec<f64> = rows.iter().map(|r| r.lateral.unwrap_or(f64::NAN)).collect();
    lateral_record(
        name,
        h.kind,
        h.columns[col].trim(),
        cond.checked(&flexring::rules::SLIP_ANGLE_RAD)?,
        cond.number("sensor_offset_lat_m")?,
        channel,
        &|j| rows[j].line,
        y,
    )
    .map(Some)
}

/// A record's lateral part, the one rule of it for files and Python's record dicts: the
/// lateral channel `channel` (column `column`, finite at every sample; `line(j)` the file line
/// of sample j, 0 where there is none) needs the record's `slip_angle_rad` \[rad\] and, beside
/// a strain (a gauge pair's `strain_diff`), its `sensor_offset_lat_m` \[m\]; the record's
/// strain `y` is the pair's mean, the in-plane strain (as `flexring signal` writes it), of
/// the same length.
#[allow(clippy::too_many_arguments)]
pub fn lateral_record(
    name: &str,
    sensor: flexring::sensor::SensorKind,
    column: &str,
    slip_angle_rad: Option<f64>,
    sensor_offset_lat_m: Option<f64>,
    channel: Vec<f64>,
    line: &dyn Fn(usize) -> usize,
    y: &[f64],
) -> Result<flexring::inverse::identify::LateralRecord> {
    let need = |key: &str| {
        record_error(
            name,
            0,
            format!(
                "the lateral column `{}` needs the condition `{key}` (a `# {key}=...` line or \
                 `FILE:{key}=...`)",
                reader::quote(column)
            ),
        )
    };
    let alpha = slip_angle_rad.ok_or_else(|| need("slip_angle_rad"))?;
    flexring::rules::SLIP_ANGLE_RAD
        .check(alpha)
        .map_err(|e| record_error(name, 0, format!("condition `slip_angle_rad`: {e}")))?;
    let is_strain = sensor == flexring::sensor::SensorKind::Strain;
    let sensor_offset_lat_m = match (is_strain, sensor_offset_lat_m) {
        (true, None) => return Err(need("sensor_offset_lat_m")),
        (true, Some(y)) if !(y.is_finite() && y > 0.0) => {
            return Err(record_error(
                name,
                0,
                format!(
                    "condition `sensor_offset_lat_m` = {y}: a gauge pair's offset is positive \
                     (its left gauge at +offset, its right at -offset)"
                ),
            ));
        }
        (true, y) => y,
        (false, Some(y)) if y != 0.0 => {
            return Err(record_error(
                name,
                0,
                format!(
                    "condition `sensor_offset_lat_m` = {y}: a gauge pair's offset, for \
                     strain_diff; the lateral column `{column}` has none"
                ),
            ));
        }
        (false, _) => None,
    };
    if let Some(j) = channel.iter().position(|v| !v.is_finite()) {
        return Err(record_error(
            name,
            line(j),
            format!("non-finite {column} value {}", channel[j]),
        ));
    }
    if channel.len() != y.len() {
        return Err(record_error(
            name,
            0,
            format!(
                "the lateral column `{column}` has {} samples, the signal {}",
                channel.len(),
                y.len()
            ),
        ));
    }
    Ok(flexring::inverse::identify::LateralRecord {
        slip_angle_rad: alpha,
        sensor_offset_lat_m,
        y: channel,
    })
}

/// Which value of a row is the abscissa.
type Abscissa = dyn Fn(&reader::Row) -> Option<f64>;

/// A record argument, `FILE` or `FILE:key=value,key=value` (conditions given beside the file,
/// as `flexring fit --data` and Python's `fit` take them): the path and the overrides.
pub fn split_record_spec(arg: &str) -> Result<(std::path::PathBuf, Vec<(String, String)>)> {
    if let Some((path, rest)) = arg.rsplit_once(':')
        && rest.contains('=')
    {
        let mut kv = vec![];
        for item in rest.split(',') {
            let (k, v) = item.split_once('=').ok_or_else(|| {
                record_error(path, 0, format!("`{item}` is not key=value (in `{arg}`)"))
            })?;
            kv.push((k.trim().to_string(), v.trim().to_string()));
        }
        return Ok((std::path::PathBuf::from(path), kv));
    }
    Ok((std::path::PathBuf::from(arg), vec![]))
}

/// Conditions by an older name, and their names now: records written before keep working.
pub const RENAMED_CONDITIONS: [(&str, &str); 1] = [("p0", "p0_pa")];

/// A condition's name now (an older name mapped by [`RENAMED_CONDITIONS`]).
fn condition_name(key: &str) -> &str {
    RENAMED_CONDITIONS
        .iter()
        .find(|(old, _)| *old == key)
        .map_or(key, |(_, new)| new)
}

/// A condition's value as its type: a finite number, `true`/`false`, or text. JSON writes
/// conditions this way, as Python's record dicts do (`{"fz_n": 1500.0}`, not `"1500"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConditionValue<'a> {
    /// A number (`fz_n=1500`).
    Number(f64),
    /// A flag (`gravity=true`).
    Bool(bool),
    /// Anything else (`preset=int1`).
    Text(&'a str),
}

impl<'a> ConditionValue<'a> {
    /// The value of the text of a `# key=value` line.
    pub fn parse(text: &'a str) -> ConditionValue<'a> {
        let t = text.trim();
        match (t, t.parse::<f64>()) {
            (_, Ok(x)) if x.is_finite() => ConditionValue::Number(x),
            ("true", _) => ConditionValue::Bool(true),
            ("false", _) => ConditionValue::Bool(false),
            _ => ConditionValue::Text(t),
        }
    }

    /// As a JSON value.
    pub fn to_json(self) -> serde_json::Value {
        match self {
            ConditionValue::Number(x) => serde_json::json!(x),
            ConditionValue::Bool(b) => serde_json::Value::Bool(b),
            ConditionValue::Text(t) => serde_json::Value::String(t.to_string()),
        }
    }
}

/// Whether two values of a condition agree: as numbers to 1e-9 relative, else as text.
fn same_condition(a: &str, b: &str) -> bool {
    match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
        _ => a.trim() == b.trim(),
    }
}

/// The record's conditions by key: its `# key=value` lines, then the overrides (which add
/// conditions, and may not contradict the file's), each with the line it came from (0 for an
/// override). Unknown keys are errors.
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
        let mut by_key: std::collections::BTreeMap<String, (String, usize)> =
            std::collections::BTreeMap::new();
        // A key given twice in the file is ambiguous (an override may replace it).
        let mut seen: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
        for (k, _, ln) in lines {
            if let Some(first) = seen.insert(condition_name(k), *ln) {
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
            .chain(overrides.iter().map(|(k, v)| (k.clone(), v.clone(), 0)))
            .map(|(k, v, ln)| (condition_name(&k).to_string(), v, ln));
        for (k, v, ln) in given {
            // An override that contradicts the file is refused, as tire conflicts are: a fit
            // of a 500 N record told 700 N "converged" on a wrong tire (#24, item 11).
            if ln == 0
                && let Some((file_value, file_line)) = by_key.get::<String>(&k)
                && !same_condition(file_value, &v)
            {
                return Err(record_error(
                    name,
                    *file_line,
                    format!(
                        "the record gives `{k}={}` and the command line `{k}={}`: they \
                         conflict (drop one, or fix the record)",
                        reader::quote(file_value),
                        reader::quote(&v)
                    ),
                ));
            }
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
