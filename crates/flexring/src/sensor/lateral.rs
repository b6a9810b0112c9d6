//! The lateral channels of the inner-liner sensors (issue #27): what a strain gauge off the
//! centreline, a pair of gauges and an accelerometer's lateral axis read under a slip angle.
//!
//! From the out-of-plane ring's `u(φ)`, `θ(φ)` ([`crate::ring::lateral`], eq. L1), steady in
//! the fixed frame, read by a sensor passing at `φ_s(t) = φ_mount + Ω t`:
//!
//! ```text
//! κ        = u_ss − θ/R = (∂²u/∂φ²)/R² − θ/R                    [1/m]   eq. (L1)
//! ε_lat    = −y_lat κ                                           [-]     (L8)
//! ε(+y_lat) − ε(−y_lat) = −2 y_lat κ                             [-]     (L9)
//! a_y      = Ω² ∂²(u − y θ)/∂φ²                                 [m/s²]  (L10)
//! ```
//!
//! - `y_lat` \[m\]: the gauge's offset across the width from the centreline, positive to the
//!   left (ISO y); (L8) is the circumferential strain of out-of-plane bending there, added to
//!   the in-plane strain of eq. (2); (L9) is a left-minus-right pair of gauges at ±y_lat, in
//!   which the in-plane strain cancels.
//! - `y` \[m\]: the sensor's radial offset (−h/2 at the inner liner); the twist θ moves the
//!   point at `y e_r` by `−θ y` along `e_y`, so the liner moves by `u + θ h/2`.
//! - `Ω = V/R` \[rad/s\]; the material moves at Ω through the steady field, so the
//!   acceleration is `Ω² ∂²/∂φ²` of the point's lateral displacement (first order; the axle
//!   is horizontal, so gravity has no lateral part).

use crate::lateral::LateralContact;
use crate::{Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// The record columns of the lateral channels and the sensor each belongs to: a gauge
/// pair's `strain_diff` (L9) and the accelerometer's lateral axis `a_y_mps2` (L10).
pub const LATERAL_COLUMNS: [(&str, crate::sensor::SensorKind); 2] = [
    ("strain_diff", crate::sensor::SensorKind::Strain),
    ("a_y_mps2", crate::sensor::SensorKind::Accelerometer),
];

/// The lateral channel a record holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralChannel {
    /// `strain_diff`: left minus right gauges at ±`y_lat` \[m\] (ISO y) from the centreline.
    StrainDiff {
        /// The gauges' lateral offset \[m\], > 0.
        y_lat: f64,
    },
    /// `a_y_mps2`: the accelerometer's lateral axis at the radial offset `y` \[m\].
    AccelY {
        /// The sensor's radial offset from the mid-surface, outward \[m\] (−h/2: the liner).
        y: f64,
    },
}

impl LateralChannel {
    /// The lateral channel beside a `sensor`'s signal on the tire `params`, the one rule of it
    /// (`flexring estimate` and Python's `StreamEstimator(lateral=...)`): beside a strain, a
    /// gauge pair's `strain_diff` at ±`sensor_offset_lat_m` \[m\] (given, > 0, on the belt);
    /// beside an acceleration, `a_y_mps2` on the inner liner (no lateral offset); a laser has
    /// none.
    pub fn beside(
        sensor: crate::sensor::SensorKind,
        params: &Params,
        sensor_offset_lat_m: Option<f64>,
    ) -> Result<LateralChannel> {
        use crate::sensor::SensorKind;
        match (sensor, sensor_offset_lat_m) {
            (SensorKind::Strain, None) => Err(crate::Error::InvalidChoice {
                name: "sensor_offset_lat_m",
                reason: "a gauge pair's difference (strain_diff) needs its gauges' lateral \
                         offset",
            }),
            (SensorKind::Strain, Some(y_lat)) => {
                let y_lat = check_pair_offset(params, y_lat)?;
                if y_lat == 0.0 {
                    return Err(crate::Error::InvalidInput {
                        name: "sensor_offset_lat_m",
                        value: y_lat,
                        reason: "a gauge pair's offset must be positive (its gauges at \
                                 +-offset)",
                    });
                }
                Ok(LateralChannel::StrainDiff { y_lat })
            }
            (SensorKind::Accelerometer, None) => Ok(LateralChannel::AccelY {
                y: params.inner_liner_offset(),
            }),
            (SensorKind::Accelerometer, Some(_)) => Err(crate::Error::InvalidChoice {
                name: "sensor_offset_lat_m",
                reason: "a lateral offset is a gauge pair's, for strain_diff; an \
                         accelerometer's lateral channel is a_y_mps2",
            }),
            (SensorKind::Laser, _) => Err(crate::Error::InvalidChoice {
                name: "sensor",
                reason: "a rim laser has no lateral channel (strain_diff beside a strain, \
                         a_y_mps2 beside an acceleration)",
            }),
        }
    }
}

