//! The one reader of measurement records, shared by `flexring fit`, `features`, `estimate`
//! and Python: CSV files as people have them, and Apache Parquet (feature `parquet`).
//!
//! **CSV.** Optional `# key=value` condition lines (what `flexring signal` writes), then a
//! header, then rows. The delimiter is detected from the header (comma, semicolon or tab);
//! a UTF-8 byte-order mark, CRLF line ends and quoted fields are accepted (the `csv`
//! crate); with a semicolon or tab delimiter a decimal comma (`0,5`) reads as a point.
//! `#` lines after the header are skipped.
//!
//! **Parquet.** The same columns, as float or integer columns; the file's key–value
//! metadata are the condition lines.
//!
//! **Columns.** The time is `t_s`, or the column named by `--time-column`, or one whose name
//! is `time` or `t` (`Time`, seconds, or `Time [ms]`); the signal is one of
//! [`flexring::sensor::SIGNAL_COLUMNS`], or the column named by `--signal-column` (with or
//! without its bracketed unit: `DMS1` finds `DMS1 [µε]`), or one whose name is `strain`
//! (`Strain`, `Strain [ue]`), or `dz`, `w` or `a_r` with a unit in brackets, or else the one
//! column whose bracketed unit only one sensor's signal has (`DMS1 [µε]` is a strain). A
//! units row under the header (`s;µε`, no cell a number) gives the columns their units. Units
//! come from `--time-unit`/`--signal-unit`, else from the brackets, else SI; values are
//! converted to SI (s, strain, m, m/s²) as they are read. `phi_rad` (the angle), `p0_pa`
//! (a pressure per sample, e.g. TPMS), `wheel_angle_rad` (an encoder), `speed_kmh` (the
//! wheel's speed), `a_t_mps2` (the accelerometer's other axis) and the lateral channel of the
//! signal's sensor (`strain_diff`, `a_y_mps2`) are known; any other column is ignored and listed in [`Header::ignored`] (the commands print
//! a note).

use crate::{IoError, Result, record_error};

mod lines;
use flexring::sensor::{SIGNAL_COLUMNS, SensorKind};
pub use lines::{LineEnds, LineLimit};
pub(crate) use lines::{detect_delimiter, parse_number, read_preamble};
use lines::{units_row, with_units};
use std::io::{BufRead, Read};

/// The longest line read before the header, and the longest row \[bytes\].
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// How a record's columns are found and scaled: the `--time-column`, `--signal-column`,
/// `--time-unit`, `--signal-unit` and `--sensor` options (Python's keywords of the same
/// names). The defaults find the columns by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ColumnOptions {
    /// The time column's name.
    pub time_column: Option<String>,
    /// The signal column's name.
    pub signal_column: Option<String>,
    /// The time column's unit: `s`, `ms` or `us`.
    pub time_unit: Option<String>,
    /// The signal column's unit ([`signal_units`]: strain `1`, `ue`, `mε`, ...; laser `m`,
    /// `mm` or `um`; accelerometer `mps2`, `m/s²` or `g`). A unit of one sensor only tells
    /// the sensor too.
    pub signal_unit: Option<String>,
    /// The sensor (needed when the signal column's name does not tell it).
    pub sensor: Option<SensorKind>,
}

/// The factor to seconds of a time unit.
pub fn time_unit_factor(unit: &str) -> Option<f64> {
    match unit.trim() {
        "s" => Some(1.0),
        "ms" => Some(1e-3),
        "us" | "µs" => Some(1e-6),
        _ => None,
    }
}

