//! The estimator's solve: the model's harmonics at trial loads, the residuals against the
//! measured ones, and the three-unknown Levenberg–Marquardt (ln Fz, slip, δ) with its
//! covariance.

use super::{Estimator, Fit, TABLE, Target};
use crate::contact::PatchSpec;
use crate::inverse::lm::StopReason;
use crate::linalg::{invert3, solve3};
use crate::math::{cos, sin};
use crate::sensor::{Placement, SensorKind};
use crate::{Error, LoadCase, LoadModel, Result, Summary};

impl Estimator {
    /// Solves the load case (Fz, slip) on the tabulated patch and puts the model's Fourier
    /// coefficients `d_n` of the signal ([`SensorKind::coefficient`]) into `target`'s buffer.
    pub(super) fn model_coefficients(
        &mut self,
        fz: f64,
        slip: f64,
        target: Target,
    ) -> Result<Summary> {
        let patch = match self.cfg.load {
            LoadModel::Unilateral => PatchSpec::Geometric,
            _ => PatchSpec::HalfAngle(self.patch_half_angle(fz)),
        };
        let s = self.model.solve(&LoadCase {
            fz_n: fz,
            slip: slip.clamp(-1.0, 1.0),
            load: self.cfg.load,
            patch,
        })?;
        let at = Placement {
            radius_m: self.params.radius,
            sensor_offset_m: self.y,
            omega_rad_per_s: self.speed / self.params.radius,
        };
        let (a, b) = self.model.response().coefficients();
        let out = match target {
            Target::Model => &mut self.model_d,
            Target::StepFz => &mut self.jac_fz,
            Target::StepSlip => &mut self.jac_slip,
        };
        let kind = self.cfg.kind;
        for (n, d) in out.iter_mut().enumerate().take(a.len()) {
            *d = kind.coefficient(0, n, a[n], b[n], &at);
        }
        if self.cfg.gravity && a.len() > 1 {
            gravity_terms(a, b, &at, &mut out[..a.len()]);
        }
        // The accelerometer's reading beyond first order, as the signal has it.
        if let Some(second) = self.second.as_mut() {
            for (d, c) in out
                .iter_mut()
                .zip(second.harmonics(a, b, &at, self.cfg.gravity))
            {
                d.0 += c.0;
                d.1 += c.1;
            }
        }
        Ok(s)
    }

    /// Residual vector of (d·e^{inδ}/2 vs C) into `res` (2M+1 values) from coefficients `d`.
    pub(super) fn residuals(
        d: &[(f64, f64)],
        meas: &[(f64, f64)],
        rot: &[(f64, f64)],
        res: &mut [f64],
    ) {
        res[0] = d[0].0 - meas[0].0;
        let s2 = core::f64::consts::SQRT_2;
        for n in 1..d.len() {
            let (dr, di) = d[n];
            let (c, s) = rot[n];
            let (zr, zi) = (0.5 * (dr * c - di * s), 0.5 * (dr * s + di * c));
            res[2 * n - 1] = s2 * (zr - meas[n].0);
            res[2 * n] = s2 * (zi - meas[n].1);
        }
    }

    pub(super) fn set_rotation(&mut self, delta: f64) {
        let (c1, s1) = (cos(delta), sin(delta));
        let (mut c, mut s) = (1.0, 0.0);
        for r in self.rot.iter_mut() {
            *r = (c, s);
            let cn = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = cn;
        }
    }

