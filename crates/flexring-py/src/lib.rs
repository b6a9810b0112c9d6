//! Python bindings of flexring (`import flexring`). Arrays in and out are numpy float64; all
//! loops run in Rust. Errors are `ValueError` with the Rust message.

use flexring::inverse::identify::{FitConfig, Longitudinal, Record};
use flexring::params::{KEYS, UNITS};
use flexring::sensor::{self, Sampling, SensorKind, SensorPlan};
use flexring::{LoadCase, LoadModel, Model as CoreModel, ModelConfig, PatchSpec, Preset};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyAttributeError, PyDeprecationWarning, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A 1-D float64 vector from a numpy array of any dtype and strides, or a sequence.
fn to_vec(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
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

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// The model set-up: the given modes and load steps, or the converged rule
/// ([`ModelConfig::converged_with`], as every interface).
fn config(
    p: &flexring::Params,
    speed_kmh: f64,
    modes: Option<usize>,
    load_steps: Option<usize>,
) -> ModelConfig {
    ModelConfig::converged_with(p, speed_kmh, modes, load_steps)
}

/// A keyword given by its name, or by the short name it had before the one vocabulary (the
/// JSON key with its unit) with a `DeprecationWarning`. Both at once is a `TypeError`.
fn renamed<T>(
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
fn required<T>(
    py: Python<'_>,
    new: Option<T>,
    old: Option<T>,
    new_name: &str,
    old_name: &str,
) -> PyResult<T> {
    renamed(py, new, old, new_name, old_name)?
        .ok_or_else(|| PyTypeError::new_err(format!("missing required argument `{new_name}`")))
}

/// A tire's parameters (Table 1 of the paper), SI units. Build from a preset
/// (`Params.preset("table2")`), a TOML file (`Params.from_toml(path)`) or keys
/// (`Params(b=..., h=..., ...)`: every key, but the tread keys `k_t`, `e_t`, `nu_t`, `t_t`
/// may be left out and then take their defaults with a `UserWarning`; or
/// `Params(preset="int1", k_w=6e5)`).
/// Issues a `UserWarning` for keys a tire left out, which took their defaults.
fn warn_defaulted(py: Python<'_>, note: Option<String>) -> PyResult<()> {
    match note {
        Some(note) => {
            let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
            let message = std::ffi::CString::new(note).unwrap_or_default();
            PyErr::warn(py, &category, &message, 1)
        }
        None => Ok(()),
    }
}

#[pyclass(name = "Params", module = "flexring", from_py_object)]
#[derive(Clone)]
struct Params {
    inner: flexring::Params,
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
            let missing: Vec<&str> = KEYS
                .iter()
                .copied()
                .filter(|k| !given.iter().any(|g| g == k))
                .collect();
            let required: Vec<&str> = missing
                .iter()
                .copied()
                .filter(|k| flexring::params::default_of(k).is_none())
                .collect();
            if !required.is_empty() {
                return Err(PyValueError::new_err(format!(
                    "missing keys {} (give them all, or a preset=\"table2\" base)",
                    required.join(", ")
                )));
            }
            for key in &missing {
                if let Some(v) = flexring::params::default_of(key) {
                    p.set(key, v).map_err(value_error)?;
                }
            }
            warn_defaulted(py, flexring_io::defaulted_note(&missing, "Params"))?;
        }
        p.validate().map_err(value_error)?;
        Ok(Params { inner: p })
    }

    /// The parameters of a preset: "table2", "int1" or "int2".
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Ok(Params {
            inner: Preset::from_name(name).map_err(value_error)?.params(),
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

/// The result of `Model.simulate`: arrays `phi_rad`, `w_m`, `v_m`, `strain`, `x_m`, `z_m`
/// (the columns of `flexring simulate`) and the `summary` dict (its JSON `summary`). The old
/// attribute names `phi`, `w`, `v`, `x`, `z` still work, with a DeprecationWarning.
#[pyclass(name = "Result", module = "flexring", get_all)]
struct SimResult {
    phi_rad: Py<PyArray1<f64>>,
    w_m: Py<PyArray1<f64>>,
    v_m: Py<PyArray1<f64>>,
    strain: Py<PyArray1<f64>>,
    x_m: Py<PyArray1<f64>>,
    z_m: Py<PyArray1<f64>>,
    pressure_n_per_m: Py<PyArray1<f64>>,
    summary: Py<PyDict>,
}

/// A result array under its deprecated name.
fn deprecated_array(
    py: Python<'_>,
    a: &Py<PyArray1<f64>>,
    new_name: &str,
    old_name: &str,
) -> PyResult<Py<PyArray1<f64>>> {
    renamed(py, None, Some(a.clone_ref(py)), new_name, old_name).map(|v| v.expect("given"))
}

#[pymethods]
impl SimResult {
    #[getter]
    fn phi(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        deprecated_array(py, &self.phi_rad, "phi_rad", "phi")
    }
    #[getter]
    fn w(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        deprecated_array(py, &self.w_m, "w_m", "w")
    }
    #[getter]
    fn v(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        deprecated_array(py, &self.v_m, "v_m", "v")
    }
    #[getter]
    fn x(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        deprecated_array(py, &self.x_m, "x_m", "x")
    }
    #[getter]
    fn z(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        deprecated_array(py, &self.z_m, "z_m", "z")
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary.bind(py);
        let get =
            |k: &str| -> PyResult<f64> { s.get_item(k)?.map_or(Ok(f64::NAN), |v| v.extract()) };
        Ok(format!(
            "Result(fz_n={}, fx_n={:.1}, patch_half_angle_rad={:.4}, contact_length_m={:.4}, rim_lowering_m={:.5}, {} points)",
            get("fz_n")?,
            get("fx_n")?,
            get("patch_half_angle_rad")?,
            get("contact_length_m")?,
            get("rim_lowering_m")?,
            self.phi_rad.bind(py).len()?
        ))
    }
}

/// A Python object of a record of the core, through its serde form: the dict keys are the
/// JSON keys of the CLI's output, from the one definition of the record.
fn to_py<'py>(py: Python<'py>, record: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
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

fn summary_dict<'py>(py: Python<'py>, s: &flexring::Summary) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, s)
}