/// The units a sensor's signal may be given in, with their factors to SI.
pub fn signal_units(kind: SensorKind) -> &'static [(&'static str, f64)] {
    match kind {
        SensorKind::Strain => &[
            ("1", 1.0),
            ("-", 1.0),
            ("ue", 1e-6),
            ("µε", 1e-6),
            ("με", 1e-6),
            ("um/m", 1e-6),
            ("µm/m", 1e-6),
            ("microstrain", 1e-6),
            ("µstrain", 1e-6),
            ("ustrain", 1e-6),
            ("mε", 1e-3),
        ],
        SensorKind::Laser => &[("m", 1.0), ("mm", 1e-3), ("um", 1e-6), ("µm", 1e-6)],
        SensorKind::Accelerometer => &[
            ("mps2", 1.0),
            ("m/s2", 1.0),
            ("m/s^2", 1.0),
            ("m/s²", 1.0),
            ("g", 9.806_65),
        ],
    }
}

/// The factor to SI of a signal unit of `kind` (the words case-insensitively).
fn signal_unit_factor(kind: SensorKind, unit: &str) -> Option<f64> {
    let u = unit.trim();
    signal_units(kind)
        .iter()
        .find(|(n, _)| *n == u || n.eq_ignore_ascii_case(u))
        .map(|(_, f)| *f)
}

/// The sensor whose signal a column's bracketed unit is (`DMS1 [µε]` a strain): a unit only
/// one sensor's signal has (not `1`, `-` or `m`, which other columns have too).
fn kind_of_unit(column: &str) -> Option<SensorKind> {
    kind_of_signal_unit(&base_and_unit(column).1?)
}

/// The sensor whose signal `unit` is, when only one sensor's signal has it.
fn kind_of_signal_unit(unit: &str) -> Option<SensorKind> {
    if ["1", "-", "m"].contains(&unit.trim()) {
        return None;
    }
    let mut kinds = [
        SensorKind::Strain,
        SensorKind::Laser,
        SensorKind::Accelerometer,
    ]
    .into_iter()
    .filter(|k| signal_unit_factor(*k, unit).is_some());
    match (kinds.next(), kinds.next()) {
        (Some(k), None) => Some(k),
        _ => None,
    }
}

/// A column name's base and bracketed unit: `Time [ms]` → (`time`, Some(`ms`)).
fn base_and_unit(name: &str) -> (String, Option<String>) {
    let name = name.trim();
    let (base, unit) = match name.find(['[', '(']) {
        Some(i) => {
            let close = if name[i..].starts_with('[') { ']' } else { ')' };
            let unit = name[i + 1..]
                .split(close)
                .next()
                .map(|u| u.trim().to_string());
            (&name[..i], unit)
        }
        None => (name, None),
    };
    (base.trim().to_lowercase().replace(' ', "_"), unit)
}

/// The columns that are read silently besides the time and the signal.
const KNOWN_EXTRA: [&str; 7] = [
    "phi_rad",
    "a_t_mps2",
    "p0_pa",
    "wheel_angle_rad",
    "speed_kmh",
    flexring::sensor::lateral::LATERAL_COLUMNS[0].0,
    flexring::sensor::lateral::LATERAL_COLUMNS[1].0,
];

/// A record's header, resolved: which column is what, and the factors to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// The column names, as written.
    pub columns: Vec<String>,
    /// The time column.
    pub time: Option<usize>,
    /// The `phi_rad` column.
    pub angle: Option<usize>,
    /// The signal column.
    pub signal: usize,
    /// The sensor.
    pub kind: SensorKind,
    /// The `p0_pa` column.
    pub p0: Option<usize>,
    /// The `wheel_angle_rad` column (an encoder).
    pub wheel_angle: Option<usize>,
    /// The `speed_kmh` column (the wheel's speed).
    pub speed: Option<usize>,
    /// The lateral channel of the signal's sensor
    /// ([`flexring::sensor::lateral::LATERAL_COLUMNS`]: `strain_diff` beside a strain,
    /// `a_y_mps2` beside an acceleration).
    pub lateral: Option<usize>,
    /// Columns that are not read (for a note).
    pub ignored: Vec<String>,
    /// Factor of the time column to seconds.
    pub time_factor: f64,
    /// Factor of the signal column to SI.
    pub signal_factor: f64,
    /// The lateral column's factor to SI (its own unit, else the signal's).
    pub lateral_factor: f64,
    /// The header's line (1-based; 0 for Parquet).
    pub line: usize,
}

