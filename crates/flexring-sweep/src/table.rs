//! The column tables of sweeps: what a sweep's rows are, in memory (flexring-io writes them
//! as CSV and Parquet).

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
    /// `(name, column)`, in the documented order ([`crate::Sweep::columns`]).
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
