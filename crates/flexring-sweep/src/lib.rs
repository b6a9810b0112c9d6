//! Sweeps: one row of outputs per case of a design of experiments (tire × load × slip or
//! force × speed), the pre-calibration of the paper's last section.
//!
//! - [`Axis`] and [`Cases`]: the cases, as the Cartesian product of axes (`KEY=SPEC`, SPEC
//!   `start:stop:count` or `v1,v2,...`) or as the rows of a case table. Keys: the load-case
//!   keys `fz_n`, `slip`, `fx_n` (a target force: the slip is solved for), `speed_kmh`; any
//!   parameter key ([`flexring::params::KEYS`]); `preset`.
//! - [`SweepWorker`]: solves one [`SweepCase`] into a [`SweepRow`], and samples the case's
//!   sensor signal and curves into its own buffers. One per thread; it plans a model per set
//!   of modes and load steps, then changes tire and speed in place, so a case allocates
//!   nothing (checked by the counting-allocator test) unless it needs a new number of modes,
//!   a new radius for the signal, or a new sensor plan.
//!
//! A row is the one `flexring simulate` (and `signal --features`) gives for its case to
//! about 1e-14 relative: the geometric patch of a case is started from the previous case's
//! ([`flexring::patch::PatchHint`]), whose root agrees with the cold solve's to
//! [`flexring::patch::PATCH_XTOL_RAD`]. The start is dropped at every case index that is a
//! multiple of [`WARM_BLOCK`] (and by [`SweepWorker::reset`]), so that a row depends only on
//! its case and its place in its block: the same rows whatever the number of threads, or the
//! split into partitions whose starts are multiples of [`WARM_BLOCK`].
//!
//! - [`Sweep`]: the cases solved in parallel (rayon, one worker per thread) chunk by chunk
//!   into column [`Table`]s, which flexring-io writes as CSV or Parquet (`flexring sweep`) and
//!   Python hands over as arrays.
//!
//! This crate is std only: the core (`flexring`, which builds without std) knows nothing of
//! sweeps; flexring-io reads case tables and writes the tables; the CLI and Python call both.
//!
//! | module | what |
//! |---|---|
//! | `error` | [`SweepError`], the one error type |
//! | `spec` | the cases: keys, axes, the base, the product or a table's rows |
//! | `row` | what a case gives: the options, the row, its columns |
//! | `peaks` | the strain's peaks over a revolution |
//! | `worker` | one per thread: a case into a row, without allocating |
//! | `table` | the rows of some cases, by column |
//! | `runner` | the cases in parallel, chunk by chunk, into tables |
//!
//! Each module uses only those above it (flexring-testkit's `tests/module_graph.rs`).

mod error;
mod peaks;
mod row;
mod runner;
mod spec;
mod table;
mod worker;

pub use error::{Result, SweepError};
pub use runner::{PROGRESS_EVERY, Sweep};
pub use table::{Column, Table};

pub use row::{
    FEATURE_COLUMNS, LATERAL_COLUMNS, MAX_LIST_VALUES, ROW_COLUMNS, SweepOptions, SweepRow,
};
pub use spec::{Axis, Base, Cases, MAX_CASES, SWEEP_KEYS, SweepCase, SweepKey, Values};
pub use worker::{SweepWorker, WARM_BLOCK};