impl Header {
    /// Resolves the columns of a header (see the module docs).
    pub fn resolve(
        columns: Vec<String>,
        opts: &ColumnOptions,
        name: &str,
        line: usize,
    ) -> Result<Header> {
        let err = |m: String| record_error(name, line, m);
        // A column by its name: as written, then in any case, then without its unit
        // (`--signal-column DMS1` finds `DMS1 [µε]`).
        let find = |want: &str| {
            columns
                .iter()
                .position(|c| c.trim() == want)
                .or_else(|| {
                    columns
                        .iter()
                        .position(|c| c.trim().eq_ignore_ascii_case(want))
                })
                .or_else(|| {
                    let (want, _) = base_and_unit(want);
                    columns.iter().position(|c| base_and_unit(c).0 == want)
                })
        };
        let mut seen = std::collections::BTreeSet::new();
        for c in &columns {
            if !seen.insert(c.trim()) {
                return Err(err(format!("the column `{}` appears twice", quote(c))));
            }
        }
        // Time.
        let time = match &opts.time_column {
            Some(t) => Some(find(t).ok_or_else(|| {
                err(format!(
                    "no column `{}` (--time-column); the columns: {}",
                    quote(t),
                    list(&columns)
                ))
            })?),
            None => find("t_s").or_else(|| {
                columns.iter().position(|c| {
                    let (b, _) = base_and_unit(c);
                    b == "time" || b == "t"
                })
            }),
        };
        let angle = find("phi_rad");
        // Signal.
        // A signal by its name's base (`Strain`, `Strain [ue]`, `dz [mm]`), else by a unit
        // only one sensor's signal has (`DMS1 [µε]`).
        let by_base = |c: &str| -> Option<SensorKind> {
            let (b, u) = base_and_unit(c);
            match (b.as_str(), u) {
                ("strain", _) => Some(SensorKind::Strain),
                ("dz" | "w", Some(_)) => Some(SensorKind::Laser),
                ("a_r", Some(_)) => Some(SensorKind::Accelerometer),
                _ => None,
            }
        };
        let (signal, named_kind) = match &opts.signal_column {
            Some(s) => {
                let i = find(s).ok_or_else(|| {
                    err(format!(
                        "no column `{}` (--signal-column); the columns: {}",
                        quote(s),
                        list(&columns)
                    ))
                })?;
                (
                    i,
                    SensorKind::from_signal_column(columns[i].trim())
                        .or_else(|| by_base(&columns[i]))
                        .or_else(|| kind_of_unit(&columns[i])),
                )
            }
            None => {
                let others = || columns.iter().enumerate().filter(|(i, _)| Some(*i) != time);
                let mut found: Vec<(usize, SensorKind)> = others()
                    .filter_map(|(i, c)| {
                        SIGNAL_COLUMNS
                            .iter()
                            .find(|(n, _)| *n == c.trim())
                            .map(|(_, k)| (i, *k))
                            .or_else(|| by_base(c).map(|k| (i, k)))
                    })
                    .collect();
                if found.is_empty() {
                    found = others()
                        .filter_map(|(i, c)| kind_of_unit(c).map(|k| (i, k)))
                        .collect();
                }
                match found.as_slice() {
                    [one] => (one.0, Some(one.1)),
                    [] => {
                        return Err(err(format!(
                            "no signal column (strain, dz_m, w_m or a_r_mps2, or give --signal-column); the columns: {}",
                            list(&columns)
                        )));
                    }
                    [a, b, ..] => {
                        return Err(err(format!(
                            "two signal columns, `{}` and `{}`: choose one with --signal-column",
                            quote(&columns[a.0]),
                            quote(&columns[b.0])
                        )));
                    }
                }
            }
        };
        let kind = match (named_kind, opts.sensor) {
            (Some(k), Some(s)) if k != s => {
                return Err(err(format!(
                    "--sensor {} but the signal column `{}` is a {} signal",
                    s.name(),
                    quote(&columns[signal]),
                    k.name()
                )));
            }
            (Some(k), _) | (None, Some(k)) => k,
            // `--signal-unit ue` says a strain as a bracketed unit would.
            (None, None)
                if let Some(k) = opts.signal_unit.as_deref().and_then(kind_of_signal_unit) =>
            {
                k
            }
            (None, None) => {
                return Err(err(format!(
                    "the signal column `{}` does not say its sensor: give --sensor",
                    quote(&columns[signal])
                )));
            }
        };
        // Units.
        let time_factor = match time {
            None => 1.0,
            Some(t) => {
                let unit = opts
                    .time_unit
                    .clone()
                    .or_else(|| base_and_unit(&columns[t]).1);
                match unit {
                    None => 1.0,
                    Some(u) => time_unit_factor(&u).ok_or_else(|| {
                        err(format!("time unit `{}`: use s, ms or us", quote(&u)))
                    })?,
                }
            }
        };
        let signal_factor = {
            let exact = SIGNAL_COLUMNS
                .iter()
                .any(|(n, _)| *n == columns[signal].trim());
            let unit = opts.signal_unit.clone().or_else(|| {
                (!exact)
                    .then(|| base_and_unit(&columns[signal]).1)
                    .flatten()
            });
            match unit {
                None => 1.0,
                Some(u) => signal_unit_factor(kind, &u).ok_or_else(|| {
                    let allowed: Vec<&str> = signal_units(kind).iter().map(|(n, _)| *n).collect();
                    err(format!(
                        "{} signal unit `{}`: use {}",
                        kind.name(),
                        quote(&u),
                        allowed.join(", ")
                    ))
                })?,
            }
        };
        let p0 = find("p0_pa");
        let (wheel_angle, speed) = (find("wheel_angle_rad"), find("speed_kmh"));
        // The lateral channel of the signal's sensor: its name, bare or with a bracketed unit
        // (`strain_diff [ue]`); in its own unit, else in the signal's (`--signal-unit`, the
        // signal column's bracket): one sensor's two channels.
        let lateral = flexring::sensor::lateral::LATERAL_COLUMNS
            .iter()
            .find(|(_, k)| *k == kind)
            .and_then(|(c, _)| {
                columns
                    .iter()
                    .position(|n| n.trim() == *c || base_and_unit(n).0 == *c)
            });
        let lateral_factor = match lateral {
            None => 1.0,
            Some(l) => match base_and_unit(&columns[l]).1 {
                None => signal_factor,
                Some(u) => signal_unit_factor(kind, &u).ok_or_else(|| {
                    let allowed: Vec<&str> = signal_units(kind).iter().map(|(n, _)| *n).collect();
                    err(format!(
                        "the lateral column `{}`: {} unit `{}`: use {}",
                        quote(&columns[l]),
                        kind.name(),
                        quote(&u),
                        allowed.join(", ")
                    ))
                })?,
            },
        };
        let ignored = columns
            .iter()
            .enumerate()
            .filter(|(i, c)| {
                Some(*i) != time
                    && *i != signal
                    && Some(*i) != angle
                    && Some(*i) != p0
                    && Some(*i) != lateral
                    && !KNOWN_EXTRA.contains(&c.trim())
                    && !(SIGNAL_COLUMNS.iter().any(|(n, _)| *n == c.trim())
                        && opts.signal_column.is_some())
            })
            .map(|(_, c)| c.trim().to_string())
            .collect();
        if time.is_none() && angle.is_none() {
            return Err(err(format!(
                "no time column (t_s, a `Time [unit]` column, or give --time-column) and no phi_rad; the columns: {}",
                list(&columns)
            )));
        }
        Ok(Header {
            columns,
            time,
            angle,
            signal,
            kind,
            p0,
            wheel_angle,
            speed,
            lateral,
            ignored,
            time_factor,
            signal_factor,
            lateral_factor,
            line,
        })
    }
}