    /// Levenberg–Marquardt on (ln Fz, slip, δ) from `start`, against `self.meas`.
    pub(super) fn lm(&mut self, start: (f64, f64, f64)) -> Result<Fit> {
        let (lmin, lmax) = (self.ln_fz[0], self.ln_fz[TABLE - 1]);
        let m = self.cfg.modes + 1;
        let len = 2 * m - 1;
        let (mut lnf, mut slip, mut delta) = start;
        let mut res = [0.0f64; 2 * 256 + 1];
        let mut trial = [0.0f64; 2 * 256 + 1];
        if len > res.len() {
            return Err(Error::InvalidInput {
                name: "modes",
                value: self.cfg.modes as f64,
                reason: "the estimator compares at most 256 harmonics",
            });
        }
        let cost_of = |res: &[f64]| res.iter().map(|x| x * x).sum::<f64>();
        self.set_rotation(delta);
        self.model_coefficients(libm::exp(lnf), slip, Target::Model)?;
        Self::residuals(&self.model_d, &self.meas, &self.rot, &mut res[..len]);
        let mut cost = cost_of(&res[..len]);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut stop = None;
        let mut jtj = [[0.0f64; 3]; 3];
        // Steps: the brush stress switches from adhesion to sliding cell by cell, so the slip
        // step spans several such kinks.
        let (hf, hs) = (1e-5, 1e-4);
        let mut jac = [[0.0f64; 2 * 256 + 1]; 3];
        while iterations < 30 {
            iterations += 1;
            // Jacobian: forward differences in ln Fz and slip, analytic in δ.
            self.model_coefficients(libm::exp(lnf + hf), slip, Target::StepFz)?;
            self.model_coefficients(libm::exp(lnf), slip + hs, Target::StepSlip)?;
            let (mut rf, mut rs) = ([0.0f64; 2 * 256 + 1], [0.0f64; 2 * 256 + 1]);
            Self::residuals(&self.jac_fz, &self.meas, &self.rot, &mut rf[..len]);
            Self::residuals(&self.jac_slip, &self.meas, &self.rot, &mut rs[..len]);
            for i in 0..len {
                jac[0][i] = (rf[i] - res[i]) / hf;
                jac[1][i] = (rs[i] - res[i]) / hs;
            }
            // ∂/∂δ of √w (d e^{inδ}/2): i n times it.
            jac[2][0] = 0.0;
            for k in 1..m {
                let (zr, zi) = (
                    res[2 * k - 1] + core::f64::consts::SQRT_2 * self.meas[k].0,
                    res[2 * k] + core::f64::consts::SQRT_2 * self.meas[k].1,
                );
                jac[2][2 * k - 1] = -(k as f64) * zi;
                jac[2][2 * k] = (k as f64) * zr;
            }
            let mut g = [0.0f64; 3];
            for a in 0..3 {
                g[a] = (0..len).map(|i| jac[a][i] * res[i]).sum();
                for b in 0..3 {
                    jtj[a][b] = (0..len).map(|i| jac[a][i] * jac[b][i]).sum();
                }
            }
            let mut accepted = false;
            for _ in 0..12 {
                let mut a = jtj;
                for k in 0..3 {
                    a[k][k] += lambda * jtj[k][k].max(1e-30);
                }
                let Some(step) = solve3(a, [-g[0], -g[1], -g[2]]) else {
                    lambda *= 4.0;
                    continue;
                };
                // The decrease the linearised model promises; below the noise floor no step
                // is worth a trial.
                let mut pred = 0.0;
                for a in 0..3 {
                    pred -= g[a] * step[a];
                    for b in 0..3 {
                        pred -= 0.5 * step[a] * jtj[a][b] * step[b];
                    }
                }
                if pred < self.cost_tol {
                    // No step can win more than the noise floor: converged in the cost.
                    stop = Some(StopReason::CostChange);
                    break;
                }
                let (tl, ts, td) = (
                    (lnf + step[0]).clamp(lmin, lmax),
                    (slip + step[1]).clamp(-1.0, 1.0),
                    delta + step[2],
                );
                self.set_rotation(td);
                self.model_coefficients(libm::exp(tl), ts, Target::Model)?;
                Self::residuals(&self.model_d, &self.meas, &self.rot, &mut trial[..len]);
                let tc = cost_of(&trial[..len]);
                if tc <= cost {
                    let small =
                        (step[0].abs() < 1e-5) && (step[1].abs() < 1e-5) && (step[2].abs() < 1e-6);
                    let gain = cost - tc;
                    let rel = gain / cost.max(1e-300);
                    lnf = tl;
                    slip = ts;
                    delta = td;
                    res[..len].copy_from_slice(&trial[..len]);
                    cost = tc;
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    if small {
                        stop = Some(StopReason::StepSize);
                    } else if rel < 1e-6 || gain < self.cost_tol {
                        stop = Some(StopReason::CostChange);
                    }
                    break;
                }
                lambda *= 4.0;
            }
            if !accepted {
                // No step lowers the cost: at the minimum to working precision (or the
                // promised decrease was below the noise floor, set above).
                self.set_rotation(delta);
                stop.get_or_insert(StopReason::NoDescent);
            }
            if stop.is_some() {
                break;
            }
        }
        Ok(Fit {
            lnf,
            slip,
            delta,
            cost,
            iterations,
            stop: stop.unwrap_or(StopReason::IterationLimit),
            jtj,
        })
    }
}

