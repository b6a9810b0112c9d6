//! The errors of the bindings: a Rust error as a `ValueError`, the deprecated keyword names
//! (a `DeprecationWarning`, or a `TypeError` for both names at once) and the `UserWarning` of
//! a tire whose left-out keys took their defaults.

use pyo3::exceptions::{PyDeprecationWarning, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A Rust error as a `ValueError` with its message.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A keyword given by its name, or by the short name it had before the one vocabulary (the
/// JSON key with its unit) with a `DeprecationWarning`. Both at once is a `TypeError`.
pub(crate) fn renamed<T>(
    py: Python<'_>,
    new: Option<T>,
    old: Option<T>,
    new_name: &str,
    old_name: &str,
) -> PyResult<Option<T>> {
    match (new, old) {
        (Some(_), Some(_)) => Err(PyTypeError::new_err(format!(
            "give `{new_name}` or its old name `{old_name}`, not both"
        ))),
        (None, Some(v)) => {
            let msg = std::ffi::CString::new(format!(
                "`{old_name}` is deprecated: use `{new_name}` (the name of the JSON key)"
            ))
            .expect("no NUL in a keyword name");
            PyErr::warn(py, py.get_type::<PyDeprecationWarning>().as_any(), &msg, 1)?;
            Ok(Some(v))
        }
        (n, None) => Ok(n),
    }
}

/// A required keyword that may come by its old name.
pub(crate) fn required<T>(
    py: Python<'_>,
    new: Option<T>,
    old: Option<T>,
    new_name: &str,
    old_name: &str,
) -> PyResult<T> {
    renamed(py, new, old, new_name, old_name)?
        .ok_or_else(|| PyTypeError::new_err(format!("missing required argument `{new_name}`")))
}

/// Issues a `UserWarning` for keys a tire left out, which took their defaults.
pub(crate) fn warn_defaulted(py: Python<'_>, note: Option<String>) -> PyResult<()> {
    match note {
        Some(note) => {
            let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
            let message = std::ffi::CString::new(note).unwrap_or_default();
            PyErr::warn(py, &category, &message, 1)
        }
        None => Ok(()),
    }
}
