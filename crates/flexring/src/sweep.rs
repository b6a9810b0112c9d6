//! Sweeps: one row of outputs per case of a design of experiments (tire × load × slip or
//! force × speed), the pre-calibration of the paper's last section.
//!
//! - [`Axis`] and [`Cases`]: the cases, as the Cartesian product of axes (`KEY=SPEC`, SPEC
//!   `start:stop:count` or `v1,v2,...`) or as the rows of a case table. Keys: the load-case
//!   keys `fz_n`, `slip`, `fx_n` (a target force: the slip is solved for), `speed_kmh`; any
//!   parameter key ([`crate::params::KEYS`]); `preset`.
//! - [`SweepWorker`]: solves one [`SweepCase`] into a [`SweepRow`], and samples the case's
//!   sensor signal and curves into its own buffers. One per thread; it plans a model per set
//!   of modes and load steps, then changes tire and speed in place, so a case allocates
//!   nothing (checked by the counting-allocator test) unless it needs a new number of modes,
//!   a new radius for the signal, or a new sensor plan.
//!
//! A row is the one `flexring simulate` (and `signal --features`) gives for its case to
//! about 1e-14 relative: the geometric patch of a case is started from the previous case's
//! ([`crate::patch::PatchHint`]), whose root agrees with the cold solve's to
//! [`crate::patch::PATCH_XTOL_RAD`]. The start is dropped at every case index that is a
//! multiple of [`WARM_BLOCK`] (and by [`SweepWorker::reset`]), so that a row depends only on
//! its case and its place in its block: the same rows whatever the number of threads, or the
//! split into partitions whose starts are multiples of [`WARM_BLOCK`].

use crate::contact::{Loads, PatchSpec};
use crate::patch::PatchHint;
use crate::sensor::{self, Features, Sampling, SensorKind, SensorPlan};
use crate::{Error, LoadCase, LoadModel, Model, ModelConfig, Params, Preset, Result};
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;

/// Cases per block of warm starts (see the [module docs](self)).
pub const WARM_BLOCK: usize = 64;

/// The most cases one sweep may have.
pub const MAX_CASES: usize = 1_000_000_000;

/// A key of a sweep axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepKey {
    /// Vertical load Fz \[N\].
    FzN,
    /// Slip ratio \[-\].
    Slip,
    /// Target longitudinal force Fx \[N\]: the slip is solved for.
    FxN,
    /// Rolling speed \[km/h\].
    SpeedKmh,
    /// A built-in parameter set.
    Preset,
    /// A tire parameter ([`crate::params::KEYS`]).
    Param(&'static str),
}

impl SweepKey {
    /// The key of a name: `fz_n`, `slip`, `fx_n`, `speed_kmh`, `preset` or a parameter key.
    pub fn from_name(name: &str) -> Result<SweepKey> {
        Ok(match name {
            "fz_n" => SweepKey::FzN,
            "slip" => SweepKey::Slip,
            "fx_n" => SweepKey::FxN,
            "speed_kmh" => SweepKey::SpeedKmh,
            "preset" => SweepKey::Preset,
            other => match crate::params::KEYS.iter().find(|k| **k == other) {
                Some(k) => SweepKey::Param(k),
                None => {
                    return Err(Error::UnknownKey {
                        key: other.to_string(),
                        known: &SWEEP_KEYS,
                    });
                }
            },
        })
    }

    /// Its name (the column's name in case tables and outputs).
    pub fn name(self) -> &'static str {
        match self {
            SweepKey::FzN => "fz_n",
            SweepKey::Slip => "slip",
            SweepKey::FxN => "fx_n",
            SweepKey::SpeedKmh => "speed_kmh",
            SweepKey::Preset => "preset",
            SweepKey::Param(k) => k,
        }
    }
}

/// The keys of a sweep axis that are not tire parameters.
const CASE_KEYS: [&str; 5] = ["fz_n", "slip", "fx_n", "speed_kmh", "preset"];

/// Every key a sweep axis may have: the case keys, then every tire parameter
/// ([`crate::params::KEYS`], the one list of them).
pub const SWEEP_KEYS: [&str; CASE_KEYS.len() + crate::params::KEY_COUNT] = {
    let mut out = [""; CASE_KEYS.len() + crate::params::KEY_COUNT];
    let mut i = 0;
    while i < out.len() {
        out[i] = if i < CASE_KEYS.len() {
            CASE_KEYS[i]
        } else {
            crate::params::KEYS[i - CASE_KEYS.len()]
        };
        i += 1;
    }
    out
};

/// The values of an axis.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers, in the key's SI unit.
    Numbers(Vec<f64>),
    /// Presets (the `preset` key).
    Presets(Vec<Preset>),
}

impl Values {
    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Values::Numbers(v) => v.len(),
            Values::Presets(v) => v.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One axis of a sweep: a key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The key.
    pub key: SweepKey,
    /// Its values.
    pub values: Values,
}

