//! The one table of the rules every numeric input of the model, the sensors and the
//! estimators is checked against, whichever interface it comes from (Rust, the CLI, Python,
//! C: they all reach these checks), each a typed constant (`rules::SAMPLE_RATE_HZ.check(x)`,
//! so a misspelt rule does not compile). A value outside its rule is an
//! [`Error::InvalidInput`] naming the input (its JSON key), the value and the rule.
//!
//! Parameters ([`crate::Params`]) have their own table, [`crate::params::KEYS`] with
//! [`crate::Params::validate`].

use crate::{Error, Result};

/// A rule: the input's key, its bounds, whether each bound is allowed, and the reason a
/// value outside is refused. Non-finite values are always refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    /// What the rule is for (one key may have several rules, e.g. a rolling speed where a
    /// sensor needs it to be positive).
    pub id: &'static str,
    /// The input's key (the JSON key, CLI flag and Python keyword).
    pub name: &'static str,
    /// Lower bound.
    pub min: f64,
    /// Whether the lower bound itself is allowed.
    pub min_allowed: bool,
    /// Upper bound.
    pub max: f64,
    /// Whether the upper bound itself is allowed.
    pub max_allowed: bool,
    /// Why a value outside is refused.
    pub reason: &'static str,
}

const fn rule(
    id: &'static str,
    name: &'static str,
    (min, min_allowed): (f64, bool),
    (max, max_allowed): (f64, bool),
    reason: &'static str,
) -> Rule {
    Rule {
        id,
        name,
        min,
        min_allowed,
        max,
        max_allowed,
        reason,
    }
}

/// `fz_n`: vertical load must be finite, positive and at most 1e7 N.
pub const FZ_N: Rule = rule(
    "fz_n",
    "fz_n",
    (0.0, false),
    (1e7, true),
    "vertical load must be finite, positive and at most 1e7 N",
);

/// `slip`: slip ratio must be finite and within [-1, 1].
pub const SLIP: Rule = rule(
    "slip",
    "slip",
    (-1.0, true),
    (1.0, true),
    "slip ratio must be finite and within [-1, 1]",
);

/// `speed_kmh`: rolling speed must be finite, not negative and at most 1000 km/h.
pub const SPEED_KMH: Rule = rule(
    "speed_kmh",
    "speed_kmh",
    (0.0, true),
    (1000.0, true),
    "rolling speed must be finite, not negative and at most 1000 km/h",
);

/// `speed_kmh`: a sensor signal needs a positive rolling speed, at most 1000 km/h.
pub const ROLLING_SPEED_KMH: Rule = rule(
    "rolling_speed_kmh",
    "speed_kmh",
    (0.0, false),
    (1000.0, true),
    "a sensor signal needs a positive rolling speed, at most 1000 km/h",
);

/// `sample_rate_hz`: sample rate must be finite, positive and at most 1e9 Hz.
pub const SAMPLE_RATE_HZ: Rule = rule(
    "sample_rate_hz",
    "sample_rate_hz",
    (0.0, false),
    (1e9, true),
    "sample rate must be finite, positive and at most 1e9 Hz",
);

/// `revolutions`: number of revolutions must be positive and at most 10000.
pub const REVOLUTIONS: Rule = rule(
    "revolutions",
    "revolutions",
    (0.0, false),
    (1e4, true),
    "number of revolutions must be positive and at most 10000",
);

/// `mount_angle_rad`: mount angle must be finite (and within ±1e6 rad).
pub const MOUNT_ANGLE_RAD: Rule = rule(
    "mount_angle_rad",
    "mount_angle_rad",
    (-1e6, true),
    (1e6, true),
    "mount angle must be finite (and within ±1e6 rad)",
);

/// `min_speed_kmh`: the lowest speed must be finite, positive and at most 1000 km/h.
pub const MIN_SPEED_KMH: Rule = rule(
    "min_speed_kmh",
    "min_speed_kmh",
    (0.0, false),
    (1000.0, true),
    "the lowest speed must be finite, positive and at most 1000 km/h",
);