/// Adds the accelerometer's gravity reading to the coefficients `d` (`y = Re Σ d_k e^{ikφ}`)
/// of a radial reading, to first order in the section's tilt β
/// ([`crate::sensor::SensorKind::readings`]):
///
/// ```text
/// g cos(φ + β) ≈ g cos φ − g β sin φ,    β = Re Σ β_n e^{inφ}
/// ```
///
/// (`g` \[m/s²\]; `β_n` the tilt's coefficients \[rad\], the accelerometer's field 2 of
/// [`crate::sensor::SensorKind::field_coefficient`], the sampler's own). With the two-sided
/// spectrum `c_0 = β_0`, `c_{±n} = β_n/2, β̄_n/2`, multiplying by `sin φ` gives
/// `c'_k = (c_{k−1} − c_{k+1}) / 2i`, so `d_k −= g · 2c'_k` (`c'_0` for k = 0) and
/// `d_1 += g`. The last harmonic misses its `c_{M+1}` (beyond the compared band).
fn gravity_terms(a: &[f64], b: &[f64], at: &Placement, d: &mut [(f64, f64)]) {
    let g = crate::sensor::STANDARD_GRAVITY;
    let m = a.len();
    let beta = |j: usize| -> (f64, f64) {
        if j < m {
            SensorKind::Accelerometer.field_coefficient(2, j, a[j], b[j], at)
        } else {
            (0.0, 0.0)
        }
    };
    let c = |j: isize| -> (f64, f64) {
        let (x, y) = beta(j.unsigned_abs());
        match j {
            0 => (x, y),
            j if j > 0 => (0.5 * x, 0.5 * y),
            _ => (0.5 * x, -0.5 * y),
        }
    };
    for (k, dk) in d.iter_mut().enumerate() {
        let (p, q) = (c(k as isize - 1), c(k as isize + 1));
        let (dr, di) = (p.0 - q.0, p.1 - q.1);
        // 2c'_k = −i (c_{k−1} − c_{k+1}); c'_0 for k = 0.
        let half = if k == 0 { 0.5 } else { 1.0 };
        dk.0 -= g * half * di;
        dk.1 -= g * half * (-dr);
    }
    d[1].0 += g;
}

/// `(JᵀJ)⁻¹` for (ln Fz, slip, δ). In full sliding the loads do not depend on slip (its
/// column vanishes): the slip then has an infinite variance, and the others come from the
/// (ln Fz, δ) block.
pub(super) fn covariance(jtj: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let scale = jtj[0][0].max(jtj[2][2]).max(1e-300);
    if jtj[1][1] > 1e-10 * scale
        && let Some(c) = invert3(jtj)
        && c[1][1] > 0.0
    {
        return c;
    }
    let (a, b, d) = (jtj[0][0], jtj[0][2], jtj[2][2]);
    let det = a * d - b * b;
    let mut c = [[0.0; 3]; 3];
    if det > 0.0 {
        c[0][0] = d / det;
        c[0][2] = -b / det;
        c[2][0] = -b / det;
        c[2][2] = a / det;
    } else {
        c[0][0] = f64::INFINITY;
        c[2][2] = f64::INFINITY;
    }
    c[1][1] = f64::INFINITY;
    c
}