fn spec_error(key: &str, spec: &str, reason: &'static str) -> Error {
    Error::SweepSpec {
        key: key.to_string(),
        spec: spec.to_string(),
        reason,
    }
}

impl Axis {
    /// An axis from `KEY=SPEC`: SPEC is `start:stop:count` (count ≥ 1 values evenly spaced
    /// from start to stop, both included; one value is start) or a list `v1,v2,...`; for
    /// `preset`, a list of preset names. At most 10⁶ values; every number finite.
    pub fn parse(text: &str) -> Result<Axis> {
        let (key, spec) = text
            .split_once('=')
            .ok_or_else(|| spec_error(text, "", "expected KEY=SPEC"))?;
        Axis::of(key.trim(), spec.trim())
    }

    /// An axis from its key and SPEC (as [`Axis::parse`]).
    pub fn of(key: &str, spec: &str) -> Result<Axis> {
        let k = SweepKey::from_name(key)?;
        let values = if k == SweepKey::Preset {
            let mut v = Vec::new();
            for name in spec.split(',') {
                v.push(Preset::from_name(name.trim())?);
            }
            Values::Presets(v)
        } else if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            if parts.len() != 3 {
                return Err(spec_error(key, spec, "a range is start:stop:count"));
            }
            let number = |s: &str| -> Result<f64> {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| spec_error(key, spec, "start and stop must be finite numbers"))
            };
            let (start, stop) = (number(parts[0])?, number(parts[1])?);
            let count: usize = parts[2].trim().parse().map_err(|_| {
                spec_error(
                    key,
                    spec,
                    "the count must be a whole number from 1 to 1000000",
                )
            })?;
            if count == 0 || count > 1_000_000 {
                return Err(spec_error(
                    key,
                    spec,
                    "the count must be a whole number from 1 to 1000000",
                ));
            }
            Values::Numbers(linspace(start, stop, count))
        } else {
            let mut v = Vec::new();
            for s in spec.split(',') {
                let x = s
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| spec_error(key, spec, "every value must be a finite number"))?;
                v.push(x);
            }
            if v.len() > 1_000_000 {
                return Err(spec_error(key, spec, "at most 1000000 values"));
            }
            Values::Numbers(v)
        };
        Ok(Axis { key: k, values })
    }
}

/// `count` values from `start` to `stop`, both included: `start + (stop − start)·i/(count − 1)`.
fn linspace(start: f64, stop: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![start];
    }
    (0..count)
        .map(|i| {
            if i == count - 1 {
                stop
            } else {
                start + (stop - start) * (i as f64 / (count - 1) as f64)
            }
        })
        .collect()
}

/// What a case takes from outside its axes: the tire (with the overrides to apply again on a
/// `preset` axis' tires) and the load case's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Base {
    /// The tire, overrides applied.
    pub params: Params,
    /// Overrides applied to every tire of a `preset` axis (the command line's `--set`).
    pub sets: Vec<(&'static str, f64)>,
    /// Vertical load \[N\] when no axis gives it.
    pub fz_n: f64,
    /// Slip \[-\] when no axis gives it (nor `fx_n`).
    pub slip: f64,
    /// Rolling speed \[km/h\] when no axis gives it.
    pub speed_kmh: f64,
}

impl Base {
    /// The tire `params`, no overrides, 3000 N, free rolling, at rest.
    pub fn new(params: Params) -> Base {
        Base {
            params,
            sets: Vec::new(),
            fz_n: 3000.0,
            slip: 0.0,
            speed_kmh: 0.0,
        }
    }
}

/// One case: a tire, a load and a slip (or a target force) and a speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepCase {
    /// The tire (checked when the case is run).
    pub params: Params,
    /// Vertical load \[N\].
    pub fz_n: f64,
    /// Slip ratio \[-\] (ignored when `fx_n` is given).
    pub slip: f64,
    /// Target longitudinal force \[N\], if the slip is to be solved for.
    pub fx_n: Option<f64>,
    /// Rolling speed \[km/h\].
    pub speed_kmh: f64,
}

/// The cases of a sweep: a Cartesian product of axes or the rows of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Cases {
    axes: Vec<Axis>,
    product: bool,
    len: usize,
}

impl Cases {
    /// The Cartesian product of `axes`, in the order given: the first axis varies slowest
    /// and the last fastest (row-major, as nested loops written in that order). Put the
    /// tire and speed axes first and `fz_n` then `slip` last: cases that share a tire and
    /// speed then follow each other, and a load shares its patch with its slips. No axes:
    /// one case, the base. A key may appear once; `slip` and `fx_n` exclude each other.
    pub fn grid(axes: Vec<Axis>) -> Result<Cases> {
        check_keys(&axes)?;
        let mut len: usize = 1;
        for a in &axes {
            if a.values.is_empty() {
                return Err(spec_error(
                    a.key.name(),
                    "",
                    "an axis needs at least one value",
                ));
            }
            len = len
                .checked_mul(a.values.len())
                .filter(|n| *n <= MAX_CASES)
                .ok_or(Error::InvalidInput {
                    name: "cases",
                    value: len as f64 * a.values.len() as f64,
                    reason: "a sweep has at most 1e9 cases",
                })?;
        }
        Ok(Cases {
            axes,
            product: true,
            len,
        })
    }

