//! The keywords shared by several calls, read into the core's types: the model set-up
//! (modes and load steps), the patch, the load model and the sensor kind.

use flexring::sensor::SensorKind;
use flexring::{LoadModel, ModelConfig, PatchSpec};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The model set-up: the given modes and load steps, or the converged rule
/// ([`ModelConfig::converged_with`], as every interface).
pub(crate) fn config(
    p: &flexring::Params,
    speed_kmh: f64,
    modes: Option<usize>,
    load_steps: Option<usize>,
) -> ModelConfig {
    ModelConfig::converged_with(p, speed_kmh, modes, load_steps)
}

/// The patch of the keywords: a half-angle or a length, not both (as the CLI refuses
/// `--patch-half-angle-rad` with `--patch-length-m`).
pub(crate) fn patch_spec(patch: Option<f64>, patch_length: Option<f64>) -> PyResult<PatchSpec> {
    match (patch, patch_length) {
        (Some(_), Some(_)) => Err(PyValueError::new_err(
            "give patch_half_angle_rad or patch_length_m, not both",
        )),
        (Some(a), None) => Ok(PatchSpec::HalfAngle(a)),
        (None, Some(l)) => Ok(PatchSpec::Length(l)),
        (None, None) => Ok(PatchSpec::Geometric),
    }
}

pub(crate) fn load_model(load: &str) -> PyResult<LoadModel> {
    LoadModel::from_name(load).ok_or_else(|| {
        PyValueError::new_err(format!(
            "load must be \"distributed\", \"concentrated\" or \"unilateral\", not {load:?}"
        ))
    })
}

pub(crate) fn sensor_kind(name: &str) -> PyResult<SensorKind> {
    SensorKind::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "sensor must be \"strain\", \"laser\" or \"accel\", not {name:?}"
        ))
    })
}
