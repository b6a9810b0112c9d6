//! Case tables: the cases of a sweep read from CSV or Parquet columns of sweep keys.

use crate::table::CellRow;
use crate::{IoError, Result};
use flexring_sweep::{Cases, SweepKey, Values};

/// The most rows a case table may have.
pub const MAX_CASE_ROWS: usize = 10_000_000;

/// Columns of a case table: each a key ([`flexring_sweep::SWEEP_KEYS`]) and its values as
/// text cells, with the line of each row (for the errors); with a `delimiter` other than the
/// comma, a cell may have a decimal comma.
fn cases_from_cells(
    path: &str,
    header_line: usize,
    names: &[String],
    rows: &[CellRow],
    delimiter: u8,
) -> Result<Cases> {
    let mut axes = Vec::with_capacity(names.len());
    for (c, name) in names.iter().enumerate() {
        let key = SweepKey::from_name(name.trim()).map_err(|_| {
            crate::record_error(
                path,
                header_line,
                format!(
                    "column `{}` is not a sweep key (known: {})",
                    crate::reader::quote(name),
                    flexring_sweep::SWEEP_KEYS.join(", ")
                ),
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
                let x = crate::reader::parse_number(&r[c], delimiter)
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
            return cases_from_cells(path, 0, &names, &rows, b',');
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
    let file = crate::reader::LineEnds::new(std::io::Read::take(file, crate::MAX_TEXT_BYTES));
    cases_from_csv(file, path)
}

/// A CSV case table from `reader` (called `path` in errors), as [`read_cases`] reads it: a
/// header of keys after any `#` lines, then the cells (`csv_cells`), at most
/// [`MAX_CASE_ROWS`] cases.
pub fn cases_from_csv(reader: impl std::io::Read, path: &str) -> Result<Cases> {
    let t =
        csv_cells(reader, path, MAX_CASE_ROWS, "cases", |_| true)?.expect("every header accepted");
    cases_from_cells(path, t.header_line, &t.names, &t.rows, t.delimiter)
}

/// A CSV table as text cells: its header's names and line, the `# key=value` lines before
/// it, and its rows with their lines.
pub(crate) struct CellTable {
    pub(crate) names: Vec<String>,
    pub(crate) header_line: usize,
    pub(crate) conditions: Vec<(String, String, usize)>,
    pub(crate) rows: Vec<CellRow>,
    /// The cell delimiter (`,`, `;` or a tab): with another than the comma a cell may have a
    /// decimal comma.
    pub(crate) delimiter: u8,
}

/// The cells of a CSV table (case tables, lab records): a header after any `#` lines (at most
/// [`crate::MAX_PREAMBLE_BYTES`] of them), cells separated by commas, semicolons or tabs (the
/// header's most frequent), lines of at most [`crate::reader::MAX_LINE_BYTES`], at most
/// `max_rows` rows (`what` in the error), blank lines skipped; None, with nothing read past
/// the header, when `accept` refuses its names (a file of another kind). Errors name the
/// line and quote at most 80 characters of it.
pub(crate) fn csv_cells(
    reader: impl std::io::Read,
    path: &str,
    max_rows: usize,
    what: &str,
    accept: impl Fn(&[String]) -> bool,
) -> Result<Option<CellTable>> {
    use crate::reader::{LineLimit, detect_delimiter, read_preamble};
    let mut r = std::io::BufReader::new(reader);
    let Some((header, ln, conditions)) = read_preamble(&mut r, path)? else {
        if !accept(&[]) {
            return Ok(None);
        }
        return Err(crate::record_error(path, 0, "no header line".into()));
    };
    let header = header.trim().to_string();
    let delimiter = detect_delimiter(&header);
    let names: Vec<String> = header
        .split(delimiter as char)
        .map(|c| c.trim().trim_matches('"').to_string())
        .collect();
    if !accept(&names) {
        return Ok(None);
    }
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(LineLimit::new(r));
    let mut rows = Vec::new();
    let mut rec = csv::StringRecord::new();
    loop {
        let more = rdr.read_record(&mut rec).map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize + ln);
            crate::record_error(path, line, e.to_string())
        })?;
        if !more {
            break;
        }
        let line = rec.position().map_or(0, |p| p.line() as usize + ln);
        if rec.iter().all(str::is_empty) {
            continue;
        }
        if rec.len() != names.len() {
            return Err(crate::record_error(
                path,
                line,
                format!(
                    "{} cells where the header has {} (`{}`)",
                    rec.len(),
                    names.len(),
                    crate::reader::quote(&rec.iter().collect::<Vec<_>>().join(","))
                ),
            ));
        }
        if rows.len() >= max_rows {
            return Err(crate::record_error(
                path,
                line,
                format!("more than {max_rows} {what}"),
            ));
        }
        rows.push((line, rec.iter().map(String::from).collect::<Vec<_>>()));
    }
    Ok(Some(CellTable {
        names,
        header_line: ln,
        delimiter,
        conditions,
        rows,
    }))
}
