//! Contact-patch features of one revolution of a sensor signal.

use super::{SensorKind, argmax, wrap_angle};
use crate::math::{parabolic_vertex, sin};
use crate::{Error, Result};

/// The features of one revolution that contact-patch estimators use.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Features {
    /// Time the sensor enters the contact patch \[s\].
    pub entry_t_s: f64,
    /// Time it leaves the patch \[s\].
    pub exit_t_s: f64,
    /// Fixed-frame angle at entry \[rad\] (the leading edge, about −φ_r).
    pub entry_angle_rad: f64,
    /// Fixed-frame angle at exit \[rad\] (the trailing edge, about φ_r).
    pub exit_angle_rad: f64,
    /// Contact length `2R sin(Ω (t_exit − t_entry)/2)` \[m\].
    pub contact_length_m: f64,
    /// Strain: the tensile peak in the patch \[-\].
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub peak_strain: Option<f64>,
    /// Strain: the compressive peak before the patch \[-\].
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub compressive_peak_entry: Option<f64>,
    /// Strain: the compressive peak after the patch \[-\].
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub compressive_peak_exit: Option<f64>,
    /// Accelerometer: the peak-to-peak of the radial reading \[m/s²\].
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub peak_to_peak_a_r_mps2: Option<f64>,
}

/// The sums `S_p = Σ_{j=−k..k} j^p x_{i+j}` (p = 0, 1, 2) of the quadratic Savitzky–Golay
/// filter around sample i.
#[derive(Default, Clone, Copy)]
struct SgSums {
    s0: f64,
    s1: f64,
    s2: f64,
}

impl SgSums {
    /// The sums around `i`, exactly (O(k)).
    fn at(x: &[f64], i: usize, k: usize) -> SgSums {
        let mut s = SgSums::default();
        for j in 0..=2 * k {
            let jf = j as f64 - k as f64;
            let v = x[i + j - k];
            s.s0 += v;
            s.s1 += jf * v;
            s.s2 += jf * jf * v;
        }
        s
    }

    /// From the sums around `i` to those around `i + 1` (O(1)): the sample `i − k` leaves,
    /// `i + k + 1` enters, and the offsets shift by one.
    fn slide(&mut self, x: &[f64], i: usize, k: usize) {
        let kf = k as f64;
        let (out, inn) = (x[i - k], x[i + k + 1]);
        let s0 = self.s0 - out + inn;
        // Σ (m − i) x_m and Σ (m − i)² x_m over the new window.
        let a = self.s1 + kf * out + (kf + 1.0) * inn;
        let b = self.s2 - kf * kf * out + (kf + 1.0) * (kf + 1.0) * inn;
        self.s0 = s0;
        self.s1 = a - s0;
        self.s2 = b - 2.0 * a + s0;
    }

    /// The second difference: `S_2 − (k(k+1)/3) S_0` (as [`sg_second`]).
    fn second(&self, k: usize) -> f64 {
        self.s2 - (k * (k + 1)) as f64 / 3.0 * self.s0
    }
}

/// Savitzky–Golay (quadratic, half-width k) second difference of `sign · x` at sample i, up
/// to a positive constant factor.
fn sg_second(x: &[f64], sign: f64, i: usize, k: usize) -> f64 {
    let m2 = (k * (k + 1)) as f64 / 3.0;
    let mut s = 0.0;
    for j in 0..=2 * k {
        let jf = j as f64 - k as f64;
        s += (jf * jf - m2) * x[i + j - k];
    }
    sign * s
}

/// Checks one revolution's samples and returns the mean time step \[s\].
fn check_revolution(t: &[f64], signal: &[f64]) -> Result<f64> {
    let n = signal.len();
    if t.len() != n {
        return Err(Error::BufferLength {
            name: "t",
            expected: n,
            got: t.len(),
        });
    }
    if n < 16 {
        return Err(Error::InvalidInput {
            name: "samples",
            value: n as f64,
            reason: "feature extraction needs at least 16 samples in the revolution",
        });
    }
    if let Some(bad) = signal.iter().chain(t).find(|v| !v.is_finite()) {
        return Err(Error::InvalidInput {
            name: "signal",
            value: *bad,
            reason: "the signal and its times must be finite",
        });
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if dt <= 0.0 || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::InvalidInput {
            name: "t_s",
            value: dt,
            reason: "sample times must increase",
        });
    }
    Ok(dt)
}

