//! The estimators: `flexring.Estimator` (one revolution at a time) and
//! `flexring.StreamEstimator` (a stream of samples, as `flexring estimate`).

use crate::convert::{to_py, to_vec};
use crate::errors::{required, value_error};
use crate::options::{load_model, sensor_kind};
use crate::params::Params;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A real-time estimator: `Estimator(params, sensor="strain", modes=30, patch_modes=None)`
/// (`modes` harmonics compared; the patch table with `patch_modes` modes, by default the
/// converged rule, as the signal's).
/// `.estimate(signal, sample_rate_hz, speed_kmh=None)` takes one revolution of samples and returns
/// a dict: fz_n, slip, fx_n, contact_length_m, rim_lowering_m (each with a `_se` standard
/// error), rms, noise, speed_kmh, iterations and flags (a list of names). It warm-starts from
/// the previous call; `.reset()` forgets that. `.baseline(...)` is the feature-based estimate.
#[pyclass(name = "Estimator", module = "flexring")]
pub(crate) struct Estimator {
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
/// samples give the same revolutions whatever the chunks. The lists are `flexring.Rows`: also
/// a table, `.to_arrow()` and `.to_pandas()`, with units.
///
/// Self-calibration (`estimate --track`): `track=["k_w", "ei"]` tracks those tire keys while
/// estimating (each revolution then has `track_<key>` and `track_<key>_se`, its loads use the
/// tracked tire, and the flag `track_unidentifiable` says where the load did not vary
/// enough), with the memory `track_memory_revs`; `.track_state` is what it learned (a dict,
/// JSON-ready), which `track_state=` gives the next stream to start from.
///
/// Out of the plane (issue #27): `lateral="strain_diff"` with `sensor_offset_lat_m=` (a gauge
/// pair at ± that offset [m]; the pushed samples their mean) or `lateral="a_y_mps2"` (an
/// accelerometer's lateral axis), pushed as `push(samples, lateral=...)`: each revolution
/// then has `slip_angle_rad`, `slip_angle_se_rad`, `fy_n`, `fy_se_n`, `mz_nm`, `lateral_rms`
/// (or `lateral_error`); `slip_angle_rad` is None when the patch slides whole.
#[pyclass(name = "StreamEstimator", module = "flexring")]
pub(crate) struct StreamEstimator {
    inner: flexring::inverse::stream::StreamEstimator,
    /// The lateral channel beside the sensor's (`lateral=`), if any.
    lateral: Option<flexring::inverse::lateral::LateralChannel>,
}

#[pymethods]
impl StreamEstimator {
    #[new]
    #[pyo3(signature = (params, sample_rate_hz, sensor="strain", speed_kmh=None, modes=flexring::config::HARMONICS, patch_modes=None, load=flexring::LoadModel::DEFAULT.name(), gravity=false, min_speed_kmh=flexring::config::MIN_SPEED_KMH, max_acceleration_mps2=flexring::config::MAX_ACCELERATION_MPS2, p0_range_pa=None, track=None, track_memory_revs=flexring::inverse::track::TrackConfig::default().memory_revs, track_state=None, *, lateral=None, sensor_offset_lat_m=None))]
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
        track: Option<Vec<String>>,
        track_memory_revs: f64,
        track_state: Option<&Bound<'_, PyAny>>,
        lateral: Option<&str>,
        sensor_offset_lat_m: Option<f64>,
    ) -> PyResult<Self> {
        let kind = sensor_kind(sensor)?;
        let lateral = match lateral {
            None if sensor_offset_lat_m.is_some() => {
                return Err(PyValueError::new_err(
                    "sensor_offset_lat_m is a gauge pair's offset: give lateral=\"strain_diff\" too",
                ));
            }
            None => None,
            Some(column) => {
                // The column must be the sensor's lateral channel (one table).
                match flexring::sensor::lateral::LATERAL_COLUMNS
                    .iter()
                    .find(|(c, _)| *c == column)
                {
                    Some((_, s)) if *s == kind => {}
                    _ => {
                        return Err(PyValueError::new_err(format!(
                            "lateral={column:?}: the lateral channel beside sensor={:?} is {}",
                            kind.name(),
                            flexring::sensor::lateral::LATERAL_COLUMNS
                                .iter()
                                .find(|(_, s)| *s == kind)
                                .map_or("none: it has no lateral channel".to_string(), |(c, _)| {
                                    format!("{c:?}")
                                })
                        )));
                    }
                }
                Some(
                    flexring::inverse::lateral::LateralChannel::beside(
                        kind,
                        &params.inner,
                        sensor_offset_lat_m,
                    )
                    .map_err(value_error)?,
                )
            }
        };
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
        cfg.modes = modes;
        cfg.patch_modes = patch_modes.unwrap_or(flexring::config::MODES_CONVERGED);
        cfg.load = load_model(load)?;
        cfg.gravity = gravity;
        cfg.p0_range_pa = p0_range_pa.map(|(lo, hi)| [lo, hi]);
        let mut stream = flexring::inverse::stream::StreamConfig::new(sample_rate_hz);
        stream.speed_kmh = speed_kmh;
        stream.min_speed_kmh = min_speed_kmh;
        stream.max_acceleration_mps2 = max_acceleration_mps2;
        let keys = track.unwrap_or_default();
        if keys.is_empty() {
            if track_state.is_some() {
                return Err(PyValueError::new_err(
                    "track_state is what a tracking stream learned: give track=[...] too",
                ));
            }
            let inner = flexring::inverse::stream::StreamEstimator::new(&params.inner, cfg, stream)
                .map_err(value_error)?;
            return with_lateral(inner, lateral);
        }
        let tracked =
            flexring::inverse::stream::track_keys(&keys.join(",")).map_err(value_error)?;
        let state = match track_state {
            None => None,
            Some(s) => {
                let text: String = match s.extract::<String>() {
                    Ok(t) => t,
                    Err(_) => s
                        .py()
                        .import("json")?
                        .getattr("dumps")?
                        .call1((s,))?
                        .extract()?,
                };
                Some(serde_json::from_str(&text).map_err(|e| {
                    PyValueError::new_err(format!("track_state: not a saved tracker state: {e}"))
                })?)
            }
        };
        let spec = flexring::inverse::stream::TrackSpec {
            keys: tracked,
            config: flexring::inverse::track::TrackConfig {
                memory_revs: track_memory_revs,
                ..Default::default()
            },
            state,
        };
        let inner = flexring::inverse::stream::StreamEstimator::with_tracking(
            &params.inner,
            cfg,
            stream,
            &spec,
        )
        .map_err(value_error)?;
        with_lateral(inner, lateral)
    }

