//! `flexring.signal`: what a sensor records over revolutions, as `flexring signal`.

use crate::convert::{array, summary_dict, to_py};
use crate::errors::{renamed, required, value_error};
use crate::options::{config, load_model, patch_spec, sensor_kind};
use crate::params::Params;
use flexring::sensor::record::{Degradation, make_signal};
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
#[pyfunction]
#[pyo3(signature = (params, sensor, fz_n=None, speed_kmh=None, sample_rate_hz=None, revolutions=1.0, slip=0.0, mount_angle_rad=None, noise=None, seed=0, quantize=None, gravity=false, modes=None, load_steps=None, sensor_offset_m=None, patch_half_angle_rad=None, load=None, *, fz=None, sample_rate=None, mount_angle=None, sensor_offset=None, patch=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn signal<'py>(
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
    let patch = patch_spec(patch, None)?;
    let case = LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::of_case(load.map(load_model).transpose()?, patch),
        patch,
    };
    let made = make_signal(
        &mut model,
        kind,
        &sampling,
        &case,
        Degradation {
            noise,
            seed,
            quantize,
        },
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
    d.set_item("summary", summary_dict(py, &s)?)?;
    Ok(d)
}
