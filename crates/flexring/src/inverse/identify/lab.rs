//! The standard measurements of a tire lab as fit records (#25, item 10), and the same
//! quantities from a tire's parameters (`flexring characterize`): one model of each, used by
//! both, so that a characterisation fits back to its parameters.
//!
//! | kind | columns | the model's value |
//! |---|---|---|
//! | [`LabKind::Deflection`] | `fz_n`, `deflection_m` | the rim lowering δ \[m\] at rest under Fz |
//! | [`LabKind::Footprint`] | `fz_n`, `p0_pa`, `contact_length_m` | the contact length \[m\] at rest under Fz, at the pressure (0: the tire's) |
//! | [`LabKind::Modes`] | `mode`, `natural_frequency_hz` | mode n's natural frequency at rest \[Hz\] (eq. 5, the modal coefficients) |
//! | [`LabKind::SlipCurve`] | `slip`, `fx_n` (and the condition `fz_n`) | the brush force Fx \[N\] at the slip, under Fz, at rest |
//!
//! Each point's residual is `(model − measured)/σ` with σ the record's `noise` (the
//! standard deviation of one value, in its unit), or, when the record gives none, 1 % of the
//! RMS of its values: each kind then weighs like a sensor record measured to 1 %. The
//! solves are those of the fit's load model (the unilateral contact by default) on the fit's
//! modes, at rest.

use crate::{Error, LoadModel, Model, ModelConfig, Params, Result};
use alloc::string::String;
use alloc::vec::Vec;

/// What a lab record measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabKind {
    /// A vertical stiffness curve: deflection against load.
    Deflection,
    /// Footprint lengths against load and pressure (ink prints, ASTM F870-style).
    Footprint,
    /// Natural frequencies of the modes (a tap test).
    Modes,
    /// A longitudinal force against slip (a rig), at one load.
    SlipCurve,
}

impl LabKind {
    /// Every kind.
    pub const ALL: [LabKind; 4] = [
        LabKind::Deflection,
        LabKind::Footprint,
        LabKind::Modes,
        LabKind::SlipCurve,
    ];

    /// The kind's name (`flexring fit`'s report, the docs).
    pub fn name(self) -> &'static str {
        match self {
            LabKind::Deflection => "deflection",
            LabKind::Footprint => "footprint",
            LabKind::Modes => "modes",
            LabKind::SlipCurve => "slip_curve",
        }
    }

    /// The columns of its CSV: the inputs of a point, then the measured value.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            LabKind::Deflection => &["fz_n", "deflection_m"],
            LabKind::Footprint => &["fz_n", "p0_pa", "contact_length_m"],
            LabKind::Modes => &["mode", "natural_frequency_hz"],
            LabKind::SlipCurve => &["slip", "fx_n"],
        }
    }

    /// The kind whose columns are exactly `columns` (in any order), if any.
    pub fn of_columns(columns: &[&str]) -> Option<LabKind> {
        LabKind::ALL.into_iter().find(|k| {
            k.columns().len() == columns.len() && k.columns().iter().all(|c| columns.contains(c))
        })
    }
}

/// One lab measurement set: its points and values.
#[derive(Debug, Clone, PartialEq)]
pub struct LabRecord {
    /// A name for reports (the file name).
    pub name: String,
    /// What it measured.
    pub kind: LabKind,
    /// The inputs of each point, in the order of [`LabKind::columns`] (a second input only
    /// for the footprint's pressure; 0 otherwise).
    pub x: Vec<[f64; 2]>,
    /// The measured values, in their unit (m, m, Hz, N).
    pub y: Vec<f64>,
    /// The load of a slip curve \[N\].
    pub fz_n: Option<f64>,
    /// The standard deviation of one value, in its unit (default: 1 % of the values' RMS).
    pub noise: Option<f64>,
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidInput {
        name,
        value,
        reason,
    }
}

impl LabRecord {
    /// Checks one point of a sheet of `kind`: its inputs `x` (the second unused but by
    /// footprints) and its value `y`, against the model's highest mode `modes`. The rule of
    /// [`LabRecord::check`], which readers call per row to name its line.
    pub fn check_point(kind: LabKind, x: [f64; 2], y: f64, modes: usize) -> Result<()> {
        if let Some(bad) = x.iter().chain([&y]).find(|v| !v.is_finite()) {
            return Err(invalid("lab record", *bad, "a value is not finite"));
        }
        match kind {
            LabKind::Deflection | LabKind::Footprint => {
                crate::rules::FZ_N.check(x[0])?;
            }
            LabKind::Modes if x[0] < 0.0 || x[0] > modes as f64 || libm::trunc(x[0]) != x[0] => {
                return Err(invalid(
                    "mode",
                    x[0],
                    "a mode is a whole number from 0 to the fit's modes",
                ));
            }
            LabKind::SlipCurve => {
                crate::rules::SLIP.check(x[0])?;
            }
            LabKind::Modes => {}
        }
        if kind == LabKind::Footprint && x[1] < 0.0 {
            return Err(invalid(
                "p0_pa",
                x[1],
                "a pressure is not negative (0: the tire's)",
            ));
        }
        // A deflection, a contact length and a frequency are positive; a slip curve's
        // force has the slip's sign, any.
        let value = kind.columns()[kind.columns().len() - 1];
        if kind != LabKind::SlipCurve && y <= 0.0 {
            return Err(Error::InvalidInput {
                name: value,
                value: y,
                reason: "a deflection, a contact length or a frequency is positive",
            });
        }
        Ok(())
    }