/// `fx_n`: longitudinal force must be finite and within ±1e7 N.
pub const FX_N: Rule = rule(
    "fx_n",
    "fx_n",
    (-1e7, true),
    (1e7, true),
    "longitudinal force must be finite and within ±1e7 N",
);

/// `max_acceleration_mps2`: the largest acceleration must be finite, positive and at most 1000 m/s^2.
pub const MAX_ACCELERATION_MPS2: Rule = rule(
    "max_acceleration_mps2",
    "max_acceleration_mps2",
    (0.0, false),
    (1e3, true),
    "the largest acceleration must be finite, positive and at most 1000 m/s^2",
);

/// `threads`: the number of threads must be from 1 to 1024.
pub const THREADS: Rule = rule(
    "threads",
    "threads",
    (1.0, true),
    (1024.0, true),
    "the number of threads must be from 1 to 1024",
);

/// `patch_half_angle_rad`: a given patch half-angle must be from 1e-6 rad (a shorter patch
/// concentrates the load beyond what floating point holds) to below pi/2.
pub const PATCH_HALF_ANGLE_RAD: Rule = rule(
    "patch_half_angle_rad",
    "patch_half_angle_rad",
    (1e-6, true),
    (core::f64::consts::FRAC_PI_2, false),
    "patch half-angle must be finite, at least 1e-6 rad and below pi/2",
);

/// `slip_angle_rad`: the slip angle (ISO 8855) must be finite and within [-1.5, 1.5] rad
/// (86°): the lateral brush takes its tangent, which near π/2 (1.6e16 at the last double
/// below it) swamps every other term of the bristles' deflection; a rolling tire's patch
/// slides whole long before (Fy at the friction limit from some 0.3 rad).
pub const SLIP_ANGLE_RAD: Rule = rule(
    "slip_angle_rad",
    "slip_angle_rad",
    (-1.5, true),
    (1.5, true),
    "slip angle must be finite and within [-1.5, 1.5] rad (86 degrees)",
);

/// Every rule (the table `flexring.limits()` in Python lists).
pub const RULES: [Rule; 13] = [
    FZ_N,
    SLIP,
    SPEED_KMH,
    ROLLING_SPEED_KMH,
    SAMPLE_RATE_HZ,
    REVOLUTIONS,
    MOUNT_ANGLE_RAD,
    MIN_SPEED_KMH,
    FX_N,
    MAX_ACCELERATION_MPS2,
    THREADS,
    PATCH_HALF_ANGLE_RAD,
    SLIP_ANGLE_RAD,
];

/// The rule `id`, for tables that name their rules (a sweep column's, a record's).
pub fn by_id(id: &str) -> Option<&'static Rule> {
    RULES.iter().find(|r| r.id == id)
}

impl Rule {
    /// Whether `value` obeys the rule.
    pub fn allows(&self, value: f64) -> bool {
        value.is_finite()
            && (value > self.min || (self.min_allowed && value == self.min))
            && (value < self.max || (self.max_allowed && value == self.max))
    }

    /// `value` if the rule allows it, else the error naming it.
    pub fn check(&self, value: f64) -> Result<f64> {
        if self.allows(value) {
            Ok(value)
        } else {
            Err(Error::InvalidInput {
                name: self.name,
                value,
                reason: self.reason,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rule_refuses_non_finite_values_and_its_bounds_as_stated() {
        for r in RULES {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert!(r.check(bad).is_err(), "{}", r.id);
            }
            assert_eq!(r.allows(r.min), r.min_allowed, "{}", r.id);
            assert_eq!(r.allows(r.max), r.max_allowed, "{}", r.id);
            let mid = 0.5 * (r.min + r.max);
            assert!(r.allows(mid), "{}", r.id);
            assert!(!r.allows(r.max * 2.0 + 1.0), "{}", r.id);
            assert_eq!(by_id(r.id), Some(&r));
        }
        assert!(by_id("no such").is_none());
    }
}
