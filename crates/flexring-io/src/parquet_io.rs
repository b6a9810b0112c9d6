//! Apache Parquet records (feature `parquet`): read into a [`RecordReader`] with the same
//! column options as CSV, and written (by `flexring signal --out FILE.parquet`), with the
//! condition lines as the file's key–value metadata.

use crate::reader::{ColumnOptions, FileReader, Header, RecordReader, Row};
use crate::{IoError, MAX_TEXT_BYTES, Result, record_error};
use arrow_array::{Array, Float32Array, Float64Array, Int32Array, Int64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::sync::Arc;

fn parquet_error(path: &str, e: impl std::fmt::Display) -> IoError {
    record_error(path, 0, format!("not a readable Parquet file: {e}"))
}

/// A column's values as f64 (float or integer columns; a null is NaN).
fn values(a: &dyn Array, path: &str, name: &str) -> Result<Vec<f64>> {
    let any = a.as_any();
    let get = |i: usize, v: f64| if a.is_null(i) { f64::NAN } else { v };
    if let Some(x) = any.downcast_ref::<Float64Array>() {
        return Ok((0..x.len()).map(|i| get(i, x.value(i))).collect());
    }
    if let Some(x) = any.downcast_ref::<Float32Array>() {
        return Ok((0..x.len())
            .map(|i| get(i, f64::from(x.value(i))))
            .collect());
    }
    if let Some(x) = any.downcast_ref::<Int64Array>() {
        return Ok((0..x.len()).map(|i| get(i, x.value(i) as f64)).collect());
    }
    if let Some(x) = any.downcast_ref::<Int32Array>() {
        return Ok((0..x.len())
            .map(|i| get(i, f64::from(x.value(i))))
            .collect());
    }
    Err(record_error(
        path,
        0,
        format!(
            "column `{}` is {:?}, not a float or integer column",
            crate::reader::quote(name),
            a.data_type()
        ),
    ))
}

/// Reads a Parquet record (at most [`MAX_TEXT_BYTES`]).
pub(crate) fn read(path: &str, opts: &ColumnOptions) -> Result<FileReader> {
    let file = std::fs::File::open(path).map_err(|source| IoError::File {
        path: path.to_string(),
        action: "read",
        source,
    })?;
    let len = file.metadata().map(|m| m.len()).unwrap_or(0);
    if len > MAX_TEXT_BYTES {
        return Err(record_error(
            path,
            0,
            format!("larger than the {MAX_TEXT_BYTES} bytes read whole"),
        ));
    }
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| parquet_error(path, e))?;
    let conditions: Vec<(String, String, usize)> = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .filter(|k| !k.key.starts_with("ARROW:"))
                .filter_map(|k| Some((k.key.clone(), k.value.clone()?, 0)))
                .collect()
        })
        .unwrap_or_default();
    let columns: Vec<String> = builder
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    let header = Header::resolve(columns, opts, path, 0)?;
    let wanted: Vec<Option<usize>> = vec![
        header.time,
        header.angle,
        Some(header.signal),
        header.p0,
        header.wheel_angle,
        header.speed,
        header.lateral,
    ];
    let mut cols: Vec<Vec<f64>> = vec![vec![]; wanted.len()];
    for batch in builder.build().map_err(|e| parquet_error(path, e))? {
        let batch = batch.map_err(|e| parquet_error(path, e))?;
        for (k, w) in wanted.iter().enumerate() {
            if let Some(i) = w {
                cols[k].extend(values(
                    batch.column(*i).as_ref(),
                    path,
                    &header.columns[*i],
                )?);
            }
        }
    }
    let n = cols[2].len();
    let rows = (0..n)
        .map(|j| Row {
            line: j + 1,
            t_s: header.time.map(|_| cols[0][j] * header.time_factor),
            phi_rad: header.angle.map(|_| cols[1][j]),
            y: cols[2][j] * header.signal_factor,
            p0_pa: header.p0.map(|_| cols[3][j]),
            wheel_angle_rad: header.wheel_angle.map(|_| cols[4][j]),
            speed_kmh: header.speed.map(|_| cols[5][j]),
            lateral: header.lateral.map(|_| cols[6][j] * header.lateral_factor),
        })
        .collect();
    Ok(RecordReader::table(path, conditions, header, rows))
}

/// A column's field: its type and, when its name has one, its unit as the field metadata
/// `unit` ([`flexring::names::unit_of`]: `fz_n` → `N`).
fn field(name: &str, data_type: DataType, nullable: bool) -> Field {
    let f = Field::new(name, data_type, nullable);
    match flexring::names::unit_of(name) {
        Some(u) => f.with_metadata([("unit".to_string(), u.to_string())].into()),
        None => f,
    }
}

/// Writes a record as Parquet: float64 columns with their units, the conditions as the Arrow
/// schema's metadata (pyarrow's `schema.metadata`, pandas' `attrs`) and the file's key–value
/// metadata (readers without Arrow); atomically (a temporary file in the same folder, then
/// renamed).
pub fn write_parquet(
    path: &std::path::Path,
    conditions: &[(String, String)],
    columns: &[(&str, &[f64])],
) -> Result<()> {
    let name = path.display().to_string();
    let schema = Arc::new(
        Schema::new(
            columns
                .iter()
                .map(|(c, _)| field(c, DataType::Float64, false))
                .collect::<Vec<_>>(),
        )
        .with_metadata(conditions.iter().cloned().collect()),
    );
    let arrays: Vec<Arc<dyn Array>> = columns
        .iter()
        .map(|(_, v)| Arc::new(Float64Array::from(v.to_vec())) as Arc<dyn Array>)
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays)
        .map_err(|e| record_error(&name, 0, format!("cannot make the table: {e}")))?;
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(
            conditions
                .iter()
                .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
                .collect(),
        ))
        .build();
    crate::write_atomically(path, |file| {
        let mut w = ArrowWriter::try_new(file, schema, Some(props))
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        w.write(&batch)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        w.close()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        Ok(())
    })
}

