//! `flexring.fit`: parameters fitted to records, as `flexring fit`.

use crate::convert::{array, to_py};
use crate::errors::value_error;
use crate::options::{config, load_model};
use crate::params::Params;
use crate::record::record_from;
use flexring::inverse::identify::{FitConfig, Record};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Fits parameters to records. `records`: file paths (as `flexring signal` writes) or dicts
/// with `phi_rad` or `t_s`, one signal array (`strain`, `w_m`/`dz_m`, `a_r_mps2`) and the
/// condition (`fz_n`, `speed_kmh`, `slip` or `fx_n`, optional `p0_pa`, the pressure [Pa];
/// `p0`, its old name, is deprecated); a path may carry conditions (`"rig.csv:fz_n=500"`)
/// and may be a lab sheet (`fz_n,deflection_m`; `fz_n,p0_pa,contact_length_m`;
/// `mode,natural_frequency_hz`; `slip,fx_n`, as `flexring characterize --out-dir` writes).
/// A record with a lateral channel (`strain_diff` beside `strain`, the pair's mean, with
/// `sensor_offset_lat_m` [m]; or `a_y_mps2` beside `a_r_mps2`; and `slip_angle_rad` [rad])
/// also fits the out-of-plane keys `ei_lat`, `gj`, `k_y`, `k_theta`, `k_y_tread`.
/// Returns a dict report with `params` (a Params), `values`, `std_errors`, `correlation`, `rmse`, `records`, ...
#[pyfunction]
#[pyo3(signature = (records, fit, params, modes=None, load_steps=None, starts=3, load=flexring::LoadModel::DEFAULT.name()))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn fit<'py>(
    py: Python<'py>,
    records: &Bound<'py, PyList>,
    fit: Vec<String>,
    params: &Params,
    modes: Option<usize>,
    load_steps: Option<usize>,
    starts: usize,
    load: &str,
) -> PyResult<Bound<'py, PyDict>> {
    // Lab sheets (a path whose header is a lab record's), then sensor records.
    let mut recs: Vec<Record> = vec![];
    let mut lab = vec![];
    for (i, r) in records.iter().enumerate() {
        if let Ok(arg) = r.extract::<String>() {
            let (path, overrides) = flexring_io::split_record_spec(&arg).map_err(value_error)?;
            if let Some(l) = flexring_io::read_lab_record(&path, &overrides).map_err(value_error)? {
                lab.push(l);
                continue;
            }
        }
        recs.push(record_from(&r, i)?);
    }
    let keys: Vec<&str> = fit.iter().map(String::as_str).collect();
    let model = config(&params.inner, 0.0, modes, load_steps);
    let cfg = FitConfig {
        modes: model.modes,
        load_steps: model.load_steps,
        starts,
        load: load_model(load)?,
        ..FitConfig::default()
    };
    for l in &lab {
        l.check(cfg.modes)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("{}: {e}", l.name)))?;
    }
    let r = flexring::inverse::identify::fit_with_lab(&params.inner, &keys, &recs, &lab, &cfg)
        .map_err(value_error)?;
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