/// The patch passage: the peak of `sign · signal` and the troughs on either side of it
/// within the revolution, as `(left, peak, right)`.
fn passage(signal: &[f64], sign: f64) -> Result<(usize, usize, usize)> {
    let n = signal.len();
    let peak = argmax(signal, sign, 0, n);
    let left = if peak > 0 {
        argmax(signal, -sign, 0, peak)
    } else {
        0
    };
    let right = if peak + 1 < n {
        argmax(signal, -sign, peak + 1, n)
    } else {
        n - 1
    };
    if peak < 4 || peak + 4 >= n || peak - left < 3 || right - peak < 3 {
        return Err(Error::InvalidInput {
            name: "signal",
            value: peak as f64,
            reason: "no complete contact patch passage in the revolution",
        });
    }
    Ok((left, peak, right))
}

/// The time of the patch edge in `(lo, hi)`: the extreme of the edge detector (second
/// derivative for strain and acceleration, slope for the laser; `k` its half-width), with a
/// parabolic sub-sample fit.
fn edge_time(
    kind: SensorKind,
    t: &[f64],
    signal: &[f64],
    (lo, hi): (usize, usize),
    peak: usize,
    k: usize,
) -> Result<f64> {
    let n = signal.len();
    let sign = kind.patch_sign();
    let lo = lo.max(k + 1);
    let hi = hi.min(n - k - 1);
    if hi <= lo + 2 {
        return Err(Error::InvalidInput {
            name: "signal",
            value: (hi as f64) - (lo as f64),
            reason: "too few samples between the patch and its troughs to find an edge",
        });
    }
    // Laser: the slope of the oriented signal by a centred difference over k samples; entry
    // is its steepest rise, exit its steepest fall.
    let flip = if kind == SensorKind::Laser && lo > peak {
        -1.0
    } else {
        1.0
    };
    let detector = |i: usize| -> f64 {
        flip * match kind {
            SensorKind::Laser => sign * (signal[i + k] - signal[i - k]),
            _ => sg_second(signal, sign, i, k),
        }
    };
    // The detector's maximum over lo..hi: the Savitzky–Golay sums slide in O(1) per sample
    // (so a revolution costs O(n), not O(n k)), re-summed exactly every 256 samples so that
    // rounding cannot drift; the laser's difference is O(1) already.
    let mut best = lo;
    let mut bv = f64::NEG_INFINITY;
    let mut sums = SgSums::default();
    for i in lo..hi {
        let v = match kind {
            SensorKind::Laser => detector(i),
            _ => {
                if (i - lo).is_multiple_of(256) {
                    sums = SgSums::at(signal, i, k);
                } else {
                    sums.slide(signal, i - 1, k);
                }
                flip * sign * sums.second(k)
            }
        };
        if v > bv {
            bv = v;
            best = i;
        }
    }
    let off = if best > lo && best + 1 < hi {
        parabolic_vertex(detector(best - 1), bv, detector(best + 1))
    } else {
        0.0
    };
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    Ok(t[best] + off * dt)
}

