//! The tables `flexring simulate`, `signal` and `modes` write: CSV and JSON.

#[cfg(feature = "parquet")]
use crate::error::Result;
#[cfg(feature = "parquet")]
use crate::parquet_io::write_parquet;
use flexring::lateral::LateralSummary;
use flexring::modes::ModeCoefficients;
use flexring::sensor::Features;
use flexring::{Curves, Params, Summary};
use serde::Serialize;
use std::fmt::Write as _;
#[cfg(feature = "parquet")]
use std::path::Path;

/// The `summary` object of `flexring simulate --format json` and `flexring signal --format
/// json`: the core's [`Summary`] (its fields are the keys), with the context of the run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// The solve.
    #[serde(flatten)]
    pub summary: Summary,
    /// How the ring sits on the road (gap and penetration).
    #[serde(flatten)]
    pub contact: flexring::unilateral::ContactCheck,
    /// Strain or sensor offset from the mid-surface, outward \[m\].
    pub sensor_offset_m: f64,
    /// Where the parameters came from (preset name or file, with `--set` overrides).
    pub params_source: String,
    /// The parameters used, by key.
    pub params: Params,
    /// The lateral brush's results (`simulate --slip-angle-rad`): `fy_n`, `mz_nm`,
    /// `pneumatic_trail_m`, `cornering_stiffness_n_per_rad`, ... ([`LateralSummary`]).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<LateralSummary>,
    /// The out-of-plane keys used, with the lateral results.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lateral_params: Option<flexring::lateral::LateralParams>,
}

impl RunSummary {
    /// The summary of a solve of `params` (from `params_source`), evaluated at the sensor
    /// offset `sensor_offset_m` \[m\].
    pub fn new(
        summary: &Summary,
        contact: &flexring::unilateral::ContactCheck,
        sensor_offset_m: f64,
        params: &Params,
        params_source: &str,
    ) -> RunSummary {
        RunSummary {
            summary: *summary,
            contact: *contact,
            sensor_offset_m,
            params_source: params_source.to_string(),
            params: *params,
            lateral: None,
            lateral_params: None,
        }
    }

    /// The one-line human summary `flexring simulate` prints to stderr.
    pub fn one_line(&self) -> String {
        let s = &self.summary;
        // The unilateral contact's "load steps" are its grid's points in contact.
        let steps = if s.load == flexring::LoadModel::Unilateral {
            "points in contact"
        } else {
            "load steps"
        };
        let rolling = if s.rolling_resistance != 0.0 {
            format!(", rolling resistance {:.4}", s.rolling_resistance)
        } else {
            String::new()
        };
        let lateral = match &self.lateral {
            Some(l) => format!(
                ", slip angle {:+.4} rad: Fy {:.1} N, Mz {:.2} N m, pneumatic trail {:.1} mm, \
                 cornering stiffness {:.0} N/rad",
                l.slip_angle_rad,
                l.fy_n,
                l.mz_nm,
                l.pneumatic_trail_m * 1e3,
                l.cornering_stiffness_n_per_rad
            ),
            None => String::new(),
        };
        format!(
            "{} {} load, Fz {:.1} N, slip {:+.4}, {:.1} km/h: Fx {:.1} N, patch half-angle {:.4} rad \
             ({} rule), contact length {:.1} mm, rim lowering {:.2} mm{rolling}{lateral} ({} modes, {} {steps})",
            self.params_source,
            s.load.name(),
            s.fz_n,
            s.slip,
            s.speed_kmh,
            s.fx_n,
            s.patch_half_angle_rad,
            s.patch_rule.name(),
            s.contact_length_m * 1e3,
            s.rim_lowering_m * 1e3,
            s.modes,
            s.load_steps,
        )
    }
}

/// The CSV header of a simulation table.
pub const CURVES_HEADER: &str = "phi_rad,w_m,v_m,strain,x_m,z_m";

/// The curves as CSV: a header line, then `phi_rad,w_m,v_m,strain,x_m,z_m` per angle, in
/// shortest round-trip notation.
pub fn curves_to_csv(c: &Curves) -> String {
    curves_to_csv_with(c, None)
}