    /// The rows of a case table: column `i` of every axis is case `i` (the columns must be
    /// equally long, at most [`MAX_CASES`]).
    pub fn table(columns: Vec<Axis>) -> Result<Cases> {
        check_keys(&columns)?;
        let len = columns.first().map_or(0, |a| a.values.len());
        if let Some(bad) = columns.iter().find(|a| a.values.len() != len) {
            return Err(Error::BufferLength {
                name: bad.key.name(),
                expected: len,
                got: bad.values.len(),
            });
        }
        if len == 0 || len > MAX_CASES {
            return Err(Error::InvalidInput {
                name: "cases",
                value: len as f64,
                reason: "a case table needs 1 to 1e9 rows",
            });
        }
        Ok(Cases {
            axes: columns,
            product: false,
            len,
        })
    }

    /// Number of cases.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the cases are a Cartesian product of axes ([`Cases::grid`]), not a table.
    pub fn is_grid(&self) -> bool {
        self.product
    }

    /// Always false: there is at least one case.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The axes (or the table's columns).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Index of axis `axis`'s value in case `case`.
    pub fn value_index(&self, axis: usize, case: usize) -> usize {
        if !self.product {
            return case;
        }
        let stride: usize = self.axes[axis + 1..]
            .iter()
            .map(|a| a.values.len())
            .product();
        (case / stride) % self.axes[axis].values.len()
    }

    /// Case `i` (< [`Cases::len`]) on `base`: the base's tire, or the axis' preset with the
    /// base's overrides, then the axes' parameters, load, slip or force, and speed.
    pub fn case(&self, i: usize, base: &Base) -> Result<SweepCase> {
        if i >= self.len {
            return Err(Error::InvalidInput {
                name: "case",
                value: i as f64,
                reason: "no such case",
            });
        }
        let mut c = SweepCase {
            params: base.params,
            fz_n: base.fz_n,
            slip: base.slip,
            fx_n: None,
            speed_kmh: base.speed_kmh,
        };
        // The tire first: a preset replaces the base, then the overrides and parameters.
        for (a, axis) in self.axes.iter().enumerate() {
            if let Values::Presets(p) = &axis.values {
                c.params = p[self.value_index(a, i)].params();
                for (k, v) in &base.sets {
                    c.params.set(k, *v)?;
                }
            }
        }
        for (a, axis) in self.axes.iter().enumerate() {
            let Values::Numbers(v) = &axis.values else {
                continue;
            };
            let x = v[self.value_index(a, i)];
            match axis.key {
                SweepKey::FzN => c.fz_n = x,
                SweepKey::Slip => c.slip = x,
                SweepKey::FxN => c.fx_n = Some(x),
                SweepKey::SpeedKmh => c.speed_kmh = x,
                SweepKey::Param(k) => c.params.set(k, x)?,
                SweepKey::Preset => {}
            }
        }
        Ok(c)
    }
}

fn check_keys(axes: &[Axis]) -> Result<()> {
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.key == a.key) {
            return Err(Error::DuplicateKey {
                name: "grid",
                key: a.key.name().to_string(),
            });
        }
        let preset = matches!(a.values, Values::Presets(_));
        if preset != (a.key == SweepKey::Preset) {
            return Err(Error::InvalidChoice {
                name: "grid",
                reason: "the preset key takes preset names, the other keys numbers",
            });
        }
    }
    let has = |k: SweepKey| axes.iter().any(|a| a.key == k);
    if has(SweepKey::Slip) && has(SweepKey::FxN) {
        return Err(Error::InvalidChoice {
            name: "grid",
            reason: "give slip or fx_n (the slip is then solved for), not both",
        });
    }
    Ok(())
}

/// What a sweep computes beyond the summary, and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// The contact load model.
    pub load: LoadModel,
    /// Highest mode number (default: the converged rule of each case's tire).
    pub modes: Option<usize>,
    /// Load steps (default: from the modes).
    pub load_steps: Option<usize>,
    /// Strain and sensor offset from the mid-surface \[m\] (default: the inner liner, −h/2).
    pub sensor_offset_m: Option<f64>,
    /// Sample one revolution of this sensor (as `flexring signal`: mounted at −π, no
    /// gravity, no noise); its features come with it.
    pub signal: Option<SensorKind>,
    /// The contact-patch features ([`crate::sensor::extract_features`]) of a revolution of
    /// `signal`, or of the strain gauge when no signal is given.
    pub features: bool,
    /// Sample rate of the signal \[Hz\].
    pub sample_rate_hz: f64,
    /// Points of the w/v/strain curves on `[−π, π)` (0: none).
    pub curves_points: usize,
}