/// Every column of a Parquet table as text cells (numbers in shortest round-trip notation,
/// so they read back exactly; a null is empty), with the row numbers; at most `max_rows`.
pub(crate) fn read_cells(
    path: &str,
    max_rows: usize,
) -> Result<(Vec<String>, Vec<crate::table::CellRow>)> {
    use arrow_array::StringArray;
    let file = std::fs::File::open(path).map_err(|source| IoError::File {
        path: path.to_string(),
        action: "read",
        source,
    })?;
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| parquet_error(path, e))?;
    let names: Vec<String> = builder
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    let mut rows: Vec<crate::table::CellRow> = Vec::new();
    for batch in builder.build().map_err(|e| parquet_error(path, e))? {
        let batch = batch.map_err(|e| parquet_error(path, e))?;
        let first = rows.len();
        if first + batch.num_rows() > max_rows {
            return Err(record_error(path, 0, format!("more than {max_rows} cases")));
        }
        rows.extend(
            (0..batch.num_rows()).map(|i| (first + i + 1, Vec::with_capacity(names.len()))),
        );
        for (c, name) in names.iter().enumerate() {
            let col = batch.column(c);
            if let Some(s) = col.as_any().downcast_ref::<StringArray>() {
                for i in 0..s.len() {
                    let cell = if s.is_null(i) {
                        String::new()
                    } else {
                        s.value(i).to_string()
                    };
                    rows[first + i].1.push(cell);
                }
            } else {
                for (i, v) in values(col.as_ref(), path, name)?.into_iter().enumerate() {
                    rows[first + i].1.push(if v.is_nan() {
                        String::new()
                    } else {
                        format!("{v:?}")
                    });
                }
            }
        }
    }
    Ok((names, rows))
}

/// Writes sweep tables as Parquet, one row group per table: floats (NaN → null), integers,
/// text and lists of floats, each with its unit as the field metadata `unit`, the sweep's
/// description as the schema's and the file's key–value metadata.
pub struct TableWriter<W: std::io::Write + Send> {
    writer: ArrowWriter<W>,
    schema: Arc<Schema>,
}

fn data_type(c: &flexring_sweep::Column) -> DataType {
    use flexring_sweep::Column;
    match c {
        Column::F64(_) => DataType::Float64,
        Column::I64(_) => DataType::Int64,
        Column::Str(_) => DataType::Utf8,
        Column::List { .. } => {
            DataType::List(Arc::new(Field::new("item", DataType::Float64, false)))
        }
    }
}

impl<W: std::io::Write + Send> TableWriter<W> {
    /// A writer of tables with the columns of `first` into `out`.
    pub fn new(
        out: W,
        first: &flexring_sweep::Table,
        metadata: &[(String, String)],
    ) -> std::io::Result<TableWriter<W>> {
        // The description goes in the Arrow schema (pyarrow's `schema.metadata`) and in the
        // file's key-value metadata (Parquet readers without Arrow).
        let schema = Arc::new(
            Schema::new(
                first
                    .columns
                    .iter()
                    .map(|(name, c)| field(name, data_type(c), true))
                    .collect::<Vec<_>>(),
            )
            .with_metadata(metadata.iter().cloned().collect()),
        );
        let props = WriterProperties::builder()
            .set_key_value_metadata(Some(
                metadata
                    .iter()
                    .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
                    .collect(),
            ))
            .set_max_row_group_size(usize::MAX)
            .build();
        let writer = ArrowWriter::try_new(out, schema.clone(), Some(props))
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        Ok(TableWriter { writer, schema })
    }

    /// Writes `t` as one row group.
    pub fn write(&mut self, t: &flexring_sweep::Table) -> std::io::Result<()> {
        use arrow_array::builder::{Float64Builder, ListBuilder};
        use arrow_array::{Int64Array, StringArray};
        use flexring_sweep::Column;
        let arrays: Vec<Arc<dyn Array>> = t
            .columns
            .iter()
            .map(|(_, c)| -> Arc<dyn Array> {
                match c {
                    Column::F64(v) => Arc::new(Float64Array::from_iter(
                        v.iter().map(|x| x.is_finite().then_some(*x)),
                    )),
                    Column::I64(v) => Arc::new(Int64Array::from(v.clone())),
                    Column::Str(v) => {
                        Arc::new(StringArray::from_iter(v.iter().map(|s| s.as_deref())))
                    }
                    Column::List { offsets, values } => {
                        let mut b = ListBuilder::new(Float64Builder::with_capacity(values.len()))
                            .with_field(Arc::new(Field::new("item", DataType::Float64, false)));
                        for w in offsets.windows(2) {
                            b.values().append_slice(&values[w[0]..w[1]]);
                            b.append(true);
                        }
                        Arc::new(b.finish())
                    }
                }
            })
            .collect();
        let batch = RecordBatch::try_new(self.schema.clone(), arrays)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        self.writer
            .write(&batch)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        self.writer
            .flush()
            .map_err(|e| std::io::Error::other(e.to_string()))
    }

    /// Writes the footer: the file is complete.
    pub fn close(self) -> std::io::Result<()> {
        self.writer
            .close()
            .map(|_| ())
            .map_err(|e| std::io::Error::other(e.to_string()))
    }
}