/// The lateral columns `simulate --slip-angle-rad` appends: `u_m` (the lateral
/// displacement) and `theta_rad` (the twist).
pub const LATERAL_CURVES_HEADER: &str = "u_m,theta_rad";

/// [`curves_to_csv`], with the lateral displacement and twist `(u_m, theta_rad)` at the
/// same angles as two more columns when given.
pub fn curves_to_csv_with(c: &Curves, lateral: Option<(&[f64], &[f64])>) -> String {
    let mut out = String::with_capacity(c.phi.len() * 160);
    out.push_str(CURVES_HEADER);
    let Some((u, theta)) = lateral else {
        out.push('\n');
        push_curve_rows(&mut out, None, c);
        return out;
    };
    out.push(',');
    out.push_str(LATERAL_CURVES_HEADER);
    out.push('\n');
    for j in 0..c.phi.len() {
        let _ = writeln!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            c.phi[j], c.w[j], c.v[j], c.strain[j], c.x[j], c.z[j], u[j], theta[j]
        );
    }
    out
}

/// Appends one CSV row per angle of `c`, `phi_rad,w_m,v_m,strain,x_m,z_m`, each row led by
/// `label,` when a label is given (the `curve` column of multi-curve tables).
pub fn push_curve_rows(out: &mut String, label: Option<&str>, c: &Curves) {
    for j in 0..c.phi.len() {
        if let Some(l) = label {
            out.push_str(l);
            out.push(',');
        }
        let _ = writeln!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?}",
            c.phi[j], c.w[j], c.v[j], c.strain[j], c.x[j], c.z[j]
        );
    }
}

#[derive(Serialize)]
struct CurvesJson<'a> {
    phi_rad: &'a [f64],
    w_m: &'a [f64],
    v_m: &'a [f64],
    strain: &'a [f64],
    x_m: &'a [f64],
    z_m: &'a [f64],
    pressure_n_per_m: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    u_m: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    theta_rad: Option<&'a [f64]>,
    summary: &'a RunSummary,
}

/// The curves and summary as a JSON object (arrays named like the CSV columns, the road's
/// vertical pressure `pressure_n_per_m` \[N/m\] at the same angles, the lateral
/// displacement `u_m` and twist `theta_rad` when given, and `summary`).
pub fn curves_to_json(
    c: &Curves,
    pressure_n_per_m: &[f64],
    lateral: Option<(&[f64], &[f64])>,
    summary: &RunSummary,
) -> String {
    let j = CurvesJson {
        u_m: lateral.map(|l| l.0),
        theta_rad: lateral.map(|l| l.1),
        pressure_n_per_m,
        phi_rad: &c.phi,
        w_m: &c.w,
        v_m: &c.v,
        strain: &c.strain,
        x_m: &c.x,
        z_m: &c.z,
        summary,
    };
    serde_json::to_string_pretty(&j).expect("plain numbers and strings serialise")
}

/// A sampled sensor record: times, fixed-frame angles and one or two signal channels.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalTable<'a> {
    /// Condition lines written as `# key=value` comments before the header (`fz_n`,
    /// `speed_kmh`, `p0`, `slip`, `signal`, ...), so that the file documents itself and can be
    /// read back as a measurement record.
    pub conditions: Vec<(String, String)>,
    /// Sample times \[s\].
    pub t_s: &'a [f64],
    /// Fixed-frame sensor angles \[rad\].
    pub phi_rad: &'a [f64],
    /// `(column name, values)`: `strain`, `dz_m`, or `a_r_mps2` and `a_t_mps2`.
    pub channels: Vec<(&'static str, &'a [f64])>,
}