impl Default for SweepOptions {
    /// The default load model (unilateral), converged modes, the summary only; 10 kHz if a
    /// signal is asked.
    fn default() -> Self {
        SweepOptions {
            load: LoadModel::default(),
            modes: None,
            load_steps: None,
            sensor_offset_m: None,
            signal: None,
            features: false,
            sample_rate_hz: 10_000.0,
            curves_points: 0,
        }
    }
}

impl SweepOptions {
    /// The sensor sampled, if any: the signal's, or the strain gauge for the features.
    pub fn sampled(&self) -> Option<SensorKind> {
        self.signal.or(self.features.then_some(SensorKind::Strain))
    }
}

/// The outputs of one case.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SweepRow {
    /// Vertical load \[N\].
    pub fz_n: f64,
    /// Slip ratio \[-\] (solved for when the case gives `fx_n`).
    pub slip: f64,
    /// Rolling speed \[km/h\].
    pub speed_kmh: f64,
    /// Longitudinal force \[N\].
    pub fx_n: f64,
    /// Slip stiffness `∂Fx/∂s` at the case \[N\] (of the discrete brush, exact).
    pub cx_n: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Rim lowering \[m\].
    pub rim_lowering_m: f64,
    /// Patch half-angle \[rad\].
    pub patch_half_angle_rad: f64,
    /// Leading edge \[rad\].
    pub patch_lead_rad: f64,
    /// Trailing edge \[rad\].
    pub patch_trail_rad: f64,
    /// The tensile peak of the strain at the sensor offset \[-\] (a maximum of the modal
    /// series, found to about 1e-13 rad).
    pub strain_peak: f64,
    /// Its angle \[rad\].
    pub strain_peak_rad: f64,
    /// The compressive peak before the patch centre \[-\].
    pub strain_min_entry: f64,
    /// Its angle \[rad\].
    pub strain_min_entry_rad: f64,
    /// The compressive peak after the patch centre \[-\].
    pub strain_min_exit: f64,
    /// Its angle \[rad\].
    pub strain_min_exit_rad: f64,
    /// Highest mode number of the case's model.
    pub modes: usize,
    /// Load steps of its model.
    pub load_steps: usize,
    /// The features of the sampled revolution, when asked.
    pub features: Option<Features>,
}

/// The names of [`SweepRow::values`], in order.
pub const ROW_COLUMNS: [&str; 18] = [
    "fz_n",
    "slip",
    "speed_kmh",
    "fx_n",
    "cx_n",
    "contact_length_m",
    "rim_lowering_m",
    "patch_half_angle_rad",
    "patch_lead_rad",
    "patch_trail_rad",
    "strain_peak",
    "strain_peak_rad",
    "strain_min_entry",
    "strain_min_entry_rad",
    "strain_min_exit",
    "strain_min_exit_rad",
    "modes",
    "load_steps",
];

/// The names of [`SweepRow::feature_values`], in order: `features_` and the key of
/// [`Features`].
pub const FEATURE_COLUMNS: [&str; 9] = [
    "features_entry_t_s",
    "features_exit_t_s",
    "features_entry_angle_rad",
    "features_exit_angle_rad",
    "features_contact_length_m",
    "features_peak_strain",
    "features_compressive_peak_entry",
    "features_compressive_peak_exit",
    "features_peak_to_peak_a_r_mps2",
];

impl SweepRow {
    /// The values of [`ROW_COLUMNS`] (counts as floats).
    pub fn values(&self) -> [f64; 18] {
        [
            self.fz_n,
            self.slip,
            self.speed_kmh,
            self.fx_n,
            self.cx_n,
            self.contact_length_m,
            self.rim_lowering_m,
            self.patch_half_angle_rad,
            self.patch_lead_rad,
            self.patch_trail_rad,
            self.strain_peak,
            self.strain_peak_rad,
            self.strain_min_entry,
            self.strain_min_entry_rad,
            self.strain_min_exit,
            self.strain_min_exit_rad,
            self.modes as f64,
            self.load_steps as f64,
        ]
    }

    /// The values of [`FEATURE_COLUMNS`] (`None` where the sensor has no such feature, or no
    /// features were asked).
    pub fn feature_values(&self) -> [Option<f64>; 9] {
        let Some(f) = self.features else {
            return [None; 9];
        };
        [
            Some(f.entry_t_s),
            Some(f.exit_t_s),
            Some(f.entry_angle_rad),
            Some(f.exit_angle_rad),
            Some(f.contact_length_m),
            f.peak_strain,
            f.compressive_peak_entry,
            f.compressive_peak_exit,
            f.peak_to_peak_a_r_mps2,
        ]
    }
}

/// Slots of models a worker keeps (one per number of modes and load steps).
const SLOTS: usize = 4;

/// A model and what goes with it, for one number of modes and load steps.
struct Slot {
    config: ModelConfig,
    model: Model,
    /// The discrete brush of a concentrated or force-target case (its own loads, so that
    /// the model's stay those of the solve).
    brush: Loads,
    plan: Option<Plan>,
    #[cfg(feature = "std")]
    grid: Option<crate::response::GridEvaluator>,
    hint: Option<PatchHint>,
    peaks: PeakGrid,
    used: u64,
}

