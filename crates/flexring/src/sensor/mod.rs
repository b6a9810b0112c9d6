//! Virtual sensors: the time signals that a strain gauge, a rim-mounted laser and a tri-axial
//! accelerometer on the inner liner record, and the features that estimators extract from
//! them.
//!
//! Frames and signs: see the [crate docs](crate#frames-and-sign-conventions).
//!
//! ## Kinematics
//! A sensor is fixed to the tire at a material point. Rolling at speed V (`Ω = V/R`), it
//! passes the fixed-frame angle `φ_s(t) = φ_mount + Ω t` \[rad\]. The steady response w(φ), v(φ)
//! is stationary in the fixed frame, so the signal is periodic with the revolution
//! `T = 2π/Ω` \[s\]. Samples are taken at `t_j = j / f_s`, j = 0..N−1, with
//! `N = ⌈revolutions · f_s · T⌉`.
//!
//! ## The three sensors
//! Write `G = w + ∂²w/∂φ²` \[m\] (the curvature change, `Δκ = −G/R²`) and `β = (v − ∂w/∂φ)/R`
//! \[rad\] (the rotation of the belt's cross-section). The strain and laser readings are first
//! order in the displacements, like the model itself; the accelerometer's is exact for its
//! trajectory.
//!
//! - **Strain gauge**: `ε = −(y/R²) G` at the offset y \[m\] (eq. 2; see
//!   [`crate::response::ModalResponse`]).
//! - **Laser on the rim** (INT2): the change of the rim-to-inner-liner distance along the
//!   rim-fixed ray, `dz = w(φ_s)` \[m\]. To first order the ray meets the liner at the point
//!   that the radial displacement moved, and a tangential displacement only slides the liner
//!   along the ray's foot (a second-order change of length).
//! - **Tri-axial accelerometer** at offset y: the material point sits at
//!   `P_y = (R + y + w) e_r + (v + yβ) e_φ` (the mid-surface point plus y along the rotated
//!   normal). With `φ = φ_s(t)` and constant Ω, its acceleration is `a = Ω² d²P_y/dφ²`. With
//!   `de_r/dφ = e_φ`, `de_φ/dφ = −e_r`, `∂v/∂φ = −w` (eq. 1) and `∂β/∂φ = −G/R`, the two
//!   components are, *exactly* for this trajectory (they are linear in the displacements):
//!
//!   ```text
//!   a·e_r = Ω² [ −(R + y) + (1 + 2y/R) G ]
//!   a·e_φ = Ω² [ (1 + y/R)(∂w/∂φ − v) − (y/R) ∂G/∂φ ]
//!   ```
//!
//!   The sensor's axes turn with the cross-section by β: radial `n = cos β e_r + sin β e_φ`,
//!   tangential `t = −sin β e_r + cos β e_φ`. It reads the specific force `f = a − g` (g the
//!   gravity vector `(0, −g)` in wheel-fixed x/z when gravity is on, so `g·n = g cos(φ + β)`
//!   and `g·t = −g sin(φ + β)`):
//!
//!   ```text
//!   a_r = −f·n = −(a·e_r) cos β − (a·e_φ) sin β + g cos(φ + β)      [m/s²]
//!   a_t =  f·t = −(a·e_r) sin β + (a·e_φ) cos β + g sin(φ + β)      [m/s²]
//!   ```
//!
//!   flexring samples a·e_r, a·e_φ and β as modal series and combines them point by point,
//!   so no term is dropped ([`SensorKind::readings`]). The terms that matter beyond first
//!   order are in `a_t`: its first-order part, `−Ω² (y/R) ∂G/∂φ` (the stretching of the liner
//!   fibre at y; the centripetal `−β a·e_r` cancels the `(∂w/∂φ − v)` part of `a·e_φ`), carries
//!   the small factor y/R, so the product of β with the first-order part of `a·e_r`,
//!   `−β Ω² (1 + 2y/R) G`, is as large. `a_r` is counted positive towards the wheel centre, the
//!   way tire accelerometers are plotted: free rolling reads `+Ω²(R + y)`, and in the patch,
//!   where the belt flattens (G ≈ R), it drops towards zero; its second-order terms are below
//!   0.3 % of its range. The first-order readings ([`SensorKind::weights`]) are what the
//!   linear fit and estimator use.
//!
//! The tests check these expressions against a finite-difference second derivative of the
//! trajectory `P_y(φ_s(t))` projected on the turned axes.
//!
//! ## Layout
//! - this module: [`SensorKind`], the one definition of each sensor: its columns and units,
//!   its modal weights (what mode n contributes to its reading) and the sign of its patch
//!   passage. The sampler, the fit ([`crate::inverse::identify`]) and the estimator
//!   ([`crate::inverse::estimate`]) all read the sensors through these methods.
//! - [`sampling`]: [`SensorPlan`], the sampled time signal (chirp-z);
//! - [`features`]: contact-patch features of one revolution;
//! - [`noise`]: reproducible noise and quantisation.
//!
//! ## Fast sampling
//! Each reading is a real Fourier series in φ with per-mode weights, sampled at the uniform
//! angles `φ_j = φ_mount + jΔ`, `Δ = Ω/f_s`, which are not a divisor of 2π. Two real series
//! are packed into one complex one and evaluated at all N samples at once by Bluestein's
//! chirp-z transform (`n j = (n² + j² − (j − n)²)/2` turns the sum into a convolution, done
//! with FFTs of a length L ≥ N + 2·N_modes): `O(L log L)` instead of `O(N · N_modes)`. The
//! chirp's transform and all phase factors are computed in [`SensorPlan::new`]; sampling is
//! allocation-free. Without `std` the series are summed directly.

