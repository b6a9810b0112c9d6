//! Python bindings of flexring (`import flexring`). Arrays in and out are numpy float64; all
//! loops run in Rust. Errors are `ValueError` with the Rust message.
//!
//! The modules, by API; each uses only those above it (flexring-testkit's module-graph test
//! checks the order):
//!
//! | module | what |
//! |---|---|
//! | `errors` | Rust errors as `ValueError`, the deprecated keyword names, the defaulted-keys warning |
//! | `convert` | numpy arrays and sequences in and out, serde records as dicts |
//! | `options` | the shared keywords: model set-up, patch, load model, sensor kind |
//! | `params` | `Params` |
//! | `model` | `Model` and its `Result` |
//! | `signal` | `signal` |
//! | `record` | `read_record` and the records of a fit |
//! | `fit` | `fit` |
//! | `estimate` | `Estimator` and `StreamEstimator` |
//! | `sweep` | `_sweep` and `_sweep_len` (the Rust half of `flexring.sweep`) |
//! | `limits` | `limits` |
//!
//! This file only assembles the module `flexring._flexring`.

mod errors;

mod convert;

mod options;

mod params;

mod model;

mod signal;

mod record;

mod fit;

mod estimate;

mod sweep;

mod limits;

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The unit of a name flexring writes (`"N"` for `fz_n`, `"1"` for `strain`), or None (an
/// index, a count, text): the one rule of `flexring::names::unit_of`, also the units of the
/// Arrow tables' field metadata.
#[pyfunction]
fn unit_of(name: &str) -> Option<&'static str> {
    flexring::names::unit_of(name)
}

#[pymodule]
fn _flexring(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<params::Params>()?;
    m.add_class::<model::Model>()?;
    m.add_class::<model::SimResult>()?;
    m.add_class::<estimate::Estimator>()?;
    m.add_class::<estimate::StreamEstimator>()?;
    m.add_function(wrap_pyfunction!(signal::signal, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit, m)?)?;
    m.add_function(wrap_pyfunction!(record::read_record, m)?)?;
    m.add_function(wrap_pyfunction!(limits::limits, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep_len, m)?)?;
    m.add_function(wrap_pyfunction!(unit_of, m)?)?;
    m.add("WARM_BLOCK", flexring_sweep::WARM_BLOCK)?;
    m.add("REVOLUTION_KEYS", estimate::revolution_keys())?;
    m.add(
        "REVOLUTION_LATERAL_KEYS",
        flexring::inverse::stream::REVOLUTION_LATERAL_KEYS.to_vec(),
    )?;
    // The defaults of flexring::config the keywords take, by keyword (what a signature shows
    // as `...`; the package's sweep wrapper and the .pyi test read them).
    let defaults = PyDict::new(m.py());
    defaults.set_item("fz_n", flexring::config::FZ_N)?;
    defaults.set_item("load", flexring::LoadModel::DEFAULT.name())?;
    defaults.set_item("modes", flexring::config::HARMONICS)?;
    defaults.set_item("min_speed_kmh", flexring::config::MIN_SPEED_KMH)?;
    defaults.set_item(
        "max_acceleration_mps2",
        flexring::config::MAX_ACCELERATION_MPS2,
    )?;
    defaults.set_item(
        "track_memory_revs",
        flexring::inverse::track::TrackConfig::default().memory_revs,
    )?;
    m.add("DEFAULTS", defaults)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
