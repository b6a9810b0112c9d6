//! `flexring.limits`: the rules every numeric input is checked against.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The rules every numeric input is checked against, in every interface
/// (`flexring::rules::RULES`): a list of dicts with `id`, `name` (the keyword), `min`,
/// `min_allowed`, `max`, `max_allowed` and `reason`.
#[pyfunction]
pub(crate) fn limits<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for r in flexring::rules::RULES {
        let d = PyDict::new(py);
        d.set_item("id", r.id)?;
        d.set_item("name", r.name)?;
        d.set_item("min", r.min)?;
        d.set_item("min_allowed", r.min_allowed)?;
        d.set_item("max", r.max)?;
        d.set_item("max_allowed", r.max_allowed)?;
        d.set_item("reason", r.reason)?;
        list.append(d)?;
    }
    Ok(list)
}