use crate::math::parabolic_vertex;
use core::f64::consts::PI;

pub mod features;
pub mod lateral;
pub mod noise;
#[cfg(feature = "std")]
pub mod record;
pub mod sampling;

pub use features::{Features, extract_features};
pub use noise::{SplitMix64, add_noise, degrade, quantize, sample_noise};
pub use sampling::{Sampling, SensorPlan};

/// Standard gravity \[m/s²\].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Minimum number of samples across the contact patch that a signal must have.
pub const MIN_SAMPLES_PER_PATCH: f64 = 8.0;

/// Which sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum SensorKind {
    /// Circumferential strain gauge on the inner liner (INT1).
    Strain,
    /// Rim-mounted laser measuring the distance to the inner liner (INT2).
    Laser,
    /// Tri-axial accelerometer on the inner liner (radial and tangential axes).
    #[cfg_attr(feature = "serde", serde(rename = "accel"))]
    Accelerometer,
}

/// One signal channel of a sensor: its column name (with the unit in it, as in every file),
/// its SI unit, and how plots show it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// The column name in record files, JSON keys and Python dicts.
    pub column: &'static str,
    /// The SI unit of the values (`-` for a strain).
    pub unit: &'static str,
    /// Axis label of plots, with the display unit.
    pub label: &'static str,
    /// Factor from the SI value to the display unit of `label`.
    pub display_scale: f64,
}

const STRAIN: [Channel; 1] = [Channel {
    column: "strain",
    unit: "-",
    label: "strain [µm/m]",
    display_scale: 1e6,
}];
const LASER: [Channel; 1] = [Channel {
    column: "dz_m",
    unit: "m",
    label: "dz [mm]",
    display_scale: 1e3,
}];
const ACCEL: [Channel; 2] = [
    Channel {
        column: "a_r_mps2",
        unit: "m/s^2",
        label: "a_r [m/s²]",
        display_scale: 1.0,
    },
    Channel {
        column: "a_t_mps2",
        unit: "m/s^2",
        label: "a_t [m/s²]",
        display_scale: 1.0,
    },
];