    /// What the tracker learned (`track=`), to start the next stream from
    /// (`track_state=`): a dict of its keys, their start values and the filter's state; None
    /// without tracking.
    #[getter]
    fn track_state<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.inner.track_state().map(|s| to_py(py, &s)).transpose()
    }

    /// Pushes samples, and optionally the pressure at each [Pa] (within `p0_range_pa`);
    /// returns the revolutions they complete (a list of dicts). A stream with a lateral
    /// channel takes its samples as `lateral=` (one per sample); beside a gauge pair's
    /// `strain_diff`, `samples` is the pair's mean, the in-plane strain (as `signal` writes
    /// `strain`). A missing lateral sample (NaN) costs its revolution's lateral estimate
    /// only.
    #[pyo3(signature = (samples, p0_pa=None, wheel_angle_rad=None, lateral=None))]
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        samples: &Bound<'py, PyAny>,
        p0_pa: Option<&Bound<'py, PyAny>>,
        wheel_angle_rad: Option<&Bound<'py, PyAny>>,
        lateral: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let y = to_vec(samples, "samples")?;
        let p = p0_pa.map(|p| to_vec(p, "p0_pa")).transpose()?;
        let a = wheel_angle_rad
            .map(|a| to_vec(a, "wheel_angle_rad"))
            .transpose()?;
        let mut revs = vec![];
        match (self.lateral, lateral) {
            (None, None) => self
                .inner
                .push_with(&y, p.as_deref(), a.as_deref(), &mut |r| revs.push(r))
                .map_err(value_error)?,
            (Some(_), Some(l)) => {
                let l = to_vec(l, "lateral")?;
                self.inner
                    .push_with_lateral(&y, &l, p.as_deref(), a.as_deref(), &mut |r| revs.push(r))
                    .map_err(value_error)?
            }
            (Some(_), None) => {
                return Err(PyValueError::new_err(
                    "the stream has a lateral channel: give its samples as lateral=",
                ));
            }
            (None, Some(_)) => {
                return Err(PyValueError::new_err(
                    "lateral= samples need a stream with a lateral channel: \
                     StreamEstimator(..., lateral=\"strain_diff\" or \"a_y_mps2\")",
                ));
            }
        }
        revolutions(py, &revs)
    }

    /// Ends the stream; returns the revolutions the last samples complete.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut revs = vec![];
        self.inner.finish(&mut |r| revs.push(r));
        revolutions(py, &revs)
    }

    /// Samples pushed so far.
    #[getter]
    fn samples(&self) -> usize {
        self.inner.samples()
    }

    /// Revolutions so far whose wheel angle (push's `wheel_angle_rad`) was missing,
    /// constant or decreasing around their passage, and that took their angle from the
    /// passages instead.
    #[getter]
    fn angle_fallbacks(&self) -> usize {
        self.inner.angle_fallbacks()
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

/// The stream `inner` with the lateral channel `lateral`, if any.
fn with_lateral(
    inner: flexring::inverse::stream::StreamEstimator,
    lateral: Option<flexring::inverse::lateral::LateralChannel>,
) -> PyResult<StreamEstimator> {
    let inner = match lateral {
        Some(c) => inner.with_lateral(c).map_err(value_error)?,
        None => inner,
    };
    Ok(StreamEstimator { inner, lateral })
}

/// The revolutions as a `flexring.Rows` (a list of dicts with `.to_arrow()` and
/// `.to_pandas()`).
fn revolutions<'py>(
    py: Python<'py>,
    revs: &[flexring::inverse::stream::Revolution],
) -> PyResult<Bound<'py, PyAny>> {
    let list = PyList::empty(py);
    for r in revs {
        list.append(to_py(py, r)?)?;
    }
    py.import("flexring")?.getattr("Rows")?.call1((list,))
}

