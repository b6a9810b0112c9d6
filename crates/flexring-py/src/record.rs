//! Records: `flexring.read_record` (a record file, as the CLI reads it) and the records a
//! fit takes (a file path or a dict of arrays and conditions).

use crate::convert::{array, to_vec};
use crate::errors::value_error;
use crate::options::sensor_kind;
use flexring::inverse::identify::{Longitudinal, Record};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Reads a record file as `flexring fit`, `features` and `estimate` do (the same reader:
/// delimiter, BOM, units, named columns): `read_record(path, time_column=None,
/// signal_column=None, time_unit=None, signal_unit=None, sensor=None)` returns a dict with
/// `t_s` (or NaN where the file has none), `phi_rad` (if any), the signal under its column
/// name (`strain`, `dz_m` or `a_r_mps2`) in SI, its lateral channel (`strain_diff` or
/// `a_y_mps2`, if any; beside it the strain is the pair's mean), `p0_pa` (if any), `sensor`, `conditions`
/// (the `# key=value` lines, a dict) and `ignored` (columns not read).
#[pyfunction]
#[pyo3(signature = (path, time_column=None, signal_column=None, time_unit=None, signal_unit=None, sensor=None))]
pub(crate) fn read_record<'py>(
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
    let (mut t, mut phi, mut y, mut p0, mut lat) = (vec![], vec![], vec![], vec![], vec![]);
    while let Some(row) = r.next_row().map_err(value_error)? {
        t.push(row.t_s.unwrap_or(f64::NAN));
        lat.push(row.lateral.unwrap_or(f64::NAN));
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
    if h.lateral.is_some()
        && let Some((column, _)) = flexring::sensor::lateral::LATERAL_COLUMNS
            .iter()
            .find(|(_, s)| *s == h.kind)
    {
        d.set_item(*column, array(py, lat))?;
    }
    d.set_item("sensor", h.kind.name())?;
    let cond = PyDict::new(py);
    for (k, v, _) in &r.conditions {
        use flexring_io::ConditionValue;
        match ConditionValue::parse(v) {
            ConditionValue::Number(x) => cond.set_item(k, x)?,
            ConditionValue::Bool(b) => cond.set_item(k, b)?,
            ConditionValue::Text(t) => cond.set_item(k, t)?,
        }
    }
    d.set_item("conditions", cond)?;
    d.set_item("ignored", h.ignored.clone())?;
    Ok(d)
}

pub(crate) fn record_from(obj: &Bound<'_, PyAny>, i: usize) -> PyResult<Record> {
    if let Ok(arg) = obj.extract::<String>() {
        // `rig.csv` or `rig.csv:fz_n=500,speed_kmh=10`, as `flexring fit --data`.
        let (path, overrides) = flexring_io::split_record_spec(&arg).map_err(value_error)?;
        return flexring_io::read_record(&path, &overrides).map_err(value_error);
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
            || flexring_io::RECORD_CONDITIONS.contains(&key.as_str())
            || flexring_io::RENAMED_CONDITIONS
                .iter()
                .any(|(old, _)| *old == key);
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
    let name: String = get("name")?
        .map(|v| v.extract())
        .transpose()?
        .unwrap_or_else(|| format!("record {i}"));
    // The lateral channel of the signal's sensor (`strain_diff` beside a strain, `a_y_mps2`
    // beside an acceleration), under the files' rule.
    let mut lateral = None;
    for (k, s) in flexring::sensor::lateral::LATERAL_COLUMNS {
        if let Some(v) = get(k)? {
            if s != sensor {
                return Err(PyValueError::new_err(format!(
                    "record {i}: the lateral channel {k:?} goes with a {} signal, not a {} one",
                    s.name(),
                    sensor.name()
                )));
            }
            lateral = Some(
                flexring_io::lateral_record(
                    &name,
                    sensor,
                    k,
                    num("slip_angle_rad")?,
                    num("sensor_offset_lat_m")?,
                    to_vec(&v, k)?,
                    &|_| 0,
                    &y,
                )
                .map_err(value_error)?,
            );
        }
    }
    let longitudinal = match (num("slip")?, num("fx_n")?) {
        (Some(s), _) => Longitudinal::Slip(s),
        (None, Some(f)) => Longitudinal::Force(f),
        (None, None) => Longitudinal::Slip(0.0),
    };
    Ok(Record {
        name,
        fz_n: fz,
        speed_kmh: num("speed_kmh")?.unwrap_or(0.0),
        longitudinal,
        p0_pa: crate::errors::renamed(obj.py(), num("p0_pa")?, num("p0")?, "p0_pa", "p0")?,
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
        lateral,
    })
}