/// The patch of the keywords: a half-angle or a length, not both (as the CLI refuses
/// `--patch-half-angle-rad` with `--patch-length-m`).
fn patch_spec(patch: Option<f64>, patch_length: Option<f64>) -> PyResult<PatchSpec> {
    match (patch, patch_length) {
        (Some(_), Some(_)) => Err(PyValueError::new_err(
            "give patch_half_angle_rad or patch_length_m, not both",
        )),
        (Some(a), None) => Ok(PatchSpec::HalfAngle(a)),
        (None, Some(l)) => Ok(PatchSpec::Length(l)),
        (None, None) => Ok(PatchSpec::Geometric),
    }
}

fn load_model(load: &str) -> PyResult<LoadModel> {
    LoadModel::from_name(load).ok_or_else(|| {
        PyValueError::new_err(format!(
            "load must be \"distributed\", \"concentrated\" or \"unilateral\", not {load:?}"
        ))
    })
}

/// A tire model: the modal basis for a parameter set, speed and number of modes, built once.
/// `Model(params, modes=None, speed_kmh=0, load_steps=None)`: `modes` and `load_steps` default
/// to the converged rule (as the CLI's).
#[pyclass(name = "Model", module = "flexring")]
struct Model {
    inner: CoreModel,
    speed_kmh: f64,
    grid: flexring::response::GridEvaluator,
    curves: flexring::Curves,
}

/// Points of the default output grid, as `flexring simulate`.
const DEFAULT_POINTS: usize = 360;

#[pymethods]
impl Model {
    #[new]
    #[pyo3(signature = (params, modes=None, speed_kmh=0.0, load_steps=None))]
    fn new(
        params: &Params,
        modes: Option<usize>,
        speed_kmh: f64,
        load_steps: Option<usize>,
    ) -> PyResult<Self> {
        let inner = CoreModel::new(
            &params.inner,
            config(&params.inner, speed_kmh, modes, load_steps),
        )
        .map_err(value_error)?;
        let zeros = || vec![0.0; DEFAULT_POINTS];
        Ok(Model {
            inner,
            speed_kmh,
            grid: flexring::response::GridEvaluator::new(DEFAULT_POINTS).map_err(value_error)?,
            curves: flexring::Curves {
                phi: zeros(),
                w: zeros(),
                v: zeros(),
                strain: zeros(),
                x: zeros(),
                z: zeros(),
            },
        })
    }

