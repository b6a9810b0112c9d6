//! `flexring.Model` (the modal basis, built once; `simulate` and `modes`) and
//! `flexring.Result`, what `Model.simulate` returns.

use crate::convert::{array, summary_dict, to_py, to_vec};
use crate::errors::{renamed, value_error};
use crate::options::{config, load_model, patch_spec};
use crate::params::Params;
use flexring::{LoadCase, LoadModel, Model as CoreModel};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The result of `Model.simulate`: arrays `phi_rad`, `w_m`, `v_m`, `strain`, `x_m`, `z_m`
/// (the columns of `flexring simulate`), with `slip_angle_rad=` also `u_m` and `theta_rad`
/// (None without), and the `summary` dict (its JSON `summary`). The old
/// attribute names `phi`, `w`, `v`, `x`, `z` still work, with a DeprecationWarning.
#[pyclass(name = "Result", module = "flexring", get_all)]
pub(crate) struct SimResult {
    phi_rad: Py<PyArray1<f64>>,
    w_m: Py<PyArray1<f64>>,
    v_m: Py<PyArray1<f64>>,
    strain: Py<PyArray1<f64>>,
    x_m: Py<PyArray1<f64>>,
    z_m: Py<PyArray1<f64>>,
    pressure_n_per_m: Py<PyArray1<f64>>,
    /// The lateral displacement \[m\] and twist \[rad\] at `phi_rad` (`slip_angle_rad=`
    /// given), else None.
    u_m: Option<Py<PyArray1<f64>>>,
    theta_rad: Option<Py<PyArray1<f64>>>,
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

/// A tire model: the modal basis for a parameter set, speed and number of modes, built once.
/// `Model(params, modes=None, speed_kmh=0, load_steps=None)`: `modes` and `load_steps` default
/// to the converged rule (as the CLI's).
#[pyclass(name = "Model", module = "flexring")]
pub(crate) struct Model {
    inner: CoreModel,
    speed_kmh: f64,
    /// `modes` and `load_steps` as given (None: the converged rule), for `simulate` over
    /// arrays.
    given: (Option<usize>, Option<usize>),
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
        py: Python<'_>,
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
        if speed_kmh > 0.0 && params.inner.is_undamped() {
            let msg = std::ffi::CString::new(
                flexring::config::UNDAMPED_NOTE
                    .replace("--damped", "Params.preset(name, damped=True)"),
            )
            .map_err(value_error)?;
            PyErr::warn(
                py,
                &py.get_type::<pyo3::exceptions::PyUserWarning>(),
                &msg,
                1,
            )?;
        }
        let zeros = || vec![0.0; DEFAULT_POINTS];
        Ok(Model {
            inner,
            speed_kmh,
            given: (modes, load_steps),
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
    ///
    /// Over arrays: `fz_n` and `slip` may be arrays (numpy broadcasting). The cases run as
    /// one sweep on every core (`flexring.sweep`, the same model), with the geometric patch
    /// on the default angles, and the result is a dict of arrays of the broadcast shape: the
    /// summary's values (`fx_n`, `contact_length_m`, ...), and `w_m`, `v_m`, `strain` of that
    /// shape and 360 angles, on `phi_rad`. Empty arrays give empty results; the arrays are of
    /// real numbers.
    ///
    /// `slip_angle_rad` [rad] (ISO 8855, keyword only, one case): the lateral brush on the
    /// solved pressure, as `flexring simulate --slip-angle-rad`: the summary gains `fy_n`,
    /// `mz_nm`, `pneumatic_trail_m`, `cornering_stiffness_n_per_rad`, ... and
    /// `lateral_params`; the result's `u_m` and `theta_rad` are the lateral displacement and
    /// twist (None without it).
    #[pyo3(signature = (fz_n=None, slip=None, patch_half_angle_rad=None, phi_rad=None, load=None, sensor_offset_m=None, patch_length_m=None, *, slip_angle_rad=None, fz=None, patch=None, phi=None, sensor_offset=None, patch_length=None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &mut self,
        py: Python<'py>,
        fz_n: Option<&Bound<'py, PyAny>>,
        slip: Option<&Bound<'py, PyAny>>,
        patch_half_angle_rad: Option<f64>,
        phi_rad: Option<&Bound<'py, PyAny>>,
        load: Option<&str>,
        sensor_offset_m: Option<f64>,
        patch_length_m: Option<f64>,
        slip_angle_rad: Option<f64>,
        fz: Option<&Bound<'py, PyAny>>,
        patch: Option<f64>,
        phi: Option<&Bound<'py, PyAny>>,
        sensor_offset: Option<f64>,
        patch_length: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        // The old name first, so that it takes arrays too.
        let fz_n = renamed(py, fz_n, fz, "fz_n", "fz")?;
        let is_array =
            |v: Option<&Bound<'py, PyAny>>| v.is_some_and(|v| v.extract::<f64>().is_err());
        if is_array(fz_n) || is_array(slip) {
            if slip_angle_rad.is_some() {
                return Err(PyTypeError::new_err(
                    "slip_angle_rad takes one case: give fz_n and slip as numbers, or loop",
                ));
            }
            if patch_half_angle_rad.is_some() || patch_length_m.is_some() || phi_rad.is_some() {
                return Err(PyTypeError::new_err(
                    "simulate over arrays takes the geometric patch and the default angles: \
                     leave patch_half_angle_rad, patch_length_m and phi_rad out, or loop",
                ));
            }
            let kwargs = PyDict::new(py);
            kwargs.set_item(
                "params",
                Py::new(
                    py,
                    Params {
                        inner: *self.inner.params(),
                    },
                )?,
            )?;
            kwargs.set_item("fz_n", fz_n)?;
            kwargs.set_item(
                "slip",
                slip.map_or_else(
                    || 0.0f64.into_pyobject(py).map(|v| v.into_any()),
                    |s| Ok(s.clone()),
                )?,
            )?;
            kwargs.set_item("speed_kmh", self.speed_kmh)?;
            kwargs.set_item("modes", self.given.0)?;
            kwargs.set_item("load_steps", self.given.1)?;
            kwargs.set_item("load", load)?;
            kwargs.set_item("sensor_offset_m", sensor_offset_m)?;
            kwargs.set_item("points", DEFAULT_POINTS)?;
            return Ok(py
                .import("flexring")?
                .getattr("_simulate_many")?
                .call((), Some(&kwargs))?
                .unbind());
        }
        let fz: f64 = fz_n
            .ok_or_else(|| PyTypeError::new_err("missing required argument `fz_n`"))?
            .extract()?;
        let slip: f64 = slip.map(|v| v.extract()).transpose()?.unwrap_or(0.0);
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
        // The lateral brush, as `simulate --slip-angle-rad` runs it.
        let (mut u_m, mut theta_rad) = (None, None);
        if let Some(alpha) = slip_angle_rad {
            let (mut brush, l) =
                flexring::lateral::LateralContact::of_solved(&self.inner, &s, alpha)
                    .map_err(value_error)?;
            let (mut u, mut t) = (vec![0.0; c.phi.len()], vec![0.0; c.phi.len()]);
            brush.respond(&c.phi, &mut u, &mut t).map_err(value_error)?;
            summary.update(to_py(py, &l)?.cast::<pyo3::types::PyMapping>()?)?;
            summary.set_item(
                "lateral_params",
                to_py(py, &flexring::lateral::LateralParams::of(&p))?,
            )?;
            u_m = Some(array(py, u).unbind());
            theta_rad = Some(array(py, t).unbind());
        }
        let (angles, w, v, e, x, z) = (c.phi, c.w, c.v, c.strain, c.x, c.z);
        Ok(SimResult {
            phi_rad: array(py, angles).unbind(),
            w_m: array(py, w).unbind(),
            v_m: array(py, v).unbind(),
            strain: array(py, e).unbind(),
            x_m: array(py, x).unbind(),
            z_m: array(py, z).unbind(),
            pressure_n_per_m: array(py, pressure).unbind(),
            u_m,
            theta_rad,
            summary: summary.unbind(),
        }
        .into_pyobject(py)?
        .into_any()
        .unbind())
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
