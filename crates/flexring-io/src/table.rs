//! The column tables of sweeps ([`flexring_sweep::Table`]) as CSV, and the cells of a case
//! table.

use crate::{IoError, Result};
use flexring_sweep::{Column, Table};

/// A table as CSV (without its list columns): a header, then one line per row, floats in
/// shortest round-trip notation, missing values empty.
pub fn table_to_csv(t: &Table, header: bool, out: &mut Vec<u8>) -> Result<()> {
    let mut w = csv::WriterBuilder::new().from_writer(out);
    let cols: Vec<&(String, Column)> = t
        .columns
        .iter()
        .filter(|c| !matches!(c.1, Column::List { .. }))
        .collect();
    let err = |e: csv::Error| IoError::Record {
        path: "csv".into(),
        line: 0,
        message: e.to_string(),
    };
    if header {
        w.write_record(cols.iter().map(|c| c.0.as_str()))
            .map_err(err)?;
    }
    let mut cells: Vec<String> = Vec::with_capacity(cols.len());
    for i in 0..t.len() {
        cells.clear();
        for (_, c) in &cols {
            cells.push(match c {
                Column::F64(v) if v[i].is_finite() => format!("{:?}", v[i]),
                Column::F64(_) => String::new(),
                Column::I64(v) => v[i].map_or(String::new(), |x| x.to_string()),
                Column::Str(v) => v[i].clone().unwrap_or_default(),
                Column::List { .. } => String::new(),
            });
        }
        w.write_record(&cells).map_err(err)?;
    }
    w.flush().map_err(|e| IoError::Record {
        path: "csv".into(),
        line: 0,
        message: e.to_string(),
    })?;
    Ok(())
}

/// A row of text cells and its line (or row number) in the file.
pub(crate) type CellRow = (usize, Vec<String>);
