//! The Rust half of `flexring.sweep` and `flexring.sweep_len` (`_sweep`, `_sweep_len`): the
//! cases of a grid or a case table, solved with the GIL released, as `flexring sweep`.

use crate::convert::{array, to_vec};
use crate::errors::value_error;
use crate::options::{load_model, sensor_kind};
use crate::params::Params;
use flexring::Preset;
use numpy::IntoPyArray;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The values of one sweep axis or case-table column: a spec string (`start:stop:count` or
/// `v1,v2,...`), or a sequence (numbers, or preset names for `preset`).
fn axis_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<flexring_sweep::Axis> {
    use flexring_sweep::{Axis, SweepKey, Values};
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
) -> PyResult<flexring_sweep::Cases> {
    use flexring_sweep::Cases;
    let axes = |d: &Bound<'_, PyDict>| -> PyResult<Vec<flexring_sweep::Axis>> {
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
#[pyo3(signature = (params, grid=None, cases=None, fz_n=flexring::config::FZ_N, slip=0.0, speed_kmh=0.0, load=flexring::LoadModel::DEFAULT.name(), modes=None, load_steps=None, sensor_offset_m=None, signal=None, features=false, sample_rate_hz=10000.0, curves_points=0, threads=None, start=0, stop=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn _sweep<'py>(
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
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>)> {
    use flexring_sweep::{Base, SweepOptions};
    use flexring_sweep::{Column, Sweep};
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
    flexring_sweep::SweepWorker::new(options).map_err(value_error)?;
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
    let table = match progress {
        None => py
            .detach(|| sweep.table_of(start..stop, threads))
            .map_err(value_error)?,
        // `progress(done, total)` on this thread, at least every PROGRESS_EVERY; an
        // exception in it stops the sweep after the chunk in progress and is raised.
        Some(callback) => {
            let callback = callback.unbind();
            let total = stop - start;
            let stop_flag = std::sync::atomic::AtomicBool::new(false);
            let mut raised: Option<PyErr> = None;
            let mut all: Option<flexring_sweep::Table> = None;
            py.detach(|| {
                sweep.run::<flexring_sweep::SweepError>(
                    start..stop,
                    sweep.default_chunk()?,
                    threads,
                    Some(&stop_flag),
                    |t| {
                        match all.as_mut() {
                            Some(a) => a.append(t),
                            None => all = Some(t),
                        }
                        Ok(())
                    },
                    |done| {
                        Python::attach(|py| {
                            if raised.is_none()
                                && let Err(e) = callback.call1(py, (done, total))
                            {
                                raised = Some(e);
                                stop_flag.store(true, std::sync::atomic::Ordering::Relaxed);
                            }
                        })
                    },
                )
            })
            .map_err(value_error)?;
            if let Some(e) = raised {
                return Err(e);
            }
            all.unwrap_or_else(|| sweep.empty_table())
        }
    };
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
pub(crate) fn _sweep_len(
    grid: Option<&Bound<'_, PyDict>>,
    cases: Option<&Bound<'_, PyDict>>,
) -> PyResult<usize> {
    Ok(cases_of(grid, cases)?.len())
}