/// The record as CSV: `# key=value` condition lines, then the header
/// `t_s,phi_rad,<channels>` and one row per sample.
pub fn signal_to_csv(s: &SignalTable) -> String {
    let mut out = String::with_capacity(s.t_s.len() * 64);
    for (k, v) in &s.conditions {
        let _ = writeln!(out, "# {k}={v}");
    }
    out.push_str("t_s,phi_rad");
    for (name, _) in &s.channels {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for j in 0..s.t_s.len() {
        let _ = write!(out, "{:?},{:?}", s.t_s[j], s.phi_rad[j]);
        for (_, c) in &s.channels {
            let _ = write!(out, ",{:?}", c[j]);
        }
        out.push('\n');
    }
    out
}

/// The record as Apache Parquet (feature `parquet`): the columns of [`signal_to_csv`] as
/// float64 columns, the condition lines as the file's key–value metadata. Atomic.
#[cfg(feature = "parquet")]
pub fn signal_to_parquet(s: &SignalTable, path: &Path) -> Result<()> {
    let mut columns: Vec<(&str, &[f64])> = vec![("t_s", s.t_s), ("phi_rad", s.phi_rad)];
    columns.extend(s.channels.iter().map(|(n, c)| (*n, *c)));
    write_parquet(path, &s.conditions, &columns)
}

/// The record, summary and features as one JSON object: `t_s`, `phi_rad`, the channels by
/// name, `summary` and `features` (null when none were extracted).
pub fn signal_to_json(
    s: &SignalTable,
    summary: &RunSummary,
    features: Option<&Features>,
) -> String {
    let mut map = serde_json::Map::new();
    map.insert("t_s".into(), serde_json::json!(s.t_s));
    map.insert("phi_rad".into(), serde_json::json!(s.phi_rad));
    for (name, c) in &s.channels {
        map.insert((*name).into(), serde_json::json!(c));
    }
    map.insert(
        "conditions".into(),
        serde_json::Value::Object(
            s.conditions
                .iter()
                .map(|(k, v)| (k.clone(), crate::ConditionValue::parse(v).to_json()))
                .collect(),
        ),
    );
    map.insert(
        "summary".into(),
        serde_json::to_value(summary).expect("plain numbers and strings serialise"),
    );
    map.insert(
        "features".into(),
        features.map_or(serde_json::Value::Null, |f| {
            serde_json::to_value(f).expect("plain numbers serialise")
        }),
    );
    serde_json::to_string_pretty(&serde_json::Value::Object(map)).expect("serialisable")
}

/// The modes as CSV: one row per mode, the columns named as [`ModeCoefficients`]
/// serialises them (with units; the same keys as [`modes_to_json`]).
pub fn modes_to_csv(modes: &[ModeCoefficients]) -> String {
    let mut w = csv::Writer::from_writer(vec![]);
    for c in modes {
        w.serialize(c).expect("numbers serialise to CSV");
    }
    String::from_utf8(w.into_inner().expect("a Vec does not fail"))
        .expect("CSV of numbers is UTF-8")
}

/// The modes as an aligned text table for people.
pub fn modes_to_table(modes: &[ModeCoefficients]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:>4} {:>11} {:>9} {:>11} {:>9} {:>11} {:>11} {:>10} {:>11} {:>11} {:>9} {:>8}",
        "n", "k_n", "m_n", "g_n", "c_n", "M_n", "G_n", "C_n", "A_n1", "A_n2", "n*gam_n", "f_n"
    );
    let _ = writeln!(
        out,
        "{:>4} {:>11} {:>9} {:>11} {:>9} {:>11} {:>11} {:>10} {:>11} {:>11} {:>9} {:>8}",
        "",
        "[N/m^2]",
        "[kg/m]",
        "[kg/(m s)]",
        "[N s/m^2]",
        "[N/m^2]",
        "[N/m^2]",
        "[N/m^2]",
        "[m^2/N]",
        "[m^2/N]",
        "[rad]",
        "[Hz]"
    );
    for c in modes {
        let _ = writeln!(
            out,
            "{:>4} {:>11.4e} {:>9.3} {:>11.4e} {:>9.2} {:>11.4e} {:>11.4e} {:>10.3e} {:>11.4e} {:>11.4e} {:>9.5} {:>8.2}",
            c.n,
            c.k_n,
            c.m_n,
            c.g_n,
            c.c_n,
            c.big_m_n,
            c.big_g_n,
            c.big_c_n,
            c.a_n1,
            c.a_n2,
            c.n_gamma_n,
            c.natural_frequency_hz
        );
    }
    out
}

/// The modes as JSON (an array of objects, keys as the CSV columns).
pub fn modes_to_json(modes: &[ModeCoefficients]) -> String {
    serde_json::to_string_pretty(modes).expect("plain numbers serialise")
}