/// The signal columns a record file may have, and the sensor each one means (its first
/// channel). `w_m` is the radial displacement, which is what the rim laser reads.
pub const SIGNAL_COLUMNS: [(&str, SensorKind); 4] = [
    ("strain", SensorKind::Strain),
    ("dz_m", SensorKind::Laser),
    ("w_m", SensorKind::Laser),
    ("a_r_mps2", SensorKind::Accelerometer),
];

/// Where a sensor sits and how fast it turns: what its modal weights depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Ring radius R \[m\].
    pub radius_m: f64,
    /// Offset y of the sensor from the ring mid-surface, outward \[m\] (−h/2: the inner
    /// liner). The laser reads w and ignores it.
    pub sensor_offset_m: f64,
    /// Ω = V/R \[rad/s\] (only the accelerometer depends on it).
    pub omega_rad_per_s: f64,
}

impl TryFrom<i32> for SensorKind {
    type Error = crate::Error;

    /// The sensor of a code ([`SensorKind::code`]).
    fn try_from(code: i32) -> crate::Result<SensorKind> {
        SensorKind::ALL
            .into_iter()
            .find(|k| k.code() == code)
            .ok_or(crate::Error::InvalidInput {
                name: "sensor",
                value: code as f64,
                reason: "the sensor's code is 0 strain, 1 laser or 2 accelerometer",
            })
    }
}

impl SensorKind {
    /// Every sensor, in the order of the C enum.
    pub const ALL: [SensorKind; 3] = [
        SensorKind::Strain,
        SensorKind::Laser,
        SensorKind::Accelerometer,
    ];