    /// Checks the record against the model's highest mode `modes`.
    pub fn check(&self, modes: usize) -> Result<()> {
        if self.y.is_empty() {
            return Err(Error::InvalidChoice {
                name: "lab record",
                reason: "a lab sheet has no points: give one row at least under its header",
            });
        }
        if self.x.len() != self.y.len() {
            return Err(Error::BufferLength {
                name: "lab record points",
                expected: self.x.len(),
                got: self.y.len(),
            });
        }
        for (x, y) in self.x.iter().zip(&self.y) {
            Self::check_point(self.kind, *x, *y, modes)?;
        }
        match (self.kind, self.fz_n) {
            (LabKind::SlipCurve, f) => {
                crate::rules::FZ_N.check(f.ok_or(Error::InvalidChoice {
                    name: "fz_n",
                    reason: "a slip curve needs its load: the condition `# fz_n=`",
                })?)?;
            }
            (_, Some(f)) => {
                return Err(Error::InvalidInput {
                    name: "fz_n",
                    value: f,
                    reason: "only a slip curve has a load condition; this sheet's loads are its \
                             fz_n column",
                });
            }
            (_, None) => {}
        }
        if let Some(s) = self.noise
            && !(s.is_finite() && s > 0.0)
        {
            return Err(invalid("noise", s, "a noise is finite and positive"));
        }
        Ok(())
    }

    /// The σ each residual is divided by: `noise`, or 1 % of the values' RMS.
    pub fn sigma(&self) -> f64 {
        self.noise.unwrap_or_else(|| {
            let rms = libm::sqrt(self.y.iter().map(|v| v * v).sum::<f64>() / self.y.len() as f64);
            0.01 * rms.max(f64::MIN_POSITIVE)
        })
    }
}

/// A model at rest for lab values: `modes` modes, `load_steps` load steps, the unilateral
/// contact prepared when `load` is it.
pub fn lab_model(
    params: &Params,
    modes: usize,
    load_steps: usize,
    load: LoadModel,
) -> Result<Model> {
    let mut m = Model::new(
        params,
        ModelConfig {
            speed_kmh: 0.0,
            modes,
            load_steps,
        },
    )?;
    if load == LoadModel::Unilateral {
        m.prepare_unilateral()?;
    }
    Ok(m)
}

/// The model's value of one point of `kind` (see the module's table) for the tire `params`
/// on `model` (a [`lab_model`]; its parameters are set here): `x` the point's inputs, `fz_n`
/// a slip curve's load.
pub fn lab_value(
    model: &mut Model,
    params: &Params,
    load: LoadModel,
    kind: LabKind,
    x: [f64; 2],
    fz_n: Option<f64>,
) -> Result<f64> {
    let mut p = *params;
    if kind == LabKind::Footprint && x[1] > 0.0 {
        p.p0 = x[1];
    }
    model.set_params(&p)?;
    let solve = |model: &mut Model, fz: f64, slip: f64| {
        let phi_r = if load == LoadModel::Unilateral {
            0.0
        } else {
            model.geometric_patch(fz)?.phi_r
        };
        model.solve(&super::load_case(load, fz, slip, phi_r))
    };
    Ok(match kind {
        LabKind::Deflection => solve(model, x[0], 0.0)?.rim_lowering_m,
        LabKind::Footprint => solve(model, x[0], 0.0)?.contact_length_m,
        LabKind::Modes => model.basis().coefficients()[x[0] as usize].natural_frequency_hz,
        LabKind::SlipCurve => solve(model, fz_n.unwrap_or(crate::config::FZ_N), x[0])?.fx_n,
    })
}

