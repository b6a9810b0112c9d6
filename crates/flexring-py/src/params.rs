//! `flexring.Params`: a tire's parameters, from a preset, a TOML file or keys.

use crate::errors::{value_error, warn_defaulted};
use flexring::Preset;
use flexring::params::UNITS;
use pyo3::exceptions::{PyAttributeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A tire's parameters (Table 1 of the paper and the tread's four keys), SI units. Build from
/// a preset (`Params.preset("table2")`), a TOML file (`Params.from_toml(path)`) or keys
/// (`Params(b=..., h=..., ...)`: every key, but the tread keys `k_t`, `e_t`, `nu_t`, `t_t`
/// may be left out and then take their defaults with a `UserWarning`; or
/// `Params(preset="int1", k_w=6e5)`).
#[pyclass(name = "Params", module = "flexring", from_py_object)]
#[derive(Clone)]
pub(crate) struct Params {
    pub(crate) inner: flexring::Params,
}

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (preset=None, **keys))]
    fn new(
        py: Python<'_>,
        preset: Option<&str>,
        keys: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut p = match preset {
            Some(name) => Preset::from_name(name).map_err(value_error)?.params(),
            None => flexring::Params::default(),
        };
        let mut given = vec![];
        if let Some(k) = keys {
            for (key, value) in k.iter() {
                let key: String = key.extract()?;
                let v: f64 = value.extract().map_err(|_| {
                    PyValueError::new_err(format!("`{key}` must be a number in SI units"))
                })?;
                p.set(&key, v).map_err(value_error)?;
                given.push(key);
            }
        }
        if preset.is_none() {
            let left = flexring::params::left_out(|k| given.iter().any(|g| g == k));
            if !left.required.is_empty() {
                return Err(PyValueError::new_err(format!(
                    "missing keys {} (give them all, or a preset=\"table2\" base)",
                    left.required.join(", ")
                )));
            }
            p.apply_defaults(&left.defaulted).map_err(value_error)?;
            let missing = left.defaulted;
            warn_defaulted(py, flexring_io::defaulted_note(&missing, "Params"))?;
        }
        p.validate().map_err(value_error)?;
        Ok(Params { inner: p })
    }

    /// The parameters of a preset: "table2", "int1" or "int2"; `damped=True` with its
    /// documented foundation damping (the CLI's `--damped`; the presets are undamped).
    #[staticmethod]
    #[pyo3(signature = (name, damped=false))]
    fn preset(name: &str, damped: bool) -> PyResult<Self> {
        let p = Preset::from_name(name).map_err(value_error)?;
        Ok(Params {
            inner: if damped {
                p.damped_params()
            } else {
                p.params()
            },
        })
    }

    /// Reads a TOML parameter file (as `flexring params` writes).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: &str) -> PyResult<Self> {
        let file = flexring_io::read_params(std::path::Path::new(path)).map_err(value_error)?;
        warn_defaulted(py, file.note(path))?;
        Ok(Params { inner: file.params })
    }

    /// This tire with the tread model "layer" (the bonded elastic layer of e_t, nu_t, t_t;
    /// k_t = 0) or "winkler" (springs of the k_t given, or of e_t·b/t_t), as the CLI's
    /// `--tread`.
    fn with_tread(&self, tread: &str) -> PyResult<Self> {
        let kind = flexring::TreadKind::from_name(tread).ok_or_else(|| {
            value_error(format!(
                "unknown tread `{tread}` (known: {})",
                flexring::TreadKind::ALL
                    .map(flexring::TreadKind::name)
                    .join(", ")
            ))
        })?;
        Ok(Params {
            inner: self.inner.with_tread(kind),
        })
    }

    /// All keys with their values (SI units).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.inner.values() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The TOML text of the parameters (loadable by `Params.from_toml` and `--params`).
    fn to_toml(&self) -> String {
        flexring_io::params_to_toml(&self.inner, &["flexring parameter file (from Python)"])
    }

    fn __getattr__(&self, key: &str) -> PyResult<f64> {
        self.inner
            .get(key)
            .map_err(|_| PyAttributeError::new_err(format!("no parameter `{key}`")))
    }

    /// Sets a parameter, `p.p0 = 1.3e5`: the whole set is validated, and an invalid value
    /// is refused (`ValueError`) with the parameters left as they were.
    fn __setattr__(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v: f64 = value
            .extract()
            .map_err(|_| PyValueError::new_err(format!("`{key}` must be a number in SI units")))?;
        let mut p = self.inner;
        p.set(key, v)
            .map_err(|_| PyAttributeError::new_err(format!("no parameter `{key}`")))?;
        p.validate().map_err(value_error)?;
        self.inner = p;
        Ok(())
    }

    fn __repr__(&self) -> String {
        let items: Vec<String> = self
            .inner
            .values()
            .iter()
            .zip(UNITS)
            .map(|((k, v), u)| format!("{k}={v} [{u}]"))
            .collect();
        format!("Params({})", items.join(", "))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }
}