    /// Name on the command line, in Python and in record headers: `strain`, `laser`, `accel`.
    pub fn name(self) -> &'static str {
        match self {
            SensorKind::Strain => "strain",
            SensorKind::Laser => "laser",
            SensorKind::Accelerometer => "accel",
        }
    }

    /// The sensor of a name (see [`SensorKind::name`]).
    pub fn from_name(name: &str) -> Option<SensorKind> {
        SensorKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The code of the C enum `FlexringSensorKind` and of the estimator FMU's `sensor`:
    /// 0 strain, 1 laser, 2 accelerometer.
    pub fn code(self) -> i32 {
        match self {
            SensorKind::Strain => 0,
            SensorKind::Laser => 1,
            SensorKind::Accelerometer => 2,
        }
    }

    /// The sensor whose first channel a record column holds (see [`SIGNAL_COLUMNS`]).
    pub fn from_signal_column(column: &str) -> Option<SensorKind> {
        SIGNAL_COLUMNS
            .iter()
            .find(|(c, _)| *c == column)
            .map(|(_, k)| *k)
    }

    /// The signal channels: one for the strain gauge and the laser, two (radial, tangential)
    /// for the accelerometer.
    pub fn channels(self) -> &'static [Channel] {
        match self {
            SensorKind::Strain => &STRAIN,
            SensorKind::Laser => &LASER,
            SensorKind::Accelerometer => &ACCEL,
        }
    }

    /// The sign that makes the contact patch passage a peak of the first channel: +1 for the
    /// strain (tension at the patch centre), −1 for the laser (the liner comes nearer the
    /// rim) and the radial acceleration (it drops in the patch).
    pub fn patch_sign(self) -> f64 {
        match self {
            SensorKind::Strain => 1.0,
            SensorKind::Laser | SensorKind::Accelerometer => -1.0,
        }
    }

    /// The number of modal fields the sensor's readings are made of: one (the reading itself)
    /// for the strain gauge and the laser, three for the accelerometer (`a·e_r`, `a·e_φ`, β).
    pub fn field_count(self) -> usize {
        match self {
            SensorKind::Strain | SensorKind::Laser => 1,
            SensorKind::Accelerometer => 3,
        }
    }

    /// The modal weights `(α_n, γ_n)` of a field (see [`SensorKind::field_count`]), as
    /// [`SensorKind::weights`] describes them; with [`SensorKind::field_constant`]. The
    /// accelerometer's fields, from the module docs, with `G` of weights `(0, n − n³)`,
    /// `∂w/∂φ − v` of `(n² − 1, 0)` and `∂G/∂φ` of `(n² − n⁴, 0)`:
    ///
    /// ```text
    /// 0: a·e_r = −Ω²(R + y) + Ω²(1 + 2y/R) G                 (0, Ω²(1 + 2y/R)(n − n³))
    /// 1: a·e_φ = Ω²[(1 + y/R)(∂w/∂φ − v) − (y/R) ∂G/∂φ]      (Ω²[(1 + y/R)(n² − 1) − (y/R)(n² − n⁴)], 0)
    /// 2: β     = (v − ∂w/∂φ)/R                               ((1 − n²)/R, 0)
    /// ```
    pub fn field_weights(self, field: usize, n: usize, at: &Placement) -> (f64, f64) {
        let nf = n as f64;
        let n2 = nf * nf;
        let (r, y, om2) = (
            at.radius_m,
            at.sensor_offset_m,
            at.omega_rad_per_s * at.omega_rad_per_s,
        );
        let curvature = nf - n2 * nf;
        match (self, field) {
            (SensorKind::Strain, 0) => (0.0, -y / (r * r) * curvature),
            (SensorKind::Laser, 0) => (0.0, nf),
            (SensorKind::Accelerometer, 0) => (0.0, om2 * (1.0 + 2.0 * y / r) * curvature),
            (SensorKind::Accelerometer, 1) => (
                om2 * ((1.0 + y / r) * (n2 - 1.0) - y / r * (n2 - n2 * n2)),
                0.0,
            ),
            (SensorKind::Accelerometer, 2) => {
                let (a, g) = rotation_weights(n);
                (a / r, g / r)
            }
            _ => (0.0, 0.0),
        }
    }

    /// The constant part of a field: `−Ω²(R + y)` for the accelerometer's `a·e_r`, zero
    /// otherwise.
    pub fn field_constant(self, field: usize, at: &Placement) -> f64 {
        match (self, field) {
            (SensorKind::Accelerometer, 0) => {
                -at.omega_rad_per_s * at.omega_rad_per_s * (at.radius_m + at.sensor_offset_m)
            }
            _ => 0.0,
        }
    }

    /// Whether gravity may be asked of this sensor: only the accelerometer reads it, so a
    /// record or an estimator of another sensor with gravity is refused (one rule for
    /// `flexring signal`, Python's `signal` and the estimators, which read such records).
    pub fn check_gravity(self, gravity: bool) -> crate::Result<()> {
        if gravity && self != SensorKind::Accelerometer {
            return Err(crate::Error::InvalidChoice {
                name: "gravity",
                reason: "gravity is read by the accelerometer only",
            });
        }
        Ok(())
    }

    /// The readings `(channel 1, channel 2)` at the fixed-frame angle `phi` \[rad\] from the
    /// fields there ([`SensorKind::field_weights`]; unused fields are ignored): the field
    /// itself for the strain gauge and the laser (channel 2 is 0), and for the accelerometer
    /// the exact projection of the module docs, with gravity when `gravity` is on.
    #[inline(always)]
    pub fn readings(self, fields: [f64; 3], phi: f64, gravity: bool) -> (f64, f64) {
        match self {
            SensorKind::Strain | SensorKind::Laser => (fields[0], 0.0),
            SensorKind::Accelerometer => {
                let [er, ep, beta] = fields;
                let (sb, cb) = crate::math::sin_cos_small(beta);
                let (mut ar, mut at) = (-er * cb - ep * sb, -er * sb + ep * cb);
                if gravity {
                    let psi = phi + beta;
                    ar += STANDARD_GRAVITY * crate::math::cos(psi);
                    at += STANDARD_GRAVITY * crate::math::sin(psi);
                }
                (ar, at)
            }
        }
    }

    /// The readings `(channel 1, channel 2)` of this sensor at the one fixed-frame angle
    /// `phi` \[rad\] on the solved `response`: its fields summed directly as modal series
    /// ([`crate::response::ModalResponse::evaluate_series`] with [`SensorKind::field_weights`]), then
    /// [`SensorKind::readings`]. The same numbers as the sampled signal
    /// ([`SensorPlan`]) to rounding; for one sensor position at a time (an FMU's
    /// communication point). `O(N_modes)`, allocation-free.
    pub fn read_at(
        self,
        response: &crate::response::ModalResponse,
        phi: f64,
        at: &Placement,
        gravity: bool,
    ) -> crate::Result<(f64, f64)> {
        let mut fields = [0.0; 3];
        for (f, out) in fields.iter_mut().enumerate().take(self.field_count()) {
            let mut u = [0.0];
            response.evaluate_series(
                &[phi],
                |n| self.field_weights(f, n, at),
                self.field_constant(f, at),
                &mut u,
            )?;
            *out = u[0];
        }
        Ok(self.readings(fields, phi, gravity))
    }

    /// The modal weights `(α_n, γ_n)` of a channel's first-order reading: the reading is
    /// `c + Σ_n α_n P_n + γ_n Q_n` with `P_n = a_n cos nφ + b_n sin nφ` and
    /// `Q_n = a_n sin nφ − b_n cos nφ` (the modal series of v, see
    /// [`crate::response::ModalResponse`]), and the constant `c` of
    /// [`SensorKind::constant`]. With `G = w + ∂²w/∂φ²` (weights `(0, n − n³)`) and y, R, Ω of
    /// `at`:
    ///
    /// ```text
    /// strain      ε   = −(y/R²) G                    (0, −(y/R²)(n − n³))
    /// laser       dz  = w                            (0, n)
    /// accel, a_r      ≈ Ω²(R + y) − Ω²(1 + 2y/R) G   (0, −Ω²(1 + 2y/R)(n − n³))
    /// accel, a_t      ≈ −Ω²(y/R) ∂G/∂φ               (−Ω²(y/R)(n² − n⁴), 0)
    /// ```
    ///
    /// They are derived from the fields of [`SensorKind::field_weights`]; the strain and
    /// laser are exact, the accelerometer's are its first order (the sampler uses the exact
    /// [`SensorKind::readings`]; the linear fit and estimator these). Gravity is not modal.
    /// A channel the sensor does not have weighs zero.
    pub fn weights(self, channel: usize, n: usize, at: &Placement) -> (f64, f64) {
        match (self, channel) {
            (SensorKind::Strain | SensorKind::Laser, 0) => self.field_weights(0, n, at),
            // a_r ≈ −a·e_r.
            (SensorKind::Accelerometer, 0) => {
                let (a, g) = self.field_weights(0, n, at);
                (-a, -g)
            }
            // a_t ≈ a·e_φ − β·(−Ω²(R + y)), the zeroth-order a·e_r.
            (SensorKind::Accelerometer, 1) => {
                let (a1, g1) = self.field_weights(1, n, at);
                let (a2, g2) = self.field_weights(2, n, at);
                let c = -self.field_constant(0, at);
                (a1 + c * a2, g1 + c * g2)
            }
            _ => (0.0, 0.0),
        }
    }

    /// The constant part of a channel's first-order reading (in its SI unit): the
    /// accelerometer's free-rolling radial level `Ω²(R + y)`, zero otherwise.
    pub fn constant(self, channel: usize, at: &Placement) -> f64 {
        match (self, channel) {
            (SensorKind::Accelerometer, 0) => -self.field_constant(0, at),
            _ => 0.0,
        }
    }

    /// The complex Fourier coefficient `d_n` of a channel's first-order reading, such that
    /// the reading is `Re Σ_{n≥0} d_n e^{inφ}`, from the modal coefficients `(a_n, b_n)`:
    /// `d_n = (α_n − iγ_n)(a_n − i b_n)`, plus the constant at n = 0. Returns `(re, im)`.
    pub fn coefficient(
        self,
        channel: usize,
        n: usize,
        a: f64,
        b: f64,
        at: &Placement,
    ) -> (f64, f64) {
        fourier(
            self.weights(channel, n, at),
            self.constant(channel, at),
            n,
            a,
            b,
        )
    }

    /// The same for a field ([`SensorKind::field_weights`]), for the sampler.
    pub fn field_coefficient(
        self,
        field: usize,
        n: usize,
        a: f64,
        b: f64,
        at: &Placement,
    ) -> (f64, f64) {
        fourier(
            self.field_weights(field, n, at),
            self.field_constant(field, at),
            n,
            a,
            b,
        )
    }
}