/// A sensor plan and the radius, speed and offset it was made for.
struct Plan {
    radius: f64,
    speed_kmh: f64,
    y: f64,
    kind: SensorKind,
    sample_rate_hz: f64,
    plan: SensorPlan,
    t: Vec<f64>,
    /// The revolution around the first patch passage ([`SensorPlan::first_revolution`]).
    first: core::ops::Range<usize>,
}

/// Solves sweep cases: one per thread. See the [module docs](self).
pub struct SweepWorker {
    options: SweepOptions,
    slots: Vec<Slot>,
    clock: u64,
    current: Option<usize>,
    ch1: Vec<f64>,
    ch2: Vec<f64>,
    signal_len: usize,
    #[cfg(not(feature = "std"))]
    grid_phi: Vec<f64>,
    w: Vec<f64>,
    v: Vec<f64>,
    strain: Vec<f64>,
}

impl core::fmt::Debug for SweepWorker {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SweepWorker")
            .field("options", &self.options)
            .field("slots", &self.slots.len())
            .finish()
    }
}

impl SweepWorker {
    /// A worker for `options` (checked here).
    pub fn new(options: SweepOptions) -> Result<SweepWorker> {
        if options.sampled().is_some() {
            crate::rules::SAMPLE_RATE_HZ.check(options.sample_rate_hz)?;
        }
        if options.curves_points > 10_000_000 {
            return Err(Error::InvalidInput {
                name: "points",
                value: options.curves_points as f64,
                reason: "number of points must be between 1 and 10000000",
            });
        }
        if let Some(s) = options.load_steps {
            crate::contact::check_load_steps(s)?;
        }
        if options.load == LoadModel::Unilateral && options.load_steps.is_some() {
            return Err(Error::InvalidChoice {
                name: "load_steps",
                reason: "the unilateral contact has its own grid: give no load steps",
            });
        }
        let n = options.curves_points;
        Ok(SweepWorker {
            options,
            slots: Vec::new(),
            clock: 0,
            current: None,
            ch1: Vec::new(),
            ch2: Vec::new(),
            signal_len: 0,
            #[cfg(not(feature = "std"))]
            grid_phi: vec![0.0; n],
            w: vec![0.0; n],
            v: vec![0.0; n],
            strain: vec![0.0; n],
        })
    }

    /// The options.
    pub fn options(&self) -> &SweepOptions {
        &self.options
    }

    /// Drops the warm starts: the next case is solved cold.
    pub fn reset(&mut self) {
        for s in &mut self.slots {
            s.hint = None;
        }
    }

    /// The first channel of the last case's sampled revolution (empty when none was asked or
    /// the case failed).
    pub fn signal(&self) -> &[f64] {
        &self.ch1[..self.signal_len]
    }

    /// The accelerometer's tangential channel of the last case (empty for other sensors).
    pub fn signal_tangential(&self) -> &[f64] {
        if self.options.sampled() == Some(SensorKind::Accelerometer) {
            &self.ch2[..self.signal_len]
        } else {
            &[]
        }
    }