/// A value quoted in a message: at most 80 characters.
pub fn quote(s: &str) -> String {
    let s = s.trim();
    if s.chars().count() <= 80 {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(77).collect::<String>())
    }
}

fn list(columns: &[String]) -> String {
    quote(
        &columns
            .iter()
            .map(|c| c.trim())
            .collect::<Vec<_>>()
            .join(", "),
    )
}

/// One row, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Its line (1-based; the row number for Parquet).
    pub line: usize,
    /// Time \[s\].
    pub t_s: Option<f64>,
    /// Angle \[rad\].
    pub phi_rad: Option<f64>,
    /// The signal (SI).
    pub y: f64,
    /// Pressure \[Pa\].
    pub p0_pa: Option<f64>,
    /// Wheel angle \[rad\].
    pub wheel_angle_rad: Option<f64>,
    /// Wheel speed \[km/h\].
    pub speed_kmh: Option<f64>,
    /// The lateral channel (SI: strain, m/s²).
    pub lateral: Option<f64>,
}

/// Where rows come from: a CSV stream or a Parquet table.
enum Rows<R: BufRead> {
    Csv {
        rdr: Box<csv::Reader<LineLimit<R>>>,
        record: csv::StringRecord,
        /// File line of the csv reader's line 1.
        first_line: usize,
        delimiter: u8,
    },
    #[cfg_attr(not(feature = "parquet"), allow(dead_code))]
    Table { rows: std::vec::IntoIter<Row> },
}

