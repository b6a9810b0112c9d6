//! The cases of a sweep: its keys, axes (`KEY=SPEC`), the base they vary, the Cartesian
//! product or a case table's rows.

use crate::{Result, SweepError};
use flexring::{Error, Params, Preset};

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
    /// Slip angle \[rad\] (ISO 8855): the lateral brush runs and its columns are added.
    SlipAngleRad,
    /// A tire parameter ([`flexring::params::KEYS`]).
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
            "slip_angle_rad" => SweepKey::SlipAngleRad,
            other => match flexring::params::KEYS.iter().find(|k| **k == other) {
                Some(k) => SweepKey::Param(k),
                None => {
                    return Err(Error::UnknownKey {
                        key: other.to_string(),
                        known: &SWEEP_KEYS,
                    }
                    .into());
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
            SweepKey::SlipAngleRad => "slip_angle_rad",
            SweepKey::Param(k) => k,
        }
    }
}

/// The keys of a sweep axis that are not tire parameters.
pub(super) const CASE_KEYS: [&str; 6] = [
    "fz_n",
    "slip",
    "fx_n",
    "speed_kmh",
    "preset",
    "slip_angle_rad",
];

/// Every key a sweep axis may have: the case keys, then every tire parameter
/// ([`flexring::params::KEYS`], the one list of them).
pub const SWEEP_KEYS: [&str; CASE_KEYS.len() + flexring::params::KEY_COUNT] = {
    let mut out = [""; CASE_KEYS.len() + flexring::params::KEY_COUNT];
    let mut i = 0;
    while i < out.len() {
        out[i] = if i < CASE_KEYS.len() {
            CASE_KEYS[i]
        } else {
            flexring::params::KEYS[i - CASE_KEYS.len()]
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

pub(crate) fn spec_error(key: &str, spec: &str, reason: &'static str) -> SweepError {
    SweepError::Spec {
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
pub(crate) fn linspace(start: f64, stop: f64, count: usize) -> Vec<f64> {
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
    /// Slip angle \[rad\], when the sweep has that axis (the lateral brush runs).
    pub slip_angle_rad: Option<f64>,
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
            }
            .into());
        }
        if len == 0 || len > MAX_CASES {
            return Err(Error::InvalidInput {
                name: "cases",
                value: len as f64,
                reason: "a case table needs 1 to 1e9 rows",
            }
            .into());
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
            }
            .into());
        }
        let mut c = SweepCase {
            params: base.params,
            fz_n: base.fz_n,
            slip: base.slip,
            fx_n: None,
            speed_kmh: base.speed_kmh,
            slip_angle_rad: None,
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
                SweepKey::SlipAngleRad => c.slip_angle_rad = Some(x),
                SweepKey::Param(k) => c.params.set(k, x)?,
                SweepKey::Preset => {}
            }
        }
        Ok(c)
    }
}

pub(crate) fn check_keys(axes: &[Axis]) -> Result<()> {
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.key == a.key) {
            return Err(Error::DuplicateKey {
                name: "grid",
                key: a.key.name().to_string(),
            }
            .into());
        }
        let preset = matches!(a.values, Values::Presets(_));
        if preset != (a.key == SweepKey::Preset) {
            return Err(Error::InvalidChoice {
                name: "grid",
                reason: "the preset key takes preset names, the other keys numbers",
            }
            .into());
        }
    }
    let has = |k: SweepKey| axes.iter().any(|a| a.key == k);
    if has(SweepKey::Slip) && has(SweepKey::FxN) {
        return Err(Error::InvalidChoice {
            name: "grid",
            reason: "give slip or fx_n (the slip is then solved for), not both",
        }
        .into());
    }
    Ok(())
}
