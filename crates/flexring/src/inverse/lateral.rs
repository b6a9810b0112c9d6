//! Estimating the slip angle and Fy from one revolution of a lateral channel (issue #27,
//! item 4, first step): the lateral brush of a solved in-plane case fitted to the channel's
//! harmonics.
//!
//! Given the in-plane case (Fz, slip, the patch: from the in-plane estimate, or known), the
//! lateral channel of one revolution `x(φ_j)` (`strain_diff` of a gauge pair at ±y_lat, or
//! `a_y_mps2` at the radial offset y; eqs. L9, L10) is compared with the model's in its
//! harmonics n = 1..K:
//!
//! ```text
//! X_n = (2/N) Σ_j x_j e^{−inφ_j}                       (one revolution, uniform in φ)
//! C_n(α) = −2 y_lat (−n² U_n/R² − Θ_n/R)               strain_diff     (L9)
//!        = −Ω² n² (U_n − y Θ_n)                         a_y_mps2        (L10)
//! α̂ = argmin Σ_n |X_n − C_n(α)|²
//! ```
//!
//! with `(U_n, Θ_n)` the ring's harmonics under the brush's stress at α
//! ([`crate::lateral::LateralContact::harmonics`]). The mean (n = 0) is left out: a gauge's
//! offset drifts. The start is the linear one (`C_n(α) ≈ α C_n'(0)`, one solve at a small
//! α), then Gauss–Newton steps whose derivative is the secant of the last two solves (one
//! brush solve a step, its stick-slip split started from the last), until the step is below
//! a tenth of the standard error. The standard error is `σ_h/√(Σ|∂C_n/∂α|²)`,
//! `σ_h² = RSS/(2K − 1)` the residual's variance per real harmonic component; Fy's is
//! `|∂Fy/∂α|` times it.
//!
//! Cost (table2, 62 points in contact, 1130 samples, 30 harmonics; BENCHMARKS.md): the
//! measured harmonics by Goertzel's recurrence (`3NK` flops, [`crate::numeric::dft`]), the
//! patch's all-adhering factorisation `2M³/3` once, a column of its inverse (`2M²`) per point
//! that slides, then per brush solve `M(|S| + 1)` and the sliding points' `|S|³/3` per
//! stick-slip iteration ([`crate::lateral::LateralContact`]), some five solves a revolution.

use crate::lateral::{LateralContact, LateralParams};
use crate::math::sqrt;
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

/// The most Gauss–Newton steps of one estimate.
const MAX_STEPS: usize = 12;

/// The slip angle of the linear start \[rad\].
const START_RAD: f64 = 1e-4;

/// How far a sample's angle may be from a uniform revolution's \[rad\] (a timing jitter of
/// 1e-6 rad moves a harmonic by that share of the signal: far below a sensor's noise).
const UNIFORM_TOLERANCE_RAD: f64 = 1e-6;

/// The share of the patch's points sliding at the estimate from which the estimator checks
/// that the slip angle is identified (a model at a much larger angle must differ).
const SATURATION_PROBE_SHARE: f64 = 0.5;

/// The least secant step \[rad\].
const DERIVATIVE_STEP_RAD: f64 = 1e-6;

pub use crate::sensor::lateral::LateralChannel;

/// One revolution's lateral estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LateralEstimate {
    /// The slip angle \[rad\] (ISO 8855); None when the patch slides whole (every point at
    /// the friction limit: the stress no longer depends on the slip angle, which is then only
    /// bounded below, as the in-plane slip is under the flag `sliding`).
    pub slip_angle_rad: Option<f64>,
    /// Its standard error \[rad\] (None with it).
    pub slip_angle_se_rad: Option<f64>,
    /// The lateral force at it \[N\] (sliding whole: the friction limit on the in-plane
    /// estimate's pressure, whose error is Fz's).
    pub fy_n: f64,
    /// Its standard error \[N\].
    pub fy_se_n: f64,
    /// The self-aligning moment at it \[N m\].
    pub mz_nm: f64,
    /// The residual's RMS per real harmonic component, in the channel's unit.
    pub rms: f64,
    /// Gauss–Newton steps taken.
    pub iterations: usize,
}

/// The lateral estimator of one tire at one speed, planned once: its brush, harmonics and
/// buffers ([`LateralEstimator::estimate`] allocates nothing).
#[derive(Debug, Clone)]
pub struct LateralEstimator {
    brush: LateralContact,
    params: Params,
    /// The speed the brush's ring was planned at \[km/h\] (it matters through the rolling
    /// damping `c_w` only).
    planned_kmh: f64,
    radius: f64,
    omega: f64,
    harmonics: usize,
    measured: Vec<(f64, f64)>,
    model: Vec<(f64, f64)>,
    shifted: Vec<(f64, f64)>,
    ring: Vec<[(f64, f64); 2]>,
    /// Fy of the linear start \[N\].
    last_fy: f64,
}