    /// The last case's w \[m\], v \[m\] and strain \[-\] on the uniform grid
    /// `φ_j = −π + 2πj/N`, N = `curves_points` (as `flexring simulate --points N`).
    pub fn curves(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.w, &self.v, &self.strain)
    }

    /// Runs case `index` of a sweep: the warm start is dropped when `index` is a multiple of
    /// [`WARM_BLOCK`], then [`SweepWorker::run`].
    pub fn run_indexed(&mut self, index: usize, case: &SweepCase) -> Result<SweepRow> {
        if index.is_multiple_of(WARM_BLOCK) {
            self.reset();
        }
        self.run(case)
    }

    /// Solves one case. An error leaves the worker ready for the next case.
    pub fn run(&mut self, case: &SweepCase) -> Result<SweepRow> {
        self.signal_len = 0;
        let r = self.solve(case);
        if r.is_err() {
            self.signal_len = 0;
            if let Some(s) = self.current.and_then(|i| self.slots.get_mut(i)) {
                s.hint = None;
            }
        }
        r
    }

    fn slot(&mut self, config: ModelConfig, params: &Params) -> Result<usize> {
        self.clock += 1;
        let key = |c: &ModelConfig| (c.modes, c.load_steps);
        let i = match self
            .slots
            .iter()
            .position(|s| key(&s.config) == key(&config))
        {
            Some(i) => i,
            None => {
                let model = Model::new(params, config)?;
                let slot = Slot {
                    config,
                    brush: Loads::new(config.load_steps)?,
                    model,
                    plan: None,
                    #[cfg(feature = "std")]
                    grid: None,
                    hint: None,
                    peaks: PeakGrid::new(config.modes)?,
                    used: 0,
                };
                if self.slots.len() < SLOTS {
                    self.slots.push(slot);
                    self.slots.len() - 1
                } else {
                    let (oldest, _) = self
                        .slots
                        .iter()
                        .enumerate()
                        .min_by_key(|(_, s)| s.used)
                        .unwrap_or((0, &self.slots[0]));
                    self.slots[oldest] = slot;
                    oldest
                }
            }
        };
        let s = &mut self.slots[i];
        s.used = self.clock;
        let m = &s.model;
        if m.params() != params || m.config().speed_kmh != config.speed_kmh {
            s.model.set_params_at(params, config.speed_kmh)?;
            s.config.speed_kmh = config.speed_kmh;
            s.hint = None;
        }
        Ok(i)
    }

    fn solve(&mut self, case: &SweepCase) -> Result<SweepRow> {
        let o = self.options;
        let params = case.params;
        params.validate()?;
        crate::rules::SPEED_KMH.check(case.speed_kmh)?;
        crate::rules::FZ_N.check(case.fz_n)?;
        match case.fx_n {
            Some(fx) => {
                crate::rules::FX_N.check(fx)?;
            }
            None => {
                crate::rules::SLIP.check(case.slip)?;
            }
        }
        let y = params.check_sensor_offset(
            o.sensor_offset_m
                .unwrap_or_else(|| params.inner_liner_offset()),
        )?;
        let config = ModelConfig::converged_with(&params, case.speed_kmh, o.modes, o.load_steps);
        let i = self.slot(config, &params)?;
        self.current = Some(i);
        let slot = &mut self.slots[i];
        let steps = slot.config.load_steps;
        let mut load_case = LoadCase {
            fz_n: case.fz_n,
            slip: case.slip,
            load: o.load,
            patch: PatchSpec::Geometric,
        };
        if let Some(target) = case.fx_n {
            // The patch first (it does not depend on slip), then the slip of the brush force.
            // The normal load at no slip, then the brush on it (for a concentrated force,
            // the distributed load of the same patch, whose brush force it lumps).
            let normal = LoadCase {
                slip: 0.0,
                load: if o.load == LoadModel::Concentrated {
                    LoadModel::Distributed
                } else {
                    o.load
                },
                ..load_case
            };
            let g = slot.model.solve_near(&normal, slot.hint)?;
            if o.load != LoadModel::Unilateral {
                slot.hint = Some(PatchHint {
                    fz_n: case.fz_n,
                    phi_r: g.patch_half_angle_rad,
                });
            }
            let (model, brush) = (&slot.model, &mut slot.brush);
            load_case.slip = crate::brush::slip_for_force(
                &mut |s| {
                    model.fill_brush(brush, s)?;
                    Ok(brush.brush_force(params.radius))
                },
                target,
            )?;
        }
        let hint = if o.load == LoadModel::Unilateral {
            None
        } else {
            slot.hint
        };
        let summary = slot.model.solve_near(&load_case, hint)?;
        if o.load != LoadModel::Unilateral {
            slot.hint = Some(PatchHint {
                fz_n: case.fz_n,
                phi_r: summary.patch_half_angle_rad,
            });
        }
        let cx = match o.load {
            LoadModel::Concentrated => {
                slot.brush.fill_distributed(
                    &params,
                    case.fz_n,
                    load_case.slip,
                    summary.patch_half_angle_rad,
                    steps,
                )?;
                slot.brush
                    .brush_slip_stiffness(&params, load_case.slip, summary.patch_lead_rad)
            }
            _ => slot.model.loads().brush_slip_stiffness(
                &params,
                load_case.slip,
                summary.patch_lead_rad,
            ),
        };
        let peaks = strain_peaks(
            slot.model.response(),
            y,
            summary.patch_lead_rad,
            summary.patch_trail_rad,
            &mut slot.peaks,
        )?;
        let mut row = SweepRow {
            fz_n: summary.fz_n,
            slip: summary.slip,
            speed_kmh: summary.speed_kmh,
            fx_n: summary.fx_n,
            cx_n: cx,
            contact_length_m: summary.contact_length_m,
            rim_lowering_m: summary.rim_lowering_m,
            patch_half_angle_rad: summary.patch_half_angle_rad,
            patch_lead_rad: summary.patch_lead_rad,
            patch_trail_rad: summary.patch_trail_rad,
            strain_peak: peaks[0].1,
            strain_peak_rad: peaks[0].0,
            strain_min_entry: peaks[1].1,
            strain_min_entry_rad: peaks[1].0,
            strain_min_exit: peaks[2].1,
            strain_min_exit_rad: peaks[2].0,
            modes: summary.modes,
            load_steps: summary.load_steps,
            features: None,
        };
        if let Some(kind) = o.sampled() {
            let fresh = slot.plan.as_ref().is_none_or(|p| {
                p.radius != params.radius
                    || p.speed_kmh != case.speed_kmh
                    || p.y != y
                    || p.kind != kind
                    || p.sample_rate_hz != o.sample_rate_hz
            });
            if fresh {
                crate::rules::ROLLING_SPEED_KMH.check(case.speed_kmh)?;
                let sampling = Sampling {
                    sensor_offset_m: y,
                    ..Sampling::new(&params, o.sample_rate_hz)
                };
                let plan =
                    SensorPlan::new(&params, case.speed_kmh, slot.config.modes, kind, &sampling)?;
                let t = (0..plan.len()).map(|j| plan.time(j)).collect();
                let first = plan.first_revolution();
                slot.plan = Some(Plan {
                    first,
                    radius: params.radius,
                    speed_kmh: case.speed_kmh,
                    y,
                    kind,
                    sample_rate_hz: o.sample_rate_hz,
                    plan,
                    t,
                });
            }
            let Some(p) = slot.plan.as_mut() else {
                unreachable!("made above")
            };
            let n = p.plan.len();
            if self.ch1.len() < n {
                self.ch1.resize(n, 0.0);
            }
            let n2 = if kind == SensorKind::Accelerometer {
                n
            } else {
                0
            };
            if self.ch2.len() < n2 {
                self.ch2.resize(n2, 0.0);
            }
            p.plan
                .check_patch_resolution(summary.patch_half_angle_rad)?;
            p.plan.sample(
                slot.model.response(),
                &mut self.ch1[..n],
                &mut self.ch2[..n2],
            )?;
            if o.features {
                let (lo, hi) = (p.first.start, p.first.end);
                row.features = Some(sensor::extract_features(
                    kind,
                    &p.t[lo..hi],
                    &self.ch1[lo..hi],
                    p.plan.omega(),
                    params.radius,
                    p.plan.angle(lo),
                )?);
            }
            if o.signal.is_some() {
                self.signal_len = n;
            }
        }
        if o.curves_points > 0 {
            let response = slot.model.response();
            #[cfg(feature = "std")]
            {
                if slot.grid.is_none() {
                    slot.grid = Some(crate::response::GridEvaluator::new(o.curves_points)?);
                }
                if let Some(g) = slot.grid.as_mut() {
                    g.evaluate(response, y, &mut self.w, &mut self.v, &mut self.strain)?;
                }
            }
            #[cfg(not(feature = "std"))]
            {
                crate::response::uniform_grid(o.curves_points, &mut self.grid_phi)?;
                response.evaluate(
                    &self.grid_phi,
                    y,
                    &mut self.w,
                    &mut self.v,
                    &mut self.strain,
                )?;
            }
        }
        let finite = row.values().iter().all(|v| v.is_finite())
            && row.feature_values().iter().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(Error::InvalidInput {
                name: "case",
                value: f64::NAN,
                reason: "the case gave a non-finite result: out of the model's range",
            });
        }
        Ok(row)
    }
}

