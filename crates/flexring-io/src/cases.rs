//! Case tables: the cases of a sweep read from CSV or Parquet columns of sweep keys.

use crate::table::CellRow;
use crate::{IoError, Result};
use flexring_sweep::{Cases, SweepKey, Values};

/// The most rows a case table may have.
pub const MAX_CASE_ROWS: usize = 10_000_000;

/// Columns of a case table: each a key ([`flexring_sweep::SWEEP_KEYS`]) and its values as
/// text cells, with the line of each row (for the errors).
fn cases_from_cells(path: &str, names: &[String], rows: &[CellRow]) -> Result<Cases> {
    let mut axes = Vec::with_capacity(names.len());
    for (c, name) in names.iter().enumerate() {
        let key = SweepKey::from_name(name.trim()).map_err(|e| {
            crate::record_error(
                path,
                1,
                format!("column `{}`: {e}", crate::reader::quote(name)),
            )
        })?;
        let values = if key == SweepKey::Preset {
            let mut v = Vec::with_capacity(rows.len());
            for (line, r) in rows {
                v.push(flexring::Preset::from_name(r[c].trim()).map_err(|e| {
                    crate::record_error(path, *line, format!("column `preset`: {e}"))
                })?);
            }
            Values::Presets(v)
        } else {
            let mut v = Vec::with_capacity(rows.len());
            for (line, r) in rows {
                let x = r[c]
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        crate::record_error(
                            path,
                            *line,
                            format!(
                                "column `{name}`: `{}` is not a finite number",
                                crate::reader::quote(&r[c])
                            ),
                        )
                    })?;
                v.push(x);
            }
            Values::Numbers(v)
        };
        axes.push(flexring_sweep::Axis { key, values });
    }
    Cases::table(axes).map_err(|error| IoError::Sweep {
        source_name: path.to_string(),
        error,
    })
}

/// Reads a case table: CSV (a header of keys, one case per line; `#` lines skipped) or
/// Parquet (`.parquet`: float or integer columns, `preset` as text), at most
/// [`MAX_CASE_ROWS`] rows. Every column must be a sweep key.
pub fn read_cases(path: &str) -> Result<Cases> {
    if path.ends_with(".parquet") {
        #[cfg(feature = "parquet")]
        {
            let (names, rows) = crate::parquet_io::read_cells(path, MAX_CASE_ROWS)?;
            return cases_from_cells(path, &names, &rows);
        }
        #[cfg(not(feature = "parquet"))]
        return Err(crate::record_error(
            path,
            0,
            "this build of flexring has no Parquet (the `parquet` feature)".into(),
        ));
    }
    let file = std::fs::File::open(path).map_err(|source| IoError::File {
        path: path.to_string(),
        action: "read",
        source,
    })?;
    cases_from_csv(std::io::Read::take(file, crate::MAX_TEXT_BYTES), path)
}

/// A CSV case table from `reader` (called `path` in errors), as [`read_cases`] reads it.
pub fn cases_from_csv(reader: impl std::io::Read, path: &str) -> Result<Cases> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(reader));
    let bad = |line: usize, e: csv::Error| crate::record_error(path, line, e.to_string());
    let names: Vec<String> = r
        .headers()
        .map_err(|e| bad(1, e))?
        .iter()
        .map(|h| h.trim_start_matches('\u{feff}').to_string())
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| bad(0, e))?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if rows.len() >= MAX_CASE_ROWS {
            return Err(crate::record_error(
                path,
                line,
                format!("more than {MAX_CASE_ROWS} cases"),
            ));
        }
        rows.push((line, rec.iter().map(String::from).collect::<Vec<_>>()));
    }
    cases_from_cells(path, &names, &rows)
}