impl LateralEstimator {
    /// An estimator for `params` (its out-of-plane keys by [`LateralParams::of`]) at
    /// `speed_kmh` (> 0 for `a_y`), for patches of up to `capacity` points in contact,
    /// comparing `harmonics` harmonics (1..=256).
    pub fn new(
        params: &Params,
        speed_kmh: f64,
        capacity: usize,
        harmonics: usize,
    ) -> Result<LateralEstimator> {
        if harmonics == 0 || harmonics > crate::config::LATERAL_MODES {
            return Err(Error::InvalidInput {
                name: "harmonics",
                value: harmonics as f64,
                reason: "the lateral estimator compares 1 to 256 harmonics",
            });
        }
        let brush = LateralContact::new(params, &LateralParams::of(params), speed_kmh, capacity)?;
        let k = harmonics + 1;
        Ok(LateralEstimator {
            brush,
            params: *params,
            planned_kmh: speed_kmh,
            radius: params.radius,
            omega: crate::kmh_to_mps(speed_kmh) / params.radius,
            harmonics,
            measured: vec![(0.0, 0.0); k],
            model: vec![(0.0, 0.0); k],
            shifted: vec![(0.0, 0.0); k],
            ring: vec![[(0.0, 0.0); 2]; k],
            last_fy: 0.0,
        })
    }

    /// The rolling speed of the revolutions that follow \[km/h\] (the accelerometer's
    /// `Ω²`). The ring depends on the speed through its rolling damping only: with
    /// `c_w > 0`, a speed more than 2 % from the one planned re-plans the brush in place
    /// ([`LateralContact::set_tire`]: some 8 Mflop, allocation-free; with `c_w = 0`, the
    /// presets', nothing is re-planned).
    pub fn set_speed(&mut self, speed_kmh: f64) -> Result<()> {
        crate::rules::SPEED_KMH.check(speed_kmh)?;
        if self.params.c_w != 0.0
            && (speed_kmh - self.planned_kmh).abs()
                > crate::config::LATERAL_REPLAN_SPEED_SHARE * self.planned_kmh.max(1.0)
        {
            self.brush
                .set_tire(&self.params, &LateralParams::of(&self.params), speed_kmh)?;
            self.planned_kmh = speed_kmh;
        }
        self.omega = crate::kmh_to_mps(speed_kmh) / self.radius;
        Ok(())
    }

    /// The estimator re-planned in place for the tire `params` (its out-of-plane keys by
    /// [`LateralParams::of`], so a tracked pressure or foundation moves the derived ones):
    /// what a tracking stream does when it rebuilds its in-plane estimator at the tracked
    /// tire. Allocation-free; on an error the estimator is as it was.
    pub fn set_tire(&mut self, params: &Params) -> Result<()> {
        self.brush
            .set_tire(params, &LateralParams::of(params), self.planned_kmh)?;
        let speed = self.omega * self.radius;
        self.params = *params;
        self.radius = params.radius;
        self.omega = speed / self.radius;
        Ok(())
    }

    /// Estimates the slip angle and Fy from one revolution `values` of `channel` at the
    /// fixed-frame angles `phi` \[rad\] (one revolution, uniform: `φ_j = φ₀ + jΔ`, `|NΔ| = 2π`,
    /// each within 1e-6 rad), on the in-plane case of `loads` (the points in contact, their
    /// pressure), `lead_rad` \[rad\] and `slip`: [`LateralEstimator::estimate_uniform`].
    pub fn estimate(
        &mut self,
        loads: &crate::contact::Loads,
        lead_rad: f64,
        slip: f64,
        channel: LateralChannel,
        phi: &[f64],
        values: &[f64],
    ) -> Result<LateralEstimate> {
        if phi.len() != values.len() || phi.len() < 2 * self.harmonics + 2 {
            return Err(Error::BufferLength {
                name: "values",
                expected: phi.len().max(2 * self.harmonics + 2),
                got: values.len(),
            });
        }
        if let Some(bad) = phi.iter().find(|v| !v.is_finite()) {
            return Err(Error::InvalidInput {
                name: "phi_rad",
                value: *bad,
                reason: "a revolution's angles must be finite",
            });
        }
        let dphi = crate::numeric::dft::uniform_step(phi, UNIFORM_TOLERANCE_RAD).ok_or(
            Error::InvalidChoice {
                name: "phi_rad",
                reason: "the lateral estimator takes one whole revolution of samples, uniform \
                         in angle",
            },
        )?;
        self.estimate_uniform(loads, lead_rad, slip, channel, phi[0], dphi, values)
    }