/// `d_n = (α − iγ)(a − ib)` of a series `c + Σ α P_n + γ Q_n`, plus `c` at n = 0, as
/// `(re, im)`.
#[inline]
fn fourier((al, ga): (f64, f64), constant: f64, n: usize, a: f64, b: f64) -> (f64, f64) {
    let mut d = (al * a - ga * b, -(al * b + ga * a));
    if n == 0 {
        d.0 += constant;
    }
    d
}

/// The weights `(α_n, γ_n)` of the cross-section rotation times the radius,
/// `βR = v − ∂w/∂φ`: `(1 − n², 0)` (used for the accelerometer's gravity terms).
pub fn rotation_weights(n: usize) -> (f64, f64) {
    let nf = n as f64;
    (1.0 - nf * nf, 0.0)
}

/// Wraps an angle into `[−π, π)`.
pub fn wrap_angle(phi: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut x = phi - two_pi * libm::floor((phi + PI) / two_pi);
    if x >= PI {
        x -= two_pi;
    }
    x
}

/// The index in `lo..hi` where `sign · x` is largest (the first of equals; `lo` when the range
/// is empty): the one peak finder of the sampled signals (the patch passage, the features'
/// troughs).
pub fn argmax(x: &[f64], sign: f64, lo: usize, hi: usize) -> usize {
    let mut best = lo;
    for i in lo..hi {
        if sign * x[i] > sign * x[best] {
            best = i;
        }
    }
    best
}

