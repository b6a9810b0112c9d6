//! Lab records (`flexring fit --data`, Python's `fit`): the standard measurements of a tire
//! lab as CSV, one kind per file, known by its header
//! ([`flexring::inverse::identify::LabKind::columns`]: `fz_n,deflection_m`;
//! `fz_n,p0_pa,contact_length_m`; `mode,natural_frequency_hz`; `slip,fx_n`, in any order),
//! with the conditions `# fz_n=` (a slip curve's load) and `# noise=` (the standard deviation
//! of one value, in its unit), which `FILE:key=value` overrides may give too.

use crate::{IoError, Result, record_error};
use flexring::inverse::identify::{LabKind, LabRecord};

/// The most points of a lab record.
pub const MAX_LAB_POINTS: usize = 100_000;

/// The conditions a lab record may have.
pub const LAB_CONDITIONS: [&str; 2] = ["fz_n", "noise"];

/// The lab record in the CSV file `path` (with `overrides`), or None when its header is not
/// a lab record's (a sensor record, to be read as one). At most [`crate::MAX_TEXT_BYTES`].
pub fn read_lab_record(
    path: &std::path::Path,
    overrides: &[(String, String)],
) -> Result<Option<LabRecord>> {
    let name = path.display().to_string();
    if name.ends_with(".parquet") {
        return Ok(None);
    }
    let file = std::fs::File::open(path).map_err(|source| IoError::File {
        path: name.clone(),
        action: "read",
        source,
    })?;
    let file = crate::reader::LineEnds::new(std::io::Read::take(file, crate::MAX_TEXT_BYTES));
    lab_record_from_csv(file, &name, overrides)
}

/// [`read_lab_record`] from a reader called `name` in errors.
pub fn lab_record_from_csv(
    reader: impl std::io::Read,
    name: &str,
    overrides: &[(String, String)],
) -> Result<Option<LabRecord>> {
    let kind_of = |names: &[String]| {
        let names: Vec<&str> = names.iter().map(|n| n.trim()).collect();
        LabKind::of_columns(&names)
    };
    // An empty file, or one of another kind, is left to the sensor records' reader.
    let t = match crate::cases::csv_cells(reader, name, MAX_LAB_POINTS, "points", |n| {
        kind_of(n).is_some()
    })? {
        Some(t) => t,
        None => return Ok(None),
    };
    let kind = kind_of(&t.names).expect("accepted");
    let names: Vec<&str> = t.names.iter().map(|n| n.trim()).collect();
    let number = |text: &str, line: usize, what: &str| -> Result<f64> {
        crate::reader::parse_number(text, t.delimiter)
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                record_error(
                    name,
                    line,
                    format!(
                        "{what}: `{}` is not a finite number",
                        crate::reader::quote(text)
                    ),
                )
            })
    };
    let mut fz_n = None;
    let mut noise = None;
    for (k, v, line) in t
        .conditions
        .iter()
        .map(|(k, v, l)| (k.as_str(), v.as_str(), *l))
        .chain(overrides.iter().map(|(k, v)| (k.as_str(), v.as_str(), 0)))
    {
        // An override that contradicts the sheet's own condition is refused: which is the
        // truth is the user's to say.
        let set = |slot: &mut Option<f64>, x: f64| -> Result<()> {
            match *slot {
                Some(old) if line == 0 && old != x => Err(record_error(
                    name,
                    0,
                    format!(
                        "the override `{k}={v}` contradicts the sheet's `# {k}={old}`: \
                         give one (edit the sheet, or drop the override)"
                    ),
                )),
                _ => {
                    *slot = Some(x);
                    Ok(())
                }
            }
        };
        match k {
            "fz_n" => set(&mut fz_n, number(v, line, "fz_n")?)?,
            "noise" => set(&mut noise, number(v, line, "noise")?)?,
            _ if line == 0 => {
                return Err(record_error(
                    name,
                    0,
                    format!(
                        "`{k}` is not a condition of a {} record (known: {})",
                        kind.name(),
                        LAB_CONDITIONS.join(", ")
                    ),
                ));
            }
            // Other `#` lines of a lab sheet are notes.
            _ => {}
        }
    }
    let cols: Vec<usize> = kind
        .columns()
        .iter()
        .map(|c| {
            names
                .iter()
                .position(|n| n == c)
                .expect("of_columns matched")
        })
        .collect();
    let (value_col, inputs) = cols.split_last().expect("two or three columns");
    let mut x = Vec::with_capacity(t.rows.len());
    let mut y = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let mut p = [0.0; 2];
        for (j, c) in inputs.iter().enumerate() {
            p[j] = number(&cells[*c], *line, &t.names[*c])?;
        }
        let v = number(&cells[*value_col], *line, &t.names[*value_col])?;
        LabRecord::check_point(kind, p, v, flexring::config::MAX_MODES)
            .map_err(|e| record_error(name, *line, e.to_string()))?;
        x.push(p);
        y.push(v);
    }
    let rec = LabRecord {
        name: name.to_string(),
        kind,
        x,
        y,
        fz_n,
        noise,
    };
    rec.check(flexring::config::MAX_MODES)
        .map_err(|e| record_error(name, t.header_line, e.to_string()))?;
    Ok(Some(rec))
}

/// A lab record as CSV (what `flexring characterize --out-dir` writes): its conditions as
/// `# key=value` lines, the header, one point per line in shortest round-trip notation.
pub fn lab_record_to_csv(r: &LabRecord) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    if let Some(f) = r.fz_n {
        let _ = writeln!(s, "# fz_n={f:?}");
    }
    if let Some(n) = r.noise {
        let _ = writeln!(s, "# noise={n:?}");
    }
    let cols = r.kind.columns();
    let _ = writeln!(s, "{}", cols.join(","));
    for (x, y) in r.x.iter().zip(&r.y) {
        for v in &x[..cols.len() - 1] {
            // A mode number is an integer.
            if r.kind == LabKind::Modes {
                let _ = write!(s, "{},", *v as i64);
            } else {
                let _ = write!(s, "{v:?},");
            }
        }
        let _ = writeln!(s, "{y:?}");
    }
    s
}