/// A strain gauge pair's lateral offset `y_lat` \[m\] checked, the one rule of it (`signal
/// --sensor-offset-lat-m`, the sensor FMU's `sensor_offset_lat_m`, the estimator's
/// [`LateralChannel::beside`]): finite and `0 ≤ y_lat ≤ b/2`, the
/// left gauge at +y_lat and the right at −y_lat (0: no pair, no `strain_diff`).
pub fn check_pair_offset(params: &Params, y_lat: f64) -> Result<f64> {
    let y_lat = params.check_sensor_offset_lat(y_lat)?;
    if y_lat < 0.0 {
        return Err(crate::Error::InvalidInput {
            name: "sensor_offset_lat_m",
            value: y_lat,
            reason: "a gauge pair's offset is positive: its left gauge at +offset, its right at \
                     -offset (strain_diff is left minus right)",
        });
    }
    Ok(y_lat)
}

/// The lateral readings at a sensor's angles.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralReadings {
    /// The strain of out-of-plane bending at the gauge's lateral offset, (L8) \[-\].
    pub strain_lat: Vec<f64>,
    /// Left minus right gauges at ±y_lat, (L9) \[-\] (the record column `strain_diff`).
    pub strain_diff: Vec<f64>,
    /// The lateral acceleration of the sensor point, (L10) \[m/s²\] (`a_y_mps2`).
    pub a_y_mps2: Vec<f64>,
}

/// The lateral readings at the fixed-frame angles `phi` \[rad\] of the solved brush `brush`
/// on the tire `params`, rolling at `speed_kmh`, for a sensor at radial offset `y` \[m\] and
/// lateral offset `y_lat` \[m\] (checked: `|y_lat| ≤ b/2`). Allocates the readings.
pub fn lateral_readings(
    brush: &mut LateralContact,
    params: &Params,
    speed_kmh: f64,
    y: f64,
    y_lat: f64,
    phi: &[f64],
) -> Result<LateralReadings> {
    let y = params.check_sensor_offset(y)?;
    let y_lat = params.check_sensor_offset_lat(y_lat)?;
    crate::rules::SPEED_KMH.check(speed_kmh)?;
    let n = phi.len();
    let (mut u, mut t, mut u2, mut t2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    brush.respond_with_second(phi, (&mut u, &mut t), (&mut u2, &mut t2))?;
    let r = params.radius;
    let omega = crate::kmh_to_mps(speed_kmh) / r;
    let mut out = LateralReadings {
        strain_lat: vec![0.0; n],
        strain_diff: vec![0.0; n],
        a_y_mps2: vec![0.0; n],
    };
    for j in 0..n {
        let v = reading(u2[j], t[j], t2[j], r, omega, y, y_lat);
        out.strain_lat[j] = v.strain_lat;
        out.strain_diff[j] = v.strain_diff;
        out.a_y_mps2[j] = v.a_y_mps2;
    }
    Ok(out)
}

/// The lateral readings at one angle (all 0: no lateral load).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LateralReading {
    /// (L8) \[-\].
    pub strain_lat: f64,
    /// (L9) \[-\] (`strain_diff`).
    pub strain_diff: f64,
    /// (L10) \[m/s²\] (`a_y_mps2`).
    pub a_y_mps2: f64,
}

/// Equations (L8)-(L10) at one angle, from `u'' = ∂²u/∂φ²` \[m/rad²\], `θ` \[rad\] and
/// `θ'' = ∂²θ/∂φ²` \[1/rad²\] on a ring of radius `r` \[m\] rolling at `omega` \[rad/s\], for a
/// sensor at radial offset `y` \[m\] and lateral offset `y_lat` \[m\]: the one place of them.
fn reading(
    u2: f64,
    theta: f64,
    theta2: f64,
    r: f64,
    omega: f64,
    y: f64,
    y_lat: f64,
) -> LateralReading {
    let kappa = u2 / (r * r) - theta / r;
    LateralReading {
        strain_lat: -y_lat * kappa,
        strain_diff: -2.0 * y_lat * kappa,
        a_y_mps2: omega * omega * (u2 - y * theta2),
    }
}

/// [`lateral_readings`] at one fixed-frame angle `phi` \[rad\]: what the sensor FMU reads at
/// each communication point. The offsets are the caller's to check
/// ([`Params::check_sensor_offset`], [`check_pair_offset`]) once.
/// Allocation-free.
pub fn lateral_reading_at(
    brush: &mut LateralContact,
    radius_m: f64,
    omega_rad_per_s: f64,
    y: f64,
    y_lat: f64,
    phi: f64,
) -> Result<LateralReading> {
    let (mut u, mut t, mut u2, mut t2) = ([0.0], [0.0], [0.0], [0.0]);
    brush.respond_with_second(&[phi], (&mut u, &mut t), (&mut u2, &mut t2))?;
    Ok(reading(
        u2[0],
        t[0],
        t2[0],
        radius_m,
        omega_rad_per_s,
        y,
        y_lat,
    ))
}