    /// Solves one load case and evaluates the response.
    ///
    /// - `fz_n` [N], `slip` [-] (SAE sign), `patch_half_angle_rad` [rad] (None: the
    ///   geometric patch), or `patch_length_m` [m];
    /// - `phi_rad` [rad]: the angles (default: 360 uniform angles over [-pi, pi));
    /// - `load`: "unilateral" (the default: the contact that sits on the road; with a given
    ///   patch, "distributed"), "distributed" (the paper's parabola) or "concentrated";
    ///   `sensor_offset_m` [m] (default -h/2).
    ///
    /// The old names `fz`, `patch`, `phi`, `sensor_offset`, `patch_length` still work, with a
    /// DeprecationWarning.
    #[pyo3(signature = (fz_n=None, slip=0.0, patch_half_angle_rad=None, phi_rad=None, load=None, sensor_offset_m=None, patch_length_m=None, *, fz=None, patch=None, phi=None, sensor_offset=None, patch_length=None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &mut self,
        py: Python<'py>,
        fz_n: Option<f64>,
        slip: f64,
        patch_half_angle_rad: Option<f64>,
        phi_rad: Option<&Bound<'py, PyAny>>,
        load: Option<&str>,
        sensor_offset_m: Option<f64>,
        patch_length_m: Option<f64>,
        fz: Option<f64>,
        patch: Option<f64>,
        phi: Option<&Bound<'py, PyAny>>,
        sensor_offset: Option<f64>,
        patch_length: Option<f64>,
    ) -> PyResult<SimResult> {
        let fz = required(py, fz_n, fz, "fz_n", "fz")?;
        let patch = renamed(
            py,
            patch_half_angle_rad,
            patch,
            "patch_half_angle_rad",
            "patch",
        )?;
        let phi = renamed(py, phi_rad, phi, "phi_rad", "phi")?;
        let sensor_offset = renamed(
            py,
            sensor_offset_m,
            sensor_offset,
            "sensor_offset_m",
            "sensor_offset",
        )?;
        let patch_length = renamed(
            py,
            patch_length_m,
            patch_length,
            "patch_length_m",
            "patch_length",
        )?;
        let p = *self.inner.params();
        let y = p
            .check_sensor_offset(sensor_offset.unwrap_or(p.inner_liner_offset()))
            .map_err(value_error)?;
        let patch = patch_spec(patch, patch_length)?;
        let case = LoadCase {
            fz_n: fz,
            slip,
            load: LoadModel::of_case(load.map(load_model).transpose()?, patch),
            patch,
        };
        let (s, c) = match phi {
            // The default grid goes through the same FFT path as `flexring simulate`.
            None => {
                let s = self
                    .inner
                    .simulate_into(&case, &mut self.grid, y, &mut self.curves)
                    .map_err(value_error)?;
                (s, self.curves.clone())
            }
            Some(obj) => {
                let angles = to_vec(obj, "phi_rad")?;
                let s = self.inner.solve(&case).map_err(value_error)?;
                let n = angles.len();
                let mut c = flexring::Curves {
                    phi: angles,
                    w: vec![0.0; n],
                    v: vec![0.0; n],
                    strain: vec![0.0; n],
                    x: vec![0.0; n],
                    z: vec![0.0; n],
                };
                self.inner
                    .response()
                    .evaluate(&c.phi, y, &mut c.w, &mut c.v, &mut c.strain)
                    .map_err(value_error)?;
                flexring::response::deformed_shape(
                    p.radius, &c.phi, &c.w, &c.v, &mut c.x, &mut c.z,
                )
                .map_err(value_error)?;
                (s, c)
            }
        };
        let pressure: Vec<f64> = c.phi.iter().map(|p| self.inner.pressure_at(*p)).collect();
        let summary = summary_dict(py, &s)?.cast_into::<PyDict>()?;
        summary
            .update(to_py(py, &self.inner.contact_check())?.cast::<pyo3::types::PyMapping>()?)?;
        let (angles, w, v, e, x, z) = (c.phi, c.w, c.v, c.strain, c.x, c.z);
        Ok(SimResult {
            phi_rad: array(py, angles).unbind(),
            w_m: array(py, w).unbind(),
            v_m: array(py, v).unbind(),
            strain: array(py, e).unbind(),
            x_m: array(py, x).unbind(),
            z_m: array(py, z).unbind(),
            pressure_n_per_m: array(py, pressure).unbind(),
            summary: summary.unbind(),
        })
    }

    /// The modal coefficients of eq. (5) as a dict of arrays (n, k_n, m_n, ..., natural
    /// frequency at rest in Hz).
    /// The modal coefficients as a dict of arrays, one per column of `flexring modes` (the
    /// same names, with units: `n`, `k_n_n_per_m2`, ..., `natural_frequency_hz`).
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut columns: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
        for c in self.inner.basis().coefficients() {
            let row = serde_json::to_value(c).map_err(value_error)?;
            for (k, v) in row.as_object().into_iter().flatten() {
                columns
                    .entry(k.clone())
                    .or_default()
                    .push(v.as_f64().unwrap_or(f64::NAN));
            }
        }
        let d = PyDict::new(py);
        for (k, v) in columns {
            d.set_item(k, array(py, v))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({} modes, {} load steps, {} km/h, radius {} m)",
            self.inner.basis().modes(),
            self.inner.config().load_steps,
            self.speed_kmh,
            self.inner.params().radius
        )
    }
}

fn sensor_kind(name: &str) -> PyResult<SensorKind> {
    SensorKind::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "sensor must be \"strain\", \"laser\" or \"accel\", not {name:?}"
        ))
    })
}

