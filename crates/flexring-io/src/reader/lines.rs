//! The lines of a text record, as every reader of flexring takes them: bounded line
//! lengths, line ends of any system, the lines before a header, the delimiter, and a units
//! row under the header.

use super::{MAX_LINE_BYTES, base_and_unit};
use crate::{IoError, Result, record_error};
use std::io::{BufRead, Read};

/// A reader that cuts a line longer than [`MAX_LINE_BYTES`]: its first
/// [`MAX_LINE_BYTES`] bytes pass, then a NUL byte (which no number contains, so the row does
/// not parse), and the rest is dropped up to the next line end. A file without line ends
/// (`/dev/zero`) or one over-long line costs a bounded read and one unreadable row, and the
/// rows after it are read as usual.
pub struct LineLimit<R> {
    inner: R,
    since_newline: usize,
    skipping: bool,
}

impl<R> LineLimit<R> {
    pub(crate) fn new(inner: R) -> LineLimit<R> {
        LineLimit {
            inner,
            since_newline: 0,
            skipping: false,
        }
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        loop {
            let n = self.inner.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            // Compacted in place: the bytes kept move to the front.
            let mut kept = 0;
            for i in 0..n {
                let b = buf[i];
                if b == b'\n' {
                    self.since_newline = 0;
                    self.skipping = false;
                } else if self.skipping {
                    continue;
                } else {
                    self.since_newline += 1;
                    if self.since_newline > MAX_LINE_BYTES {
                        self.skipping = true;
                        buf[kept] = 0;
                        kept += 1;
                        continue;
                    }
                }
                buf[kept] = b;
                kept += 1;
            }
            if kept > 0 {
                return Ok(kept);
            }
        }
    }
}

/// A reader that ends lines as the rest of flexring reads them: a lone CR (old Mac files)
/// becomes LF, and CR LF one LF, so that a CR-only file is read line by line (it was one
/// line: "0 samples") and line numbers stay those of the file.
pub struct LineEnds<R> {
    inner: R,
    after_cr: bool,
}

impl<R> LineEnds<R> {
    /// Wraps `inner`.
    pub fn new(inner: R) -> LineEnds<R> {
        LineEnds {
            inner,
            after_cr: false,
        }
    }
}

impl<R: Read> Read for LineEnds<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        loop {
            let n = self.inner.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            let mut kept = 0;
            for i in 0..n {
                let b = buf[i];
                let after_cr = std::mem::replace(&mut self.after_cr, b == b'\r');
                match b {
                    // The LF of a CR LF: the CR already ended the line.
                    b'\n' if after_cr => continue,
                    b'\r' => buf[kept] = b'\n',
                    _ => buf[kept] = b,
                }
                kept += 1;
            }
            if kept > 0 {
                return Ok(kept);
            }
        }
    }
}

/// Reads one line (at most [`MAX_LINE_BYTES`]); None at the end.
pub(crate) fn read_line<R: BufRead>(
    r: &mut R,
    name: &str,
    ln: usize,
    buf: &mut Vec<u8>,
) -> Result<Option<()>> {
    buf.clear();
    let n = r
        .by_ref()
        .take(MAX_LINE_BYTES as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|source| IoError::File {
            path: name.to_string(),
            action: "read",
            source,
        })?;
    if n == 0 {
        return Ok(None);
    }
    if buf.len() > MAX_LINE_BYTES {
        return Err(record_error(
            name,
            ln,
            format!("a line longer than {MAX_LINE_BYTES} bytes"),
        ));
    }
    Ok(Some(()))
}

/// A header line, its line number, and the `# key=value` lines before it with theirs.
pub(crate) type Preamble = (String, usize, Vec<(String, String, usize)>);

/// The lines before a header, as records and case tables have them (the one reader of
/// both): blank lines and `#` lines (the `# key=value` ones kept, with their line numbers),
/// at most [`crate::MAX_PREAMBLE_BYTES`] of them. Returns the header line (a byte-order mark
/// removed), its line number and the conditions; None at the end of the input.
pub(crate) fn read_preamble<R: BufRead>(r: &mut R, name: &str) -> Result<Option<Preamble>> {
    let mut conditions = vec![];
    let mut buf = vec![];
    let mut ln = 0;
    let mut preamble = 0;
    loop {
        ln += 1;
        if read_line(r, name, ln, &mut buf)?.is_none() {
            return Ok(None);
        }
        preamble += buf.len();
        if preamble > crate::bounded::MAX_PREAMBLE_BYTES {
            return Err(record_error(
                name,
                ln,
                format!(
                    "more than {} bytes before the header line",
                    crate::bounded::MAX_PREAMBLE_BYTES
                ),
            ));
        }
        let text = String::from_utf8_lossy(&buf).into_owned();
        let text = if ln == 1 {
            text.trim_start_matches('\u{feff}').to_string()
        } else {
            text
        };
        let t = text.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            if let Some((k, v)) = c.split_once('=') {
                conditions.push((k.trim().to_string(), v.trim().to_string(), ln));
            }
            continue;
        }
        return Ok(Some((text, ln, conditions)));
    }
}