/// The keys of a revolution's dict, in their order, and `error`: the columns of
/// `flexring.Rows.to_arrow` (the same in every file of a dataset, whatever its revolutions).
/// From the one serialised form of a revolution (a literal estimate: a new field of
/// `Estimate` is a compile error here until it is given).
pub(crate) fn revolution_keys() -> Vec<String> {
    use flexring::inverse::estimate::Estimate;
    use flexring::inverse::lm::StopReason;
    let r = flexring::inverse::stream::Revolution {
        rev: 0,
        t_s: 0.0,
        first_sample: 0,
        samples: 0,
        faults: 0,
        estimate: Ok(Estimate {
            fz_n: 0.0,
            fz_se_n: 0.0,
            slip: Some(0.0),
            slip_se: Some(0.0),
            fx_n: 0.0,
            fx_se_n: 0.0,
            contact_length_m: 0.0,
            contact_length_se_m: 0.0,
            rim_lowering_m: 0.0,
            rim_lowering_se_m: 0.0,
            rms: 0.0,
            noise: 0.0,
            offset_rad: 0.0,
            speed_kmh: 0.0,
            p0_pa: 0.0,
            iterations: 0,
            stop_reason: StopReason::CostChange,
            flags: 0,
        }),
        // The tracked keys' columns (`track_<key>`, `track_<key>_se`) follow these.
        track: None,
        // A lateral stream's columns (REVOLUTION_LATERAL_KEYS) follow these.
        lateral: None,
    };
    // serde_json's map is sorted; the first four keys lead, as the struct has them.
    let keys: Vec<String> = serde_json::to_value(&r)
        .ok()
        .and_then(|v| v.as_object().map(|m| m.keys().cloned().collect()))
        .unwrap_or_default();
    let first = ["rev", "t_s", "first_sample", "samples"];
    first
        .iter()
        .map(|k| k.to_string())
        .chain(keys.into_iter().filter(|k| !first.contains(&k.as_str())))
        .chain(["error".to_string()])
        .collect()
}