/// What a sensor records: returns a dict with `t_s`, `phi_rad`, the signal arrays (`strain`,
/// `dz_m`, or `a_r_mps2` and `a_t_mps2`), `summary` and `features` (first revolution).
/// Keywords as the CLI's flags: `fz_n` [N], `speed_kmh`, `sample_rate_hz` [Hz],
/// `mount_angle_rad` (default −π), `sensor_offset_m`, `patch_half_angle_rad`; the old names
/// `fz`, `sample_rate`, `mount_angle`, `sensor_offset`, `patch` still work, with a
/// DeprecationWarning.
#[pyfunction]
#[pyo3(signature = (params, sensor, fz_n=None, speed_kmh=None, sample_rate_hz=None, revolutions=1.0, slip=0.0, mount_angle_rad=None, noise=None, seed=0, quantize=None, gravity=false, modes=None, load_steps=None, sensor_offset_m=None, patch_half_angle_rad=None, load=None, *, fz=None, sample_rate=None, mount_angle=None, sensor_offset=None, patch=None))]
#[allow(clippy::too_many_arguments)]
fn signal<'py>(
    py: Python<'py>,
    params: &Params,
    sensor: &str,
    fz_n: Option<f64>,
    speed_kmh: Option<f64>,
    sample_rate_hz: Option<f64>,
    revolutions: f64,
    slip: f64,
    mount_angle_rad: Option<f64>,
    noise: Option<f64>,
    seed: u64,
    quantize: Option<f64>,
    gravity: bool,
    modes: Option<usize>,
    load_steps: Option<usize>,
    sensor_offset_m: Option<f64>,
    patch_half_angle_rad: Option<f64>,
    load: Option<&str>,
    fz: Option<f64>,
    sample_rate: Option<f64>,
    mount_angle: Option<f64>,
    sensor_offset: Option<f64>,
    patch: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let fz = required(py, fz_n, fz, "fz_n", "fz")?;
    let speed_kmh =
        speed_kmh.ok_or_else(|| PyTypeError::new_err("missing required argument `speed_kmh`"))?;
    let sample_rate = required(
        py,
        sample_rate_hz,
        sample_rate,
        "sample_rate_hz",
        "sample_rate",
    )?;
    let mount_angle = renamed(
        py,
        mount_angle_rad,
        mount_angle,
        "mount_angle_rad",
        "mount_angle",
    )?
    .unwrap_or(-std::f64::consts::PI);
    let sensor_offset = renamed(
        py,
        sensor_offset_m,
        sensor_offset,
        "sensor_offset_m",
        "sensor_offset",
    )?;
    let patch = renamed(
        py,
        patch_half_angle_rad,
        patch,
        "patch_half_angle_rad",
        "patch",
    )?;
    let p = params.inner;
    let kind = sensor_kind(sensor)?;
    let v = speed_kmh;
    let sampling = Sampling {
        sample_rate_hz: sample_rate,
        revolutions,
        mount_angle_rad: mount_angle,
        gravity,
        sensor_offset_m: sensor_offset.unwrap_or(p.inner_liner_offset()),
    };
    let cfg = config(&p, v, modes, load_steps);
    let mut model = CoreModel::new(&p, cfg).map_err(value_error)?;
    let mut plan = SensorPlan::new(&p, v, cfg.modes, kind, &sampling).map_err(value_error)?;
    let n = plan.len();
    let mut a = vec![0.0; n];
    let mut b = if kind == SensorKind::Accelerometer {
        vec![0.0; n]
    } else {
        vec![]
    };
    let patch = patch_spec(patch, None)?;
    let case = LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::of_case(load.map(load_model).transpose()?, patch),
        patch,
    };
    let s = plan
        .signal(&mut model, &case, &mut a, &mut b)
        .map_err(value_error)?;
    sensor::degrade(&mut a, &mut b, noise, seed, quantize).map_err(value_error)?;
    let t: Vec<f64> = (0..n).map(|j| plan.time(j)).collect();
    let phi: Vec<f64> = (0..n).map(|j| plan.angle(j)).collect();
    let d = PyDict::new(py);
    let w = plan.first_revolution();
    let features = sensor::extract_features(
        kind,
        &t[w.clone()],
        &a[w.clone()],
        plan.omega(),
        p.radius,
        phi[w.start],
    );
    match features {
        Ok(f) => d.set_item("features", to_py(py, &f)?)?,
        Err(_) => d.set_item("features", py.None())?,
    }
    let names = kind.channels();
    d.set_item("t_s", array(py, t))?;
    d.set_item("phi_rad", array(py, phi))?;
    d.set_item(names[0].column, array(py, a))?;
    if names.len() > 1 {
        d.set_item(names[1].column, array(py, b))?;
    }
    d.set_item("summary", summary_dict(py, &s)?)?;
    Ok(d)
}

/// Reads a record file as `flexring fit`, `features` and `estimate` do (the same reader:
/// delimiter, BOM, units, named columns): `read_record(path, time_column=None,
/// signal_column=None, time_unit=None, signal_unit=None, sensor=None)` returns a dict with
/// `t_s` (or NaN where the file has none), `phi_rad` (if any), the signal under its column
/// name (`strain`, `dz_m` or `a_r_mps2`) in SI, `p0_pa` (if any), `sensor`, `conditions`
/// (the `# key=value` lines, a dict) and `ignored` (columns not read).
#[pyfunction]
#[pyo3(signature = (path, time_column=None, signal_column=None, time_unit=None, signal_unit=None, sensor=None))]
fn read_record<'py>(
    py: Python<'py>,
    path: &str,
    time_column: Option<String>,
    signal_column: Option<String>,
    time_unit: Option<String>,
    signal_unit: Option<String>,
    sensor: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = flexring_io::reader::ColumnOptions {
        time_column,
        signal_column,
        time_unit,
        signal_unit,
        sensor: sensor.map(sensor_kind).transpose()?,
    };
    let mut r = flexring_io::open_record(path, &opts).map_err(value_error)?;
    let (mut t, mut phi, mut y, mut p0) = (vec![], vec![], vec![], vec![]);
    while let Some(row) = r.next_row().map_err(value_error)? {
        t.push(row.t_s.unwrap_or(f64::NAN));
        phi.extend(row.phi_rad);
        y.push(row.y);
        p0.extend(row.p0_pa);
    }
    let h = &r.header;
    let d = PyDict::new(py);
    d.set_item("t_s", array(py, t))?;
    if h.angle.is_some() {
        d.set_item("phi_rad", array(py, phi))?;
    }
    d.set_item(h.kind.channels()[0].column, array(py, y))?;
    if h.p0.is_some() {
        d.set_item("p0_pa", array(py, p0))?;
    }
    d.set_item("sensor", h.kind.name())?;
    let cond = PyDict::new(py);
    for (k, v, _) in &r.conditions {
        cond.set_item(k, v)?;
    }
    d.set_item("conditions", cond)?;
    d.set_item("ignored", h.ignored.clone())?;
    Ok(d)
}