/// A record being read: its conditions and header, then its rows one by one (a stream:
/// memory does not grow with the file).
pub struct RecordReader<R: BufRead> {
    name: String,
    /// The `# key=value` lines before the header, with their line numbers (Parquet: the
    /// key–value metadata, line 0).
    pub conditions: Vec<(String, String, usize)>,
    /// The header.
    pub header: Header,
    rows: Rows<R>,
}

/// A file's reader: a CSV stream or a Parquet table.
pub type FileReader = RecordReader<std::io::BufReader<Box<dyn Read>>>;

impl<R: BufRead> RecordReader<R> {
    /// Reads a CSV record's condition lines and header from `r`.
    pub fn csv(mut r: R, name: &str, opts: &ColumnOptions) -> Result<RecordReader<R>> {
        let Some((header_line, ln, conditions)) = read_preamble(&mut r, name)? else {
            return Err(record_error(name, 0, "empty record: no header line".into()));
        };
        let delimiter = detect_delimiter(&header_line);
        let columns: Vec<String> = {
            let mut h = csv::ReaderBuilder::new()
                .delimiter(delimiter)
                .has_headers(false)
                .from_reader(header_line.as_bytes());
            let mut rec = csv::StringRecord::new();
            h.read_record(&mut rec)
                .map_err(|e| record_error(name, ln, format!("the header does not parse: {e}")))?;
            rec.iter().map(|c| c.trim().to_string()).collect()
        };
        let (columns, units_row) = match units_row(&mut r, delimiter, columns.len()) {
            Some(units) => (
                with_units(columns, &units).map_err(|m| record_error(name, ln + 1, m))?,
                1,
            ),
            None => (columns, 0),
        };
        let header = Header::resolve(columns, opts, name, ln)?;
        let ln = ln + units_row;
        let rdr = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(LineLimit::new(r));
        Ok(RecordReader {
            name: name.to_string(),
            conditions,
            header,
            rows: Rows::Csv {
                rdr: Box::new(rdr),
                record: csv::StringRecord::new(),
                first_line: ln + 1,
                delimiter,
            },
        })
    }