/// The patch passage of one revolution: the sample where `sign · signal` is largest, and the
/// sub-sample offset of the vertex of the parabola through it and its neighbours, in
/// (−½, ½). `sign` is [`SensorKind::patch_sign`]. Returns `(index, offset)`; `(0, 0)` for an
/// empty signal.
pub fn patch_peak(signal: &[f64], sign: f64) -> (usize, f64) {
    let jp = argmax(signal, sign, 0, signal.len());
    let off = if jp > 0 && jp + 1 < signal.len() {
        parabolic_vertex(signal[jp - 1], signal[jp], signal[jp + 1])
    } else {
        0.0
    };
    (jp, off)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor::noise::add_noise;

    #[test]
    fn wrap_angle_lands_in_range() {
        for x in [-10.0, -PI, -1.0, 0.0, 1.0, PI, 7.0, 100.0] {
            let w = wrap_angle(x);
            assert!((-PI..PI).contains(&w), "{x} -> {w}");
            let k = (x - w) / (2.0 * PI);
            assert!((k - libm::round(k)).abs() < 1e-9);
        }
    }

    #[test]
    fn noise_is_reproducible() {
        let mut a = vec![0.0; 1000];
        let mut b = vec![0.0; 1000];
        add_noise(&mut a, 1.0, 7).unwrap();
        add_noise(&mut b, 1.0, 7).unwrap();
        assert_eq!(a, b);
    }
}