fn record_from(obj: &Bound<'_, PyAny>, i: usize) -> PyResult<Record> {
    if let Ok(path) = obj.extract::<String>() {
        return flexring_io::read_record(std::path::Path::new(&path), &[]).map_err(value_error);
    }
    let d = obj
        .cast::<PyDict>()
        .map_err(|_| PyValueError::new_err(format!("record {i} must be a file path or a dict")))?;
    let get = |k: &str| -> PyResult<Option<Bound<'_, PyAny>>> { d.get_item(k) };
    let num = |k: &str| -> PyResult<Option<f64>> { get(k)?.map(|v| v.extract()).transpose() };
    let (x_is_time, x) = match (get("phi_rad")?, get("t_s")?) {
        (Some(p), _) => (false, to_vec(&p, "phi_rad")?),
        (None, Some(t)) => (true, to_vec(&t, "t_s")?),
        (None, None) => {
            return Err(PyValueError::new_err(format!(
                "record {i}: give phi_rad or t_s"
            )));
        }
    };
    for key in d.keys() {
        let key: String = key.extract()?;
        let known = key == "name"
            || flexring_io::RECORD_COLUMNS.contains(&key.as_str())
            || flexring_io::RECORD_CONDITIONS.contains(&key.as_str());
        if !known {
            return Err(PyValueError::new_err(format!(
                "record {i}: unknown key {key:?} (known: name, {}, {})",
                flexring_io::RECORD_COLUMNS.join(", "),
                flexring_io::RECORD_CONDITIONS.join(", ")
            )));
        }
    }
    let mut found = None;
    for (k, s) in flexring::sensor::SIGNAL_COLUMNS {
        if let Some(v) = get(k)? {
            if let Some((_, _, other)) = found {
                return Err(PyValueError::new_err(format!(
                    "record {i}: two signals, {other:?} and {k:?}: give one"
                )));
            }
            found = Some((s, to_vec(&v, k)?, k));
        }
    }
    let (sensor, y, _) = found.ok_or_else(|| {
        PyValueError::new_err(format!(
            "record {i}: no signal (strain, w_m, dz_m or a_r_mps2)"
        ))
    })?;
    let fz = num("fz_n")?
        .ok_or_else(|| PyValueError::new_err(format!("record {i}: fz_n is required")))?;
    let longitudinal = match (num("slip")?, num("fx_n")?) {
        (Some(s), _) => Longitudinal::Slip(s),
        (None, Some(f)) => Longitudinal::Force(f),
        (None, None) => Longitudinal::Slip(0.0),
    };
    Ok(Record {
        name: get("name")?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or_else(|| format!("record {i}")),
        fz_n: fz,
        speed_kmh: num("speed_kmh")?.unwrap_or(0.0),
        longitudinal,
        p0: num("p0")?,
        sensor,
        sensor_offset_m: num("sensor_offset_m")?,
        x_is_time,
        x,
        y,
        fit_offset: get("fit_offset")?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(x_is_time),
        fit_patch: get("fit_patch")?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(false),
    })
}

/// Fits parameters to records. `records`: file paths (as `flexring signal` writes) or dicts
/// with `phi_rad` or `t_s`, one signal array (`strain`, `w_m`/`dz_m`, `a_r_mps2`) and the
/// condition (`fz_n`, `speed_kmh`, `slip` or `fx_n`, optional `p0`). Returns a dict report
/// with `params` (a Params), `values`, `std_errors`, `correlation`, `rmse`, `records`, ...
#[pyfunction]
#[pyo3(signature = (records, fit, params, modes=None, load_steps=None, starts=3, load=flexring::LoadModel::DEFAULT.name()))]
#[allow(clippy::too_many_arguments)]
fn fit<'py>(
    py: Python<'py>,
    records: &Bound<'py, PyList>,
    fit: Vec<String>,
    params: &Params,
    modes: Option<usize>,
    load_steps: Option<usize>,
    starts: usize,
    load: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let recs: Vec<Record> = records
        .iter()
        .enumerate()
        .map(|(i, r)| record_from(&r, i))
        .collect::<PyResult<_>>()?;
    let keys: Vec<&str> = fit.iter().map(String::as_str).collect();
    let model = config(&params.inner, 0.0, modes, load_steps);
    let cfg = FitConfig {
        modes: model.modes,
        load_steps: model.load_steps,
        starts,
        load: load_model(load)?,
        ..FitConfig::default()
    };
    let r =
        flexring::inverse::identify::fit(&params.inner, &keys, &recs, &cfg).map_err(value_error)?;
    // The report's serde form (the CLI's JSON report), with the parameters as a Params and
    // each record's fitted signal as an array.
    let d = to_py(py, &r)?.cast_into::<PyDict>()?;
    d.set_item("params", Params { inner: r.params })?;
    let recs_out = d.get_item("records")?.expect("serialised above");
    for (i, x) in r.records.iter().enumerate() {
        recs_out
            .get_item(i)?
            .set_item("fitted", array(py, x.fitted.clone()))?;
    }
    Ok(d)
}

