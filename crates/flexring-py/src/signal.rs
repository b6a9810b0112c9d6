//! `flexring.signal`: what a sensor records over revolutions, as `flexring signal`.

use crate::convert::{array, summary_dict, to_py};
use crate::errors::{renamed, value_error};
use crate::options::{config, load_model, patch_spec, sensor_kind};
use crate::params::Params;
use flexring::sensor::record::{Degradation, make_lateral_signal};
use flexring::sensor::{self, Sampling};
use flexring::{LoadCase, LoadModel, Model as CoreModel};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What a sensor records: returns a dict with `t_s`, `phi_rad`, the signal arrays (`strain`,
/// `dz_m`, or `a_r_mps2` and `a_t_mps2`), `summary` and `features` (first revolution).
/// Keywords as the CLI's flags: `fz_n` [N], `speed_kmh`, `sample_rate_hz` [Hz],
/// `mount_angle_rad` (default −π), `sensor_offset_m`, `patch_half_angle_rad`; the old names
/// `fz`, `sample_rate`, `mount_angle`, `sensor_offset`, `patch` still work, with a
/// DeprecationWarning.
///
/// Over arrays: `fz_n`, `slip` and `speed_kmh` may be arrays (numpy broadcasting). The cases
/// run as one sweep on every core (`flexring.sweep(signal=...)`): one revolution from the
/// mount angle −π, with `modes`, `load_steps`, `sensor_offset_m` and `load` (the other
/// keywords at their defaults). The result is a dict of arrays of the broadcast shape: each
/// channel (`strain`, ...), `t_s` and `phi_rad` an object array of the revolutions' arrays
/// (their lengths differ with the speed), the summary's values and the sensor's features
/// (`features_*`). Empty arrays give empty results; the arrays are of real numbers.
///
/// Under a slip angle (`slip_angle_rad` [rad], ISO 8855, keyword only, one case): the lateral
/// brush on the case, as `flexring signal --slip-angle-rad`; a strain gauge at
/// `sensor_offset_lat_m` [m] across the width reads the out-of-plane bending too and the
/// result gains `strain_diff` (the pair at ±offset, left minus right), an accelerometer gains
/// `a_y_mps2`; the summary gains `fy_n`, `mz_nm`, `pneumatic_trail_m`,
/// `cornering_stiffness_n_per_rad` and `lateral_params`.
#[pyfunction]
#[pyo3(signature = (params, sensor, fz_n=None, speed_kmh=None, sample_rate_hz=None, revolutions=1.0, slip=None, mount_angle_rad=None, noise=None, seed=0, quantize=None, gravity=false, modes=None, load_steps=None, sensor_offset_m=None, patch_half_angle_rad=None, load=None, *, slip_angle_rad=None, sensor_offset_lat_m=None, fz=None, sample_rate=None, mount_angle=None, sensor_offset=None, patch=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn signal<'py>(
    py: Python<'py>,
    params: &Params,
    sensor: &str,
    fz_n: Option<&Bound<'py, PyAny>>,
    speed_kmh: Option<&Bound<'py, PyAny>>,
    sample_rate_hz: Option<f64>,
    revolutions: f64,
    slip: Option<&Bound<'py, PyAny>>,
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
    slip_angle_rad: Option<f64>,
    sensor_offset_lat_m: Option<f64>,
    fz: Option<&Bound<'py, PyAny>>,
    sample_rate: Option<f64>,
    mount_angle: Option<f64>,
    sensor_offset: Option<f64>,
    patch: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    // The old names first, so that they go with arrays too.
    let fz_n = renamed(py, fz_n, fz, "fz_n", "fz")?;
    let sample_rate_hz = renamed(
        py,
        sample_rate_hz,
        sample_rate,
        "sample_rate_hz",
        "sample_rate",
    )?;
    let is_array = |v: Option<&Bound<'py, PyAny>>| v.is_some_and(|v| v.extract::<f64>().is_err());
    if is_array(fz_n) || is_array(slip) || is_array(speed_kmh) {
        // Over arrays: one sweep with a sampled revolution (see the docs above).
        let defaults = revolutions == 1.0
            && mount_angle_rad.is_none()
            && noise.is_none()
            && quantize.is_none()
            && !gravity
            && patch_half_angle_rad.is_none()
            && slip_angle_rad.is_none()
            && sensor_offset_lat_m.is_none()
            && [mount_angle, sensor_offset, patch]
                .iter()
                .all(Option::is_none);
        if !defaults {
            return Err(PyTypeError::new_err(
                "signal over arrays samples one revolution from the mount angle -pi without \
                 noise, quantisation, gravity, a slip angle or a given patch (a sweep's signal), with \
                 modes, load_steps, sensor_offset_m and load: loop over the cases for the other \
                 keywords",
            ));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item(
            "params",
            Py::new(
                py,
                Params {
                    inner: params.inner,
                },
            )?,
        )?;
        kwargs.set_item("sensor", sensor)?;
        kwargs.set_item("fz_n", fz_n)?;
        kwargs.set_item(
            "slip",
            slip.map_or_else(
                || 0.0f64.into_pyobject(py).map(|v| v.into_any()),
                |s| Ok(s.clone()),
            )?,
        )?;
        kwargs.set_item("speed_kmh", speed_kmh)?;
        kwargs.set_item(
            "sample_rate_hz",
            sample_rate_hz.ok_or_else(|| {
                PyTypeError::new_err("missing required argument `sample_rate_hz`")
            })?,
        )?;
        kwargs.set_item("modes", modes)?;
        kwargs.set_item("load_steps", load_steps)?;
        kwargs.set_item("sensor_offset_m", sensor_offset_m)?;
        kwargs.set_item("load", load)?;
        return py
            .import("flexring")?
            .getattr("_signal_many")?
            .call((), Some(&kwargs))?
            .cast_into::<PyDict>()
            .map_err(Into::into);
    }
    let fz: f64 = fz_n
        .ok_or_else(|| PyTypeError::new_err("missing required argument `fz_n`"))?
        .extract()?;
    let speed_kmh: Option<f64> = speed_kmh.map(|v| v.extract()).transpose()?;
    let slip: f64 = slip.map(|v| v.extract()).transpose()?.unwrap_or(0.0);
    let speed_kmh =
        speed_kmh.ok_or_else(|| PyTypeError::new_err("missing required argument `speed_kmh`"))?;
    let sample_rate = sample_rate_hz
        .ok_or_else(|| PyTypeError::new_err("missing required argument `sample_rate_hz`"))?;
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
    let patch = patch_spec(patch, None)?;
    let case = LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::of_case(load.map(load_model).transpose()?, patch),
        patch,
    };
    let degradation = Degradation {
        noise,
        seed,
        quantize,
    };
    let (made, lateral) = make_lateral_signal(
        &mut model,
        kind,
        &sampling,
        &case,
        degradation,
        slip_angle_rad,
        sensor_offset_lat_m.unwrap_or(0.0),
    )
    .map_err(value_error)?;
    let (plan, s, a, b, t, phi) = (
        made.plan,
        made.summary,
        made.ch1,
        made.ch2,
        made.t_s,
        made.phi_rad,
    );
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
    let summary = summary_dict(py, &s)?.cast_into::<PyDict>()?;
    if let Some(l) = lateral {
        // The lateral brush's keys in the summary, as `Model.simulate(slip_angle_rad=)`.
        summary.update(to_py(py, &l.loads)?.cast::<pyo3::types::PyMapping>()?)?;
        summary.set_item(
            "lateral_params",
            to_py(py, &flexring::lateral::LateralParams::of(&p))?,
        )?;
        if let Some((column, ch)) = l.channel {
            d.set_item(column, array(py, ch))?;
        }
    }
    d.set_item("summary", summary)?;
    Ok(d)
}
