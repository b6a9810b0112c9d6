//! File formats of flexring: TOML parameter files, and the CSV and JSON tables that
//! `flexring simulate` and `flexring modes` write.
//!
//! All quantities are SI; column and key names carry their unit (`w_m`, `fz_n`, ...).
//!
//! | module | what |
//! |---|---|
//! | `error` | [`IoError`], the one error type |
//! | `bounded` | bounded reads |
//! | [`files`] | atomic writes, never over what the command did not write |
//! | [`interrupt`] | SIGINT and SIGTERM: unfinished files removed, or a flag long commands poll |
//! | `table` | the column tables of sweeps as CSV; a case table's cells |
//! | [`reader`] | the one record reader: CSV as people have it, its columns and conditions |
//! | `parquet_io` | Parquet records and tables (feature `parquet`) |
//! | `open` | [`open_record`]: CSV or Parquet by the file's first bytes |
//! | `record` | a record read into samples |
//! | `tire` | tire files (TOML) and a record's tire |
//! | `output` | the CSV and JSON tables of `simulate`, `signal` and `modes` |
//! | `cases` | case tables of sweeps; the cells of CSV tables |
//! | `lab` | lab sheets (deflections, footprints, frequencies, slip curves) as fit records |
//! | `tests` | the unit tests |
//!
//! Each module uses only those above it (flexring-testkit's `tests/module_graph.rs`).

mod bounded;
mod cases;
mod error;
pub mod files;
pub mod interrupt;
mod lab;
mod open;
mod output;
#[cfg(feature = "parquet")]
mod parquet_io;
pub mod reader;
mod record;
mod table;
#[cfg(test)]
mod tests;
mod tire;
pub use cases::{MAX_CASE_ROWS, cases_from_csv, read_cases};
pub use files::{check_stdout, write_atomically, write_output};
pub use interrupt::interrupt_flag;
pub use lab::{
    LAB_CONDITIONS, MAX_LAB_POINTS, lab_record_from_csv, lab_record_to_csv, read_lab_record,
};
pub use open::open_record;
#[cfg(feature = "parquet")]
pub use parquet_io::{TableWriter, write_parquet};
pub use table::table_to_csv;

pub use bounded::{
    MAX_PARAMS_BYTES, MAX_PREAMBLE_BYTES, MAX_TEXT_BYTES, read_bytes_at_most, read_text,
    read_text_at_most,
};
pub(crate) use error::record_error;
pub use error::{IoError, Result};
#[cfg(feature = "parquet")]
pub use output::signal_to_parquet;
pub use output::{
    CURVES_HEADER, LATERAL_CURVES_HEADER, RunSummary, SignalTable, curves_to_csv,
    curves_to_csv_with, curves_to_json, modes_to_csv, modes_to_json, modes_to_table,
    push_curve_rows, signal_to_csv, signal_to_json,
};
pub use record::{
    ConditionValue, RECORD_COLUMNS, RECORD_CONDITIONS, RENAMED_CONDITIONS, lateral_record,
    parse_record, read_record, record_from_reader, split_record_spec,
};
pub use tire::{
    TireFile, defaulted_note, params_from_record, params_from_source, params_from_toml,
    params_to_toml, read_params, record_tire, self_contained_source, tire_from_toml, tire_line,
    tire_of,
};