/// A real-time estimator: `Estimator(params, sensor="strain", modes=30, patch_modes=None)`
/// (`modes` harmonics compared; the patch table with `patch_modes` modes, by default the
/// converged rule, as the signal's).
/// `.estimate(signal, sample_rate_hz, speed_kmh=None)` takes one revolution of samples and returns
/// a dict: fz_n, slip, fx_n, contact_length_m, rim_lowering_m (each with a `_se` standard
/// error), rms, noise, speed_kmh, iterations and flags (a list of names). It warm-starts from
/// the previous call; `.reset()` forgets that. `.baseline(...)` is the feature-based estimate.
#[pyclass(name = "Estimator", module = "flexring")]
struct Estimator {
    inner: flexring::inverse::estimate::Estimator,
}

#[pymethods]
impl Estimator {
    #[new]
    #[pyo3(signature = (params, sensor="strain", modes=flexring::config::HARMONICS, patch_modes=None, load=flexring::LoadModel::DEFAULT.name(), gravity=false))]
    fn new(
        params: &Params,
        sensor: &str,
        modes: usize,
        patch_modes: Option<usize>,
        load: &str,
        gravity: bool,
    ) -> PyResult<Self> {
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(sensor_kind(sensor)?);
        cfg.modes = modes;
        cfg.patch_modes = patch_modes.unwrap_or(flexring::config::MODES_CONVERGED);
        cfg.load = load_model(load)?;
        cfg.gravity = gravity;
        Ok(Estimator {
            inner: flexring::inverse::estimate::Estimator::new(&params.inner, 0.0, cfg)
                .map_err(value_error)?,
        })
    }

    #[pyo3(signature = (signal, sample_rate_hz=None, speed_kmh=None, *, sample_rate=None))]
    fn estimate<'py>(
        &mut self,
        py: Python<'py>,
        signal: &Bound<'py, PyAny>,
        sample_rate_hz: Option<f64>,
        speed_kmh: Option<f64>,
        sample_rate: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let sample_rate = required(
            py,
            sample_rate_hz,
            sample_rate,
            "sample_rate_hz",
            "sample_rate",
        )?;
        let y = to_vec(signal, "signal")?;
        let e = self
            .inner
            .estimate(&y, sample_rate, speed_kmh)
            .map_err(value_error)?;
        let d = to_py(py, &e)?.cast_into::<PyDict>()?;
        Ok(d)
    }

    /// The feature-based estimate: Fz from the contact length.
    #[pyo3(signature = (signal, sample_rate_hz=None, speed_kmh=None, *, sample_rate=None))]
    fn baseline<'py>(
        &mut self,
        py: Python<'py>,
        signal: &Bound<'py, PyAny>,
        sample_rate_hz: Option<f64>,
        speed_kmh: Option<f64>,
        sample_rate: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let sample_rate = required(
            py,
            sample_rate_hz,
            sample_rate,
            "sample_rate_hz",
            "sample_rate",
        )?;
        let speed_kmh = speed_kmh
            .ok_or_else(|| PyTypeError::new_err("missing required argument `speed_kmh`"))?;
        let y = to_vec(signal, "signal")?;
        let b = self
            .inner
            .baseline(&y, sample_rate, speed_kmh)
            .map_err(value_error)?;
        to_py(py, &b)?.cast_into::<PyDict>().map_err(Into::into)
    }

    fn reset(&mut self) {
        self.inner.reset();
    }

    fn __repr__(&self) -> String {
        "Estimator(Fz, slip, Fx, contact patch per revolution; units N, -, N, m)".into()
    }
}

/// The streaming estimator, the CLI's `estimate`: `StreamEstimator(params, sample_rate_hz,
/// sensor="strain", speed_kmh=None, modes=30, patch_modes=None, load=flexring::LoadModel::DEFAULT.name(),
/// gravity=False, min_speed_kmh=10, max_acceleration_mps2=15, p0_range_pa=None)`.
/// `.push(samples, p0_pa=None, wheel_angle_rad=None)` takes any number of samples (and,
/// with `p0_range_pa=(lo, hi)`, the pressure at each, a TPMS reading; and the wheel angle at
/// each, an encoder) and returns the revolutions they complete,
/// each a dict with the keys of
/// `flexring estimate --format json` (`rev`, `t_s` from the first sample, `first_sample`,
/// `samples`, then the estimate's keys, or `error`); `.finish()` ends the stream. The same
/// samples give the same revolutions whatever the chunks.
#[pyclass(name = "StreamEstimator", module = "flexring")]
struct StreamEstimator {
    inner: flexring::inverse::stream::StreamEstimator,
}