/// A tire's standard characteristics at the load `fz_n` \[N\] (`flexring characterize`), on
/// `model` (a [`lab_model`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Characteristics {
    /// The load \[N\].
    pub fz_n: f64,
    /// The deflection (rim lowering) at it \[m\].
    pub deflection_m: f64,
    /// The vertical stiffness dFz/dδ at it \[N/m\] (central differences at ±5 % of Fz).
    pub vertical_stiffness_n_per_m: f64,
    /// The contact length at it \[m\].
    pub contact_length_m: f64,
    /// The slip stiffness dFx/ds at zero slip \[N\] (central differences at ±0.002).
    pub cx_n: f64,
    /// The loaded radius `R − δ` \[m\].
    pub loaded_radius_m: f64,
    /// The effective rolling radius \[m\]: `R`, the ring's. The belt is inextensible, so a
    /// revolution rolls its length `2πR` whatever the load (the model's `Ω = V/R`); a real
    /// tire's is a little below R, by its tread's compression.
    pub effective_rolling_radius_m: f64,
    /// The natural frequencies at rest of the modes 0 to 8 \[Hz\].
    pub natural_frequency_hz: [f64; 9],
}

/// The [`Characteristics`] of `params` at `fz_n` \[N\].
pub fn characterize(
    model: &mut Model,
    params: &Params,
    load: LoadModel,
    fz_n: f64,
) -> Result<Characteristics> {
    crate::rules::FZ_N.check(fz_n)?;
    let mut v = |kind, x: [f64; 2], fz: Option<f64>| lab_value(model, params, load, kind, x, fz);
    let deflection_m = v(LabKind::Deflection, [fz_n, 0.0], None)?;
    let (lo, hi) = (0.95 * fz_n, 1.05 * fz_n);
    let d_lo = v(LabKind::Deflection, [lo, 0.0], None)?;
    let d_hi = v(LabKind::Deflection, [hi, 0.0], None)?;
    let contact_length_m = v(LabKind::Footprint, [fz_n, 0.0], None)?;
    let ds = 0.002;
    let f_hi = v(LabKind::SlipCurve, [ds, 0.0], Some(fz_n))?;
    let f_lo = v(LabKind::SlipCurve, [-ds, 0.0], Some(fz_n))?;
    let mut natural_frequency_hz = [0.0; 9];
    for (n, f) in natural_frequency_hz.iter_mut().enumerate() {
        *f = v(LabKind::Modes, [n as f64, 0.0], None)?;
    }
    Ok(Characteristics {
        fz_n,
        deflection_m,
        vertical_stiffness_n_per_m: (hi - lo) / (d_hi - d_lo),
        contact_length_m,
        cx_n: (f_hi - f_lo) / (2.0 * ds),
        loaded_radius_m: params.radius - deflection_m,
        effective_rolling_radius_m: params.radius,
        natural_frequency_hz,
    })
}

/// The loads of [`lab_sheets`], as fractions of the characterisation's load.
pub const SHEET_LOADS: [f64; 5] = [0.25, 0.5, 0.75, 1.0, 1.25];
/// The pressures of [`lab_sheets`]' footprints, as fractions of the tire's `p0`.
pub const SHEET_PRESSURES: [f64; 2] = [0.8, 1.2];
/// The slips of [`lab_sheets`]' slip curve.
pub const SHEET_SLIPS: [f64; 6] = [-0.04, -0.02, -0.005, 0.005, 0.02, 0.04];
/// The modes of [`lab_sheets`]' tap test.
pub const SHEET_MODES: usize = 9;

/// The four lab sheets of a tire around the load `fz_n` \[N\], as flexring makes them
/// (`flexring characterize --out-dir`): deflections and footprints at [`SHEET_LOADS`] (the
/// footprints at [`SHEET_PRESSURES`] too), the frequencies of modes 0 to 8, and the slip curve
/// at [`SHEET_SLIPS`] under `fz_n`; each named by its kind.
pub fn lab_sheets(
    model: &mut Model,
    params: &Params,
    load: LoadModel,
    fz_n: f64,
) -> Result<Vec<LabRecord>> {
    crate::rules::FZ_N.check(fz_n)?;
    let loads: Vec<f64> = SHEET_LOADS.iter().map(|f| f * fz_n).collect();
    let points = [
        (
            LabKind::Deflection,
            loads.iter().map(|f| [*f, 0.0]).collect::<Vec<_>>(),
            None,
        ),
        (
            LabKind::Footprint,
            loads
                .iter()
                .flat_map(|f| SHEET_PRESSURES.map(|p| [*f, p * params.p0]))
                .collect(),
            None,
        ),
        (
            LabKind::Modes,
            (0..SHEET_MODES).map(|n| [n as f64, 0.0]).collect(),
            None,
        ),
        (
            LabKind::SlipCurve,
            SHEET_SLIPS.iter().map(|s| [*s, 0.0]).collect(),
            Some(fz_n),
        ),
    ];
    let mut out = Vec::with_capacity(points.len());
    for (kind, x, fz) in points {
        let y = x
            .iter()
            .map(|x| lab_value(model, params, load, kind, *x, fz))
            .collect::<Result<Vec<f64>>>()?;
        out.push(LabRecord {
            name: String::from(kind.name()),
            kind,
            x,
            y,
            fz_n: fz,
            noise: None,
        });
    }
    Ok(out)
}