    /// A reader over rows already read (Parquet).
    #[cfg_attr(not(feature = "parquet"), allow(dead_code))]
    pub(crate) fn table(
        name: &str,
        conditions: Vec<(String, String, usize)>,
        header: Header,
        rows: Vec<Row>,
    ) -> RecordReader<R> {
        RecordReader {
            name: name.to_string(),
            conditions,
            header,
            rows: Rows::Table {
                rows: rows.into_iter(),
            },
        }
    }

    /// The record's name (its path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value of a condition line, with its line (the last, if several).
    pub fn condition(&self, key: &str) -> Option<(&str, usize)> {
        self.conditions
            .iter()
            .rev()
            .find(|(k, _, _)| k == key)
            .map(|(_, v, l)| (v.as_str(), *l))
    }

    /// A note on the columns that are not read, if any (the commands print it on stderr).
    pub fn note(&self) -> Option<String> {
        (!self.header.ignored.is_empty()).then(|| {
            format!(
                "{}: ignoring column(s) {}",
                self.name,
                quote(&self.header.ignored.join(", "))
            )
        })
    }

    /// The next row, in SI; None at the end. A row with a field that is not a number, or
    /// another number of fields than the header, is an error naming the file, the line and the column.
    pub fn next_row(&mut self) -> Result<Option<Row>> {
        let (rdr, record, first_line, delimiter) = match &mut self.rows {
            Rows::Table { rows } => return Ok(rows.next()),
            Rows::Csv {
                rdr,
                record,
                first_line,
                delimiter,
            } => (rdr, record, *first_line, *delimiter),
        };
        let name = &self.name;
        let more = rdr.read_record(record).map_err(|e| {
            let line = e
                .position()
                .map_or(0, |p| first_line + p.line() as usize - 1);
            let message = format!("unreadable row: {e}");
            match e.into_kind() {
                // Reading failed (or a line is too long): the stream cannot go on.
                csv::ErrorKind::Io(source) => IoError::File {
                    path: name.to_string(),
                    action: "read",
                    source,
                },
                _ => record_error(name, line, message),
            }
        })?;
        if !more {
            return Ok(None);
        }
        let line = record
            .position()
            .map_or(0, |p| first_line + p.line() as usize - 1);
        let h = &self.header;
        if record.len() == 1 && record.get(0).is_some_and(|f| f.trim().is_empty()) {
            return self.next_row(); // a blank line
        }
        if record.iter().any(|f| f.contains('\0')) {
            return Err(record_error(
                name,
                line,
                format!("a NUL byte, or a line longer than {MAX_LINE_BYTES} bytes (cut there)"),
            ));
        }
        if record.len() != h.columns.len() {
            return Err(record_error(
                name,
                line,
                format!(
                    "{} fields, the header has {}",
                    record.len(),
                    h.columns.len()
                ),
            ));
        }
        let value = |c: usize| -> Result<f64> {
            let f = record.get(c).unwrap_or("").trim();
            // A decimal comma too, in a file whose delimiter is not the comma.
            let v = parse_number(f, delimiter);
            v.ok_or_else(|| {
                record_error(
                    name,
                    line,
                    format!(
                        "`{}` in column `{}` is not a number",
                        quote(f),
                        quote(&h.columns[c])
                    ),
                )
            })
        };
        Ok(Some(Row {
            line,
            t_s: h.time.map(&value).transpose()?.map(|t| t * h.time_factor),
            phi_rad: h.angle.map(&value).transpose()?,
            y: value(h.signal)? * h.signal_factor,
            p0_pa: h.p0.map(&value).transpose()?,
            wheel_angle_rad: h.wheel_angle.map(&value).transpose()?,
            speed_kmh: h.speed.map(&value).transpose()?,
            // A lateral cell that is empty or not a number is a missing lateral sample: the
            // in-plane one stands, and only that revolution's lateral estimate is lost.
            lateral: h.lateral.map(|c| {
                parse_number(record.get(c).unwrap_or("").trim(), delimiter)
                    .map_or(f64::NAN, |v| v * h.lateral_factor)
            }),
        }))
    }
}

#[cfg(test)]
mod tests;