#[pymethods]
impl StreamEstimator {
    #[new]
    #[pyo3(signature = (params, sample_rate_hz, sensor="strain", speed_kmh=None, modes=flexring::config::HARMONICS, patch_modes=None, load=flexring::LoadModel::DEFAULT.name(), gravity=false, min_speed_kmh=flexring::config::MIN_SPEED_KMH, max_acceleration_mps2=flexring::config::MAX_ACCELERATION_MPS2, p0_range_pa=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        params: &Params,
        sample_rate_hz: f64,
        sensor: &str,
        speed_kmh: Option<f64>,
        modes: usize,
        patch_modes: Option<usize>,
        load: &str,
        gravity: bool,
        min_speed_kmh: f64,
        max_acceleration_mps2: f64,
        p0_range_pa: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(sensor_kind(sensor)?);
        cfg.modes = modes;
        cfg.patch_modes = patch_modes.unwrap_or(flexring::config::MODES_CONVERGED);
        cfg.load = load_model(load)?;
        cfg.gravity = gravity;
        cfg.p0_range_pa = p0_range_pa.map(|(lo, hi)| [lo, hi]);
        let mut stream = flexring::inverse::stream::StreamConfig::new(sample_rate_hz);
        stream.speed_kmh = speed_kmh;
        stream.min_speed_kmh = min_speed_kmh;
        stream.max_acceleration_mps2 = max_acceleration_mps2;
        Ok(StreamEstimator {
            inner: flexring::inverse::stream::StreamEstimator::new(&params.inner, cfg, stream)
                .map_err(value_error)?,
        })
    }

    /// Pushes samples, and optionally the pressure at each [Pa] (within `p0_range_pa`);
    /// returns the revolutions they complete (a list of dicts).
    #[pyo3(signature = (samples, p0_pa=None, wheel_angle_rad=None))]
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        samples: &Bound<'py, PyAny>,
        p0_pa: Option<&Bound<'py, PyAny>>,
        wheel_angle_rad: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let y = to_vec(samples, "samples")?;
        let p = p0_pa.map(|p| to_vec(p, "p0_pa")).transpose()?;
        let a = wheel_angle_rad
            .map(|a| to_vec(a, "wheel_angle_rad"))
            .transpose()?;
        let mut revs = vec![];
        self.inner
            .push_with(&y, p.as_deref(), a.as_deref(), &mut |r| revs.push(r))
            .map_err(value_error)?;
        revolutions(py, &revs)
    }

    /// Ends the stream; returns the revolutions the last samples complete.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut revs = vec![];
        self.inner.finish(&mut |r| revs.push(r));
        revolutions(py, &revs)
    }

    /// Samples pushed so far.
    #[getter]
    fn samples(&self) -> usize {
        self.inner.samples()
    }

    fn __repr__(&self) -> String {
        format!(
            "StreamEstimator({} samples at {} Hz, {} revolutions)",
            self.inner.samples(),
            self.inner.config().sample_rate_hz,
            self.inner.revolutions()
        )
    }
}

fn revolutions<'py>(
    py: Python<'py>,
    revs: &[flexring::inverse::stream::Revolution],
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for r in revs {
        list.append(to_py(py, r)?)?;
    }
    Ok(list)
}

/// The rules every numeric input is checked against, in every interface
/// (`flexring::rules::RULES`): a list of dicts with `id`, `name` (the keyword), `min`,
/// `min_allowed`, `max`, `max_allowed` and `reason`.
/// The values of one sweep axis or case-table column: a spec string (`start:stop:count` or
/// `v1,v2,...`), or a sequence (numbers, or preset names for `preset`).
fn axis_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<flexring::sweep::Axis> {
    use flexring::sweep::{Axis, SweepKey, Values};
    if let Ok(spec) = v.extract::<String>() {
        return Axis::of(key, &spec).map_err(value_error);
    }
    let k = SweepKey::from_name(key).map_err(value_error)?;
    let values = if k == SweepKey::Preset {
        let names: Vec<String> = v
            .extract()
            .map_err(|_| PyValueError::new_err("preset: a list of preset names"))?;
        Values::Presets(
            names
                .iter()
                .map(|n| Preset::from_name(n))
                .collect::<flexring::Result<_>>()
                .map_err(value_error)?,
        )
    } else {
        let x = to_vec(v, key)?;
        if let Some(bad) = x.iter().find(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{key}: every value must be a finite number, not {bad}"
            )));
        }
        Values::Numbers(x)
    };
    Ok(Axis { key: k, values })
}

/// The cases of a sweep: the Cartesian product of `grid` (a dict of axes, in its order) or
/// the rows of `cases` (a dict of equal-length columns); one case, the base, with neither.
fn cases_of(
    grid: Option<&Bound<'_, PyDict>>,
    cases: Option<&Bound<'_, PyDict>>,
) -> PyResult<flexring::sweep::Cases> {
    use flexring::sweep::Cases;
    let axes = |d: &Bound<'_, PyDict>| -> PyResult<Vec<flexring::sweep::Axis>> {
        d.iter()
            .map(|(k, v)| axis_of(&k.extract::<String>()?, &v))
            .collect()
    };
    match (grid, cases) {
        (Some(_), Some(_)) => Err(PyTypeError::new_err("give grid or cases, not both")),
        (Some(g), None) => Cases::grid(axes(g)?).map_err(value_error),
        (None, Some(c)) => Cases::table(axes(c)?).map_err(value_error),
        (None, None) => Cases::grid(vec![]).map_err(value_error),
    }
}