/// Extracts the [`Features`] of one revolution of a uniformly sampled signal.
///
/// - `kind`: the sensor; `t` \[s\] the sample times (uniform, increasing); `signal` its first
///   channel (`strain`, `dz_m` or `a_r_mps2`); `omega` Ω \[rad/s\]; `radius` R \[m\];
///   `phi_at_t0` the fixed-frame angle at `t[0]` \[rad\] (for the reported angles).
/// - The patch passage is the tensile strain peak, the deepest laser reading or the radial
///   acceleration dip.
/// - **Edges.** The literature marks the leading and trailing edges by the peaks of a
///   derivative of the signal: of the acceleration (Morinaga et al., "The possibility of
///   intelligent tire (technology of contact area information sensing)", FISITA 2006) or of
///   the strain (Garcia-Pozuelo et al., "A novel strain-based method to estimate tire
///   conditions using fuzzy logic for intelligent tires", Sensors 17(2), 350, 2017). On this
///   model's signals the first-derivative peaks lie 15-30 % inside the patch; the peaks of
///   the *second* derivative of the strain (and of the radial acceleration, which carries the
///   same curvature change G) mark the patch edges, where the pressure's slope jumps, to
///   within 5 % from 500 to 5000 N. flexring uses those, with a quadratic Savitzky–Golay
///   filter of half-width 1/32 of the trough-to-trough span and a parabolic sub-sample fit.
///   For the laser, whose w carries the edge only in its fourth derivative, the edges are
///   the extremes of the slope ∂w/∂t (Tuononen's carcass-deflection method, Vehicle System
///   Dynamics 46(6), 2008), accurate to about 20 %.
///
/// Allocation-free.
pub fn extract_features(
    kind: SensorKind,
    t: &[f64],
    signal: &[f64],
    omega: f64,
    radius: f64,
    phi_at_t0: f64,
) -> Result<Features> {
    check_revolution(t, signal)?;
    // The samples are one revolution: at Ω they span 2π (n samples over n − 1 steps). A
    // speed that disagrees with the record by more than a factor of 2 would give features
    // of no revolution (a 1e-9 km/h speed made a 2e-11 m contact length).
    let n = t.len() as f64;
    let turns = omega * (t[t.len() - 1] - t[0]) * n / (n - 1.0) / (2.0 * core::f64::consts::PI);
    if !(0.5..=2.0).contains(&turns) {
        return Err(Error::InvalidInput {
            name: "speed_kmh",
            value: crate::mps_to_kmh(omega * radius),
            reason: "at this speed the samples are not one revolution (they span less than \
                     half or more than two): the speed and the record disagree",
        });
    }
    let (left, peak, right) = passage(signal, kind.patch_sign())?;
    let k = (right.saturating_sub(left) / 32).max(2);
    let entry = edge_time(kind, t, signal, (left, peak), peak, k)?;
    let exit = edge_time(kind, t, signal, (peak + 1, right), peak, k)?;
    let angle = |time: f64| wrap_angle(phi_at_t0 + omega * (time - t[0]));
    let mut f = Features {
        entry_t_s: entry,
        exit_t_s: exit,
        entry_angle_rad: angle(entry),
        exit_angle_rad: angle(exit),
        contact_length_m: 2.0 * radius * sin(0.5 * omega * (exit - entry)),
        ..Features::default()
    };
    match kind {
        SensorKind::Strain => {
            f.peak_strain = Some(signal[peak]);
            f.compressive_peak_entry = Some(signal[left]);
            f.compressive_peak_exit = Some(signal[right]);
        }
        SensorKind::Accelerometer => {
            let max = signal.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
            let min = signal.iter().fold(f64::INFINITY, |m, v| m.min(*v));
            f.peak_to_peak_a_r_mps2 = Some(max - min);
        }
        SensorKind::Laser => {}
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sliding_savitzky_golay_sums_equal_the_direct_ones() {
        let x: Vec<f64> = (0..3000)
            .map(|j| libm::sin(j as f64 * 0.013) + 1e-3 * (j % 7) as f64)
            .collect();
        for k in [1usize, 5, 40] {
            let mut s = SgSums::at(&x, k, k);
            for i in k + 1..x.len() - k - 1 {
                // As edge_time does: re-summed every 256 samples (the sliding error grows
                // with the square of the slides).
                if (i - k).is_multiple_of(256) {
                    s = SgSums::at(&x, i, k);
                } else {
                    s.slide(&x, i - 1, k);
                }
                let direct = sg_second(&x, 1.0, i, k);
                let tol = 1e-9 * (1.0 + direct.abs()) * (k * k) as f64;
                assert!((s.second(k) - direct).abs() <= tol, "{k} {i}");
            }
        }
    }
}
