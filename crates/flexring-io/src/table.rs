//! The column tables of sweeps: what a sweep's rows are, in memory, as CSV, and (through the
//! Parquet writer) on disk.

use crate::{IoError, Result};

/// One column of a [`Table`]. A missing value (an error row's outputs, a feature the sensor
/// does not have) is NaN in a float column and `None` elsewhere; no output is NaN otherwise.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Floats.
    F64(Vec<f64>),
    /// Integers (the case index, the modes).
    I64(Vec<Option<i64>>),
    /// Text (the preset, the error).
    Str(Vec<Option<String>>),
    /// A list of floats per row: row `i` is `values[offsets[i]..offsets[i + 1]]`.
    List {
        /// N + 1 offsets.
        offsets: Vec<usize>,
        /// The values.
        values: Vec<f64>,
    },
}

impl Column {
    pub(crate) fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Str(v) => v.len(),
            Column::List { offsets, .. } => offsets.len().saturating_sub(1),
        }
    }
}

/// The rows of some cases, by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Index of the first row's case.
    pub start: usize,
    /// `(name, column)`, in the documented order ([`crate::sweep::Sweep::columns`]).
    pub columns: Vec<(String, Column)>,
}

impl Table {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }

    /// Whether it has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.0 == name).map(|c| &c.1)
    }

    /// Appends the rows of `other` (with the same columns).
    pub fn append(&mut self, other: Table) {
        for ((_, a), (_, b)) in self.columns.iter_mut().zip(other.columns) {
            match (a, b) {
                (Column::F64(a), Column::F64(b)) => a.extend(b),
                (Column::I64(a), Column::I64(b)) => a.extend(b),
                (Column::Str(a), Column::Str(b)) => a.extend(b),
                (
                    Column::List { offsets, values },
                    Column::List {
                        offsets: o,
                        values: v,
                    },
                ) => {
                    let base = values.len();
                    offsets.extend(o.iter().skip(1).map(|x| x + base));
                    values.extend(v);
                }
                _ => {}
            }
        }
    }
}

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