/// The Rust half of `flexring.sweep` (see its docstring in `__init__.py`): the cases of
/// `grid` (a dict of axes, the first varying slowest) or `cases` (a dict of equal-length
/// columns), `start:stop` of them, solved with the GIL released. Returns a list of
/// `(name, kind, data...)`: `("f64", array)`, `("i64", array, valid)`, `("str", list)`,
/// `("list", offsets, values)`, and the sweep's metadata (a dict, as the Parquet file's).
#[pyfunction]
#[pyo3(signature = (params, grid=None, cases=None, fz_n=flexring::config::FZ_N, slip=0.0, speed_kmh=0.0, load=flexring::LoadModel::DEFAULT.name(), modes=None, load_steps=None, sensor_offset_m=None, signal=None, features=false, sample_rate_hz=10000.0, curves_points=0, threads=None, start=0, stop=None))]
#[allow(clippy::too_many_arguments)]
fn _sweep<'py>(
    py: Python<'py>,
    params: &Params,
    grid: Option<&Bound<'py, PyDict>>,
    cases: Option<&Bound<'py, PyDict>>,
    fz_n: f64,
    slip: f64,
    speed_kmh: f64,
    load: &str,
    modes: Option<usize>,
    load_steps: Option<usize>,
    sensor_offset_m: Option<f64>,
    signal: Option<&str>,
    features: bool,
    sample_rate_hz: f64,
    curves_points: usize,
    threads: Option<usize>,
    start: usize,
    stop: Option<usize>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>)> {
    use flexring::sweep::{Base, SweepOptions};
    use flexring_io::sweep::{Column, Sweep};
    let cases = cases_of(grid, cases)?;
    let options = SweepOptions {
        load: load_model(load)?,
        modes,
        load_steps,
        sensor_offset_m,
        signal: signal.map(sensor_kind).transpose()?,
        features: features || signal.is_some(),
        sample_rate_hz,
        curves_points,
    };
    flexring::sweep::SweepWorker::new(options).map_err(value_error)?;
    let sweep = Sweep {
        cases,
        base: Base {
            params: params.inner,
            sets: vec![],
            fz_n,
            slip,
            speed_kmh,
        },
        options,
    };
    let stop = stop.unwrap_or(sweep.cases.len());
    if start > stop || stop > sweep.cases.len() {
        return Err(PyValueError::new_err(format!(
            "start {start} and stop {stop} must satisfy 0 <= start <= stop <= {} (the cases)",
            sweep.cases.len()
        )));
    }
    let axes_text: Vec<String> = sweep
        .cases
        .axes()
        .iter()
        .map(|a| format!("{}[{}]", a.key.name(), a.values.len()))
        .collect();
    let meta = PyDict::new(py);
    for (k, v) in sweep.metadata("Python Params", &axes_text) {
        meta.set_item(k, v)?;
    }
    let table = py
        .detach(|| sweep.table_of(start..stop, threads))
        .map_err(value_error)?;
    let out = PyList::empty(py);
    for (name, col) in table.columns {
        let item = match col {
            Column::F64(v) => (name, "f64", array(py, v)).into_pyobject(py)?.into_any(),
            Column::I64(v) => {
                let valid: Vec<bool> = v.iter().map(Option::is_some).collect();
                let x: Vec<i64> = v.iter().map(|x| x.unwrap_or(0)).collect();
                (name, "i64", x.into_pyarray(py), valid.into_pyarray(py))
                    .into_pyobject(py)?
                    .into_any()
            }
            Column::Str(v) => (name, "str", v).into_pyobject(py)?.into_any(),
            Column::List { offsets, values } => {
                let o: Vec<i64> = offsets.iter().map(|x| *x as i64).collect();
                (name, "list", o.into_pyarray(py), array(py, values))
                    .into_pyobject(py)?
                    .into_any()
            }
        };
        out.append(item)?;
    }
    Ok((out, meta))
}

/// The number of cases of a sweep's `grid` (a dict of axes) or `cases` (a dict of columns).
#[pyfunction]
#[pyo3(signature = (grid=None, cases=None))]
fn _sweep_len(
    grid: Option<&Bound<'_, PyDict>>,
    cases: Option<&Bound<'_, PyDict>>,
) -> PyResult<usize> {
    Ok(cases_of(grid, cases)?.len())
}

#[pyfunction]
fn limits<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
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

#[pymodule]
fn _flexring(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Params>()?;
    m.add_class::<Model>()?;
    m.add_class::<SimResult>()?;
    m.add_class::<Estimator>()?;
    m.add_class::<StreamEstimator>()?;
    m.add_function(wrap_pyfunction!(signal, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep_len, m)?)?;
    m.add("WARM_BLOCK", flexring::sweep::WARM_BLOCK)?;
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
    m.add("DEFAULTS", defaults)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