/// The strain `ε = k Σ (n³−n) Q_n`, its slope `∂ε/∂φ = k Σ n(n³−n) P_n` and curvature
/// `∂²ε/∂φ² = −k Σ n²(n³−n) Q_n` at three angles in one pass over the modes (k = y/R²;
/// `P_n = a_n cos nφ + b_n sin nφ`, `Q_n = a_n sin nφ − b_n cos nφ`, eq. 16 of
/// [`crate::response::ModalResponse`]), cos nφ and sin nφ by rotation.
fn strain_series(a: &[f64], b: &[f64], k: f64, phi: &[f64; 3]) -> [[f64; 3]; 3] {
    // Four lanes (the last a copy) so that the loop vectorises.
    let mut acc = [[0.0; 4]; 3];
    let (mut cp, mut sp) = ([0.0; 4], [0.0; 4]);
    for l in 0..4 {
        cp[l] = crate::math::cos(phi[l.min(2)]);
        sp[l] = crate::math::sin(phi[l.min(2)]);
    }
    let (mut c, mut s) = ([1.0; 4], [0.0; 4]);
    for (n, (an, bn)) in a.iter().zip(b).enumerate() {
        let nf = n as f64;
        let e = nf * nf * nf - nf;
        let (w0, w1, w2) = (e, nf * e, -nf * nf * e);
        for l in 0..4 {
            let p = an * c[l] + bn * s[l];
            let q = an * s[l] - bn * c[l];
            acc[0][l] += w0 * q;
            acc[1][l] += w1 * p;
            acc[2][l] += w2 * q;
            let cn = c[l] * cp[l] - s[l] * sp[l];
            s[l] = s[l] * cp[l] + c[l] * sp[l];
            c[l] = cn;
        }
    }
    acc.map(|row| [k * row[0], k * row[1], k * row[2]])
}

/// The strain on a uniform grid of the whole ring, fine enough for the peak search: N the
/// power of two ≥ 4 (modes + 1), a quarter of the shortest modal wavelength.
struct PeakGrid {
    n: usize,
    strain: Vec<f64>,
    #[cfg(feature = "std")]
    eval: crate::response::GridEvaluator,
    #[cfg(not(feature = "std"))]
    phi: Vec<f64>,
}