    /// [`LateralEstimator::estimate_uniform`] on the in-plane estimator's last revolution
    /// ([`crate::inverse::estimate::Estimator::solved`]): its loads, patch, slip and frame,
    /// `values` the lateral channel's samples of that same revolution.
    pub fn estimate_solved(
        &mut self,
        loads: &crate::contact::Loads,
        frame: &crate::inverse::estimate::SolvedFrame,
        channel: LateralChannel,
        values: &[f64],
    ) -> Result<LateralEstimate> {
        self.estimate_uniform(
            loads,
            frame.summary.patch_lead_rad,
            frame.summary.slip,
            channel,
            frame.phi0_rad,
            frame.dphi_rad,
            values,
        )
    }

    /// Estimates the slip angle and Fy from one revolution `values` of `channel`, sample j
    /// at the model angle `phi0_rad + j dphi_rad` \[rad\] (`|N dphi_rad| = 2π` within
    /// 1e-6 rad), on the in-plane case of `loads`, `lead_rad` \[rad\] and `slip`.
    /// Allocation-free.
    #[allow(clippy::too_many_arguments)]
    pub fn estimate_uniform(
        &mut self,
        loads: &crate::contact::Loads,
        lead_rad: f64,
        slip: f64,
        channel: LateralChannel,
        phi0_rad: f64,
        dphi_rad: f64,
        values: &[f64],
    ) -> Result<LateralEstimate> {
        let n_samples = values.len();
        if n_samples < 2 * self.harmonics + 2 {
            return Err(Error::BufferLength {
                name: "values",
                expected: 2 * self.harmonics + 2,
                got: n_samples,
            });
        }
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(Error::InvalidInput {
                name: "values",
                value: *bad,
                reason: "a revolution's samples must be finite",
            });
        }
        let whole = (n_samples as f64 * dphi_rad.abs() - 2.0 * PI).abs() <= UNIFORM_TOLERANCE_RAD;
        if !(whole && phi0_rad.is_finite()) {
            return Err(Error::InvalidChoice {
                name: "phi_rad",
                reason: "the lateral estimator takes one whole revolution of samples, uniform \
                         in angle",
            });
        }
        match channel {
            LateralChannel::StrainDiff { y_lat } if !(y_lat.is_finite() && y_lat > 0.0) => {
                return Err(Error::InvalidInput {
                    name: "sensor_offset_lat_m",
                    value: y_lat,
                    reason: "a gauge pair's lateral offset must be finite and positive",
                });
            }
            LateralChannel::AccelY { .. } if self.omega <= 0.0 => {
                return Err(Error::InvalidInput {
                    name: "speed_kmh",
                    value: 0.0,
                    reason: "a lateral acceleration needs a rolling speed",
                });
            }
            _ => {}
        }
        // The measured harmonics, by Goertzel's recurrence.
        crate::numeric::dft::uniform_dft(values, phi0_rad, dphi_rad, &mut self.measured);
        let scale = 2.0 / n_samples as f64;
        for m in self.measured.iter_mut() {
            *m = (m.0 * scale, m.1 * scale);
        }
        self.brush.prepare(loads, lead_rad, slip)?;
        // The linear start.
        let (fy0, _) = self.predict(channel, START_RAD, false)?;
        self.last_fy = fy0;
        let (mut num, mut den) = (0.0, 0.0);
        for n in 1..=self.harmonics {
            let (g, x) = (self.model[n], self.measured[n]);
            num += g.0 * x.0 + g.1 * x.1;
            den += g.0 * g.0 + g.1 * g.1;
        }
        if den <= 0.0 {
            return Err(Error::InvalidChoice {
                name: "values",
                reason: "the channel does not see the slip angle on this patch",
            });
        }
        let limit = 1.5;
        let dof = (2 * self.harmonics - 1) as f64;
        // Secant steps from the start: the derivative is the chord of the last two solves
        // (one brush solve a step; the channel is nearly linear in α).
        let mut prev_alpha = START_RAD;
        core::mem::swap(&mut self.model, &mut self.shifted);
        let mut alpha = (START_RAD * num / den).clamp(-limit, limit);
        if (alpha - prev_alpha).abs() < DERIVATIVE_STEP_RAD {
            alpha = prev_alpha + DERIVATIVE_STEP_RAD;
        }
        let mut iterations = 0;
        let (mut jj, mut fy, mut mz, mut dfy, mut rss, mut prev_fy);
        prev_fy = self.last_fy;
        loop {
            iterations += 1;
            let (f, m) = self.predict(channel, alpha, true)?;
            (fy, mz) = (f, m);
            let h = alpha - prev_alpha;
            dfy = (fy - prev_fy) / h;
            let (mut jr, mut j2, mut r2) = (0.0, 0.0, 0.0);
            for n in 1..=self.harmonics {
                let c = self.model[n];
                let j = ((c.0 - self.shifted[n].0) / h, (c.1 - self.shifted[n].1) / h);
                let r = (self.measured[n].0 - c.0, self.measured[n].1 - c.1);
                jr += j.0 * r.0 + j.1 * r.1;
                j2 += j.0 * j.0 + j.1 * j.1;
                r2 += r.0 * r.0 + r.1 * r.1;
            }
            jj = j2;
            rss = r2;
            if j2 <= 0.0 {
                return Err(Error::InvalidChoice {
                    name: "values",
                    reason: "the channel no longer changes with the slip angle: the patch \
                             slides whole",
                });
            }
            let step = jr / j2;
            let se = sqrt(rss / dof / j2);
            if step.abs() < (0.1 * se).max(1e-10) || iterations >= MAX_STEPS {
                // The last step is within a tenth of the standard error: take it, with
                // Fy and Mz to first order.
                alpha = (alpha + step).clamp(-limit, limit);
                fy += dfy * step;
                break;
            }
            core::mem::swap(&mut self.model, &mut self.shifted);
            (prev_alpha, prev_fy) = (alpha, fy);
            alpha = (alpha + step).clamp(-limit, limit);
            if alpha == prev_alpha {
                alpha += DERIVATIVE_STEP_RAD;
            }
        }
        let sigma = sqrt(rss / dof);
        let se = sigma / sqrt(jj);
        // Past saturation the channel hardly changes with α: a larger angle fits as well, and
        // the slip angle is only bounded below. Where most of the patch slides, the fit at a
        // much larger angle is compared with the estimate's: a residual within 3σ of it
        // (Δχ² < 9) leaves the slip angle unidentified.
        let identified = self.brush.sliding_share() < SATURATION_PROBE_SHARE || {
            let probe = alpha.signum() * limit.min((2.0 * alpha.abs()).max(alpha.abs() + 0.1));
            self.predict(channel, probe, true)?;
            let mut rss_probe = 0.0;
            for n in 1..=self.harmonics {
                let (m, x) = (self.model[n], self.measured[n]);
                rss_probe += (x.0 - m.0) * (x.0 - m.0) + (x.1 - m.1) * (x.1 - m.1);
            }
            rss_probe > rss + 9.0 * sigma * sigma
        };
        let out = LateralEstimate {
            slip_angle_rad: identified.then_some(alpha),
            slip_angle_se_rad: identified.then_some(se),
            fy_n: fy,
            fy_se_n: dfy.abs() * se,
            mz_nm: mz,
            rms: sigma,
            iterations,
        };
        for (name, v) in [
            ("slip_angle_rad", alpha),
            ("slip_angle_se_rad", se),
            ("fy_n", out.fy_n),
            ("fy_se_n", out.fy_se_n),
        ] {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    name,
                    value: v,
                    cause: "a lateral fit of extreme values",
                });
            }
        }
        Ok(out)
    }

    /// The channel's model harmonics at α into `model`, and `(Fy, Mz)`; the brush's
    /// stick-slip split from all adhering, or from the last solve's when `warm`.
    fn predict(&mut self, channel: LateralChannel, alpha: f64, warm: bool) -> Result<(f64, f64)> {
        let (fy, mz) = if warm {
            self.brush.stress_near(alpha)?
        } else {
            self.brush.stress_at(alpha)?
        };
        self.brush.harmonics(&mut self.ring);
        let r = self.radius;
        for (n, (o, h)) in self.model.iter_mut().zip(&self.ring).enumerate() {
            let n2 = (n * n) as f64;
            let (u, t) = (h[0], h[1]);
            *o = match channel {
                LateralChannel::StrainDiff { y_lat } => (
                    -2.0 * y_lat * (-n2 * u.0 / (r * r) - t.0 / r),
                    -2.0 * y_lat * (-n2 * u.1 / (r * r) - t.1 / r),
                ),
                LateralChannel::AccelY { y } => {
                    let w = self.omega * self.omega * n2;
                    (-w * (u.0 - y * t.0), -w * (u.1 - y * t.1))
                }
            };
        }
        Ok((fy, mz))
    }
}
