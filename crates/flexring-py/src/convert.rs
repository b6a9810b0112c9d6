//! Conversions between numpy / Python objects and Rust values: float64 vectors in, numpy
//! arrays out, and any serde record of the core as Python dicts and lists (the JSON keys of
//! the CLI's output).

use crate::errors::value_error;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A 1-D float64 vector from a numpy array of any dtype and strides, or a sequence.
pub(crate) fn to_vec(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<f64>>() {
        return Ok(a.as_array().iter().copied().collect());
    }
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| PyValueError::new_err(format!("{name}: not convertible to float64: {e}")))?;
    let a: PyReadonlyArray1<f64> = arr
        .extract()
        .map_err(|_| PyValueError::new_err(format!("{name} must be a 1-D array of numbers")))?;
    Ok(a.as_array().iter().copied().collect())
}

pub(crate) fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A Python object of a record of the core, through its serde form: the dict keys are the
/// JSON keys of the CLI's output, from the one definition of the record.
pub(crate) fn to_py<'py>(
    py: Python<'py>,
    record: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(record).map_err(value_error)?;
    json_to_py(py, &v)
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        // serde_json writes a non-finite number as null; a standard error that is not
        // defined reads as NaN, as in numpy.
        Value::Null => f64::NAN.into_pyobject(py)?.into_any(),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(t) => t.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

pub(crate) fn summary_dict<'py>(
    py: Python<'py>,
    s: &flexring::Summary,
) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, s)
}