/// The units row under a header, if the next line is one: as many cells as the header, none
/// a number but `1` (the dimensionless unit), some not empty (`s;µε`, `[s],[ue]`, `s,1`). It is consumed; any other line is left to
/// be read. Only a line already in `r`'s buffer is looked at (a units row is short).
pub(super) fn units_row<R: BufRead>(
    r: &mut R,
    delimiter: u8,
    columns: usize,
) -> Option<Vec<String>> {
    let buf = r.fill_buf().ok()?;
    let end = buf.iter().position(|b| *b == b'\n')?;
    let line = std::str::from_utf8(&buf[..end]).ok()?;
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .from_reader(line.as_bytes());
    let mut rec = csv::StringRecord::new();
    rdr.read_record(&mut rec).ok()?;
    let cells: Vec<String> = rec
        .iter()
        .map(|c| {
            let c = c.trim();
            c.strip_prefix(['[', '('])
                .and_then(|c| c.strip_suffix([']', ')']))
                .unwrap_or(c)
                .trim()
                .to_string()
        })
        .collect();
    // A cell `1` is the dimensionless unit; a row of numbers only (decimal commas too) is
    // data.
    let number = |c: &String| parse_number(c, delimiter).is_some();
    let is_units = cells.len() == columns
        && cells.iter().any(|c| !c.is_empty() && !number(c))
        && cells
            .iter()
            .all(|c| !c.starts_with('#') && (c == "1" || !number(c)));
    if !is_units {
        return None;
    }
    r.consume(end + 1);
    Some(cells)
}

/// A cell's number: `0.5`, or with a delimiter that is not the comma a decimal comma
/// (`0,5`). The one rule of records, units rows and lab sheets.
pub(crate) fn parse_number(cell: &str, delimiter: u8) -> Option<f64> {
    let f = cell.trim();
    f.parse::<f64>().ok().or_else(|| {
        (delimiter != b',' && f.matches(',').count() == 1)
            .then(|| f.replace(',', ".").parse::<f64>().ok())
            .flatten()
    })
}

/// The columns with the units of a units row (`Time` and `ms` → `Time [ms]`); a column with
/// its own bracketed unit or one in its name (`t_s`, `dz_m`), or an empty unit cell, stays as
/// it is. A bracketed unit the row contradicts is an error (the message).
pub(super) fn with_units(
    columns: Vec<String>,
    units: &[String],
) -> std::result::Result<Vec<String>, String> {
    columns
        .into_iter()
        .zip(units)
        .map(|(c, u)| {
            if let Some(own) = base_and_unit(&c).1
                && !u.is_empty()
                && own.trim() != u.trim()
            {
                return Err(format!(
                    "the column `{}` says its unit is `{}` and the units row `{}`: give one",
                    crate::reader::quote(&c),
                    crate::reader::quote(&own),
                    crate::reader::quote(u)
                ));
            }
            Ok(
                if u.is_empty()
                    || base_and_unit(&c).1.is_some()
                    || flexring::names::unit_of(c.trim()).is_some()
                {
                    c
                } else {
                    format!("{c} [{u}]")
                },
            )
        })
        .collect()
}

/// The delimiter of a header line: the most frequent of comma, semicolon and tab outside
/// quotes (comma when none).
pub(crate) fn detect_delimiter(line: &str) -> u8 {
    let (mut counts, mut quoted) = ([0usize; 3], false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => counts[0] += 1,
            ';' if !quoted => counts[1] += 1,
            '\t' if !quoted => counts[2] += 1,
            _ => {}
        }
    }
    let best = (0..3).max_by_key(|&i| (counts[i], 3 - i)).unwrap_or(0);
    if counts[best] == 0 {
        b','
    } else {
        [b',', b';', b'\t'][best]
    }
}