impl PeakGrid {
    fn new(modes: usize) -> Result<PeakGrid> {
        let n = (4 * (modes + 1)).next_power_of_two();
        Ok(PeakGrid {
            n,
            strain: vec![0.0; n],
            #[cfg(feature = "std")]
            eval: crate::response::GridEvaluator::new(n)?,
            #[cfg(not(feature = "std"))]
            phi: vec![0.0; n],
        })
    }
}

/// The tensile peak and the compressive peaks before and after the patch centre of the
/// strain at offset `y`, as `(angle, value)`: the extremes of the strain on the
/// [`PeakGrid`] from one patch width before the leading edge to one after the trailing
/// edge, each refined by Newton's method on `∂ε/∂φ = 0` ([`strain_series`]) from the
/// parabola through the grid point and its neighbours, within one grid step either side
/// (to about 1e-13 rad; the grid point when the refined one is no better).
/// Allocation-free.
fn strain_peaks(
    r: &crate::response::ModalResponse,
    y: f64,
    lead: f64,
    trail: f64,
    grid: &mut PeakGrid,
) -> Result<[(f64, f64); 3]> {
    use core::f64::consts::PI;
    let k = y / (r.radius() * r.radius());
    let n = grid.n;
    let h = 2.0 * PI / n as f64;
    let width = trail - lead;
    let (from, to) = ((lead - width).max(-PI), (trail + width).min(PI - h));
    let j_lo = libm::ceil((from + PI) / h) as usize;
    let j_hi = (libm::floor((to + PI) / h) as usize).min(n - 1);
    let angle = |j: usize| -PI + h * j as f64;
    #[cfg(feature = "std")]
    grid.eval.evaluate_strain(r, y, &mut grid.strain)?;
    #[cfg(not(feature = "std"))]
    {
        for j in j_lo..=j_hi {
            grid.phi[j] = angle(j);
        }
        let e3 = |n: usize| {
            let nf = n as f64;
            nf * nf * nf - nf
        };
        r.evaluate_series(
            &grid.phi[j_lo..=j_hi],
            |n| (0.0, k * e3(n)),
            0.0,
            &mut grid.strain[j_lo..=j_hi],
        )?;
    }
    let e = &grid.strain;
    let centre = 0.5 * (lead + trail);
    let pick = |sign: f64, lo: f64, hi: f64| -> Option<usize> {
        let mut best: Option<usize> = None;
        for j in j_lo..=j_hi {
            let phi = angle(j);
            if phi >= lo && phi <= hi && best.is_none_or(|b| sign * e[j] > sign * e[b]) {
                best = Some(j);
            }
        }
        best
    };
    let mut x = [0.0; 3];
    let mut v0 = [0.0; 3];
    let mut start = [0.0; 3];
    let signs = [1.0, -1.0, -1.0];
    for (i, (sign, lo, hi)) in [(1.0, from, to), (-1.0, from, centre), (-1.0, centre, to)]
        .into_iter()
        .enumerate()
    {
        let Some(j) = pick(sign, lo, hi) else {
            return Err(Error::InvalidChoice {
                name: "strain peaks",
                reason: "the patch is narrower than the peak grid's step",
            });
        };
        x[i] = angle(j);
        v0[i] = e[j];
        // Newton starts from the vertex of the parabola through the grid point and its
        // neighbours (the grid covers the whole ring: indices wrap).
        let (jm, jp) = ((j + n - 1) % n, (j + 1) % n);
        start[i] = x[i] + h * crate::math::parabolic_vertex(e[jm], e[j], e[jp]);
    }
    // Newton's method on the slope, the three peaks at once, each kept within one grid step
    // of its grid point.
    let x0 = x;
    let mut x = start;
    let (a, b) = r.coefficients();
    let mut at = x0;
    let mut v = v0;
    for _ in 0..8 {
        let [e, d1, d2] = strain_series(a, b, k, &x);
        let mut step = [0.0; 3];
        for i in 0..3 {
            if d2[i] != 0.0 && signs[i] * d2[i] < 0.0 {
                step[i] = (x[i] - d1[i] / d2[i]).clamp(x0[i] - h, x0[i] + h) - x[i];
            }
        }
        let largest = step.iter().fold(0.0f64, |m, s| m.max(s.abs()));
        if largest < 1e-8 {
            // After a step d, Newton's error is about (third / second derivative) d^2 / 2,
            // below 1e-13 rad here: take the step, and the value at it from the Taylor
            // series e + e' d + e'' d^2 / 2 (exact to O(d^3)).
            for i in 0..3 {
                let d = step[i];
                at[i] = x[i] + d;
                v[i] = e[i] + d1[i] * d + 0.5 * d2[i] * d * d;
            }
            break;
        }
        (at, v) = (x, e);
        for i in 0..3 {
            x[i] += step[i];
        }
    }
    let mut peaks = [(0.0, 0.0); 3];
    for i in 0..3 {
        // The refined point, unless it is no better than the grid's.
        peaks[i] = if signs[i] * v[i] >= signs[i] * v0[i] {
            (at[i], v[i])
        } else {
            (x0[i], v0[i])
        };
    }
    Ok(peaks)
}
