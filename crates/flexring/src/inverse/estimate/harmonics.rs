//! The estimator's harmonics from outside the solve, for the tracking layer
//! ([`crate::inverse::stream`] with tracked keys): the measured harmonics of the last
//! revolution and the model's at any load, in the layout of the solver's residuals (the
//! mean `C_0`, then `√2·Re`, `√2·Im` of each harmonic n = 1..M, so that the squared sum is the
//! mean squared misfit, Parseval).

use super::{Estimator, Target};
use crate::{Error, Result};

impl Estimator {
    /// The length of a harmonics vector: `2M + 1`.
    pub fn harmonics_len(&self) -> usize {
        2 * self.cfg.modes + 1
    }

    /// The measured harmonics of the last revolution estimated, into `out`
    /// ([`Estimator::harmonics_len`] values).
    pub fn measured_harmonics(&self, out: &mut [f64]) -> Result<()> {
        self.check_len(out.len())?;
        let s2 = core::f64::consts::SQRT_2;
        out[0] = self.meas[0].0;
        for n in 1..=self.cfg.modes {
            out[2 * n - 1] = s2 * self.meas[n].0;
            out[2 * n] = s2 * self.meas[n].1;
        }
        Ok(())
    }

    /// The model's harmonics at the load `fz_n` \[N\], `slip`, the offset `offset_rad` (the
    /// estimate's) and the rolling speed `speed_mps` \[m/s\], into `out`
    /// ([`Estimator::harmonics_len`] values). One load case (1-3 µs); allocates nothing.
    pub fn model_harmonics(
        &mut self,
        fz_n: f64,
        slip: f64,
        offset_rad: f64,
        speed_mps: f64,
        out: &mut [f64],
    ) -> Result<()> {
        self.check_len(out.len())?;
        self.speed = speed_mps;
        // The model leaves the last estimate's case.
        self.solved = None;
        self.model_coefficients(fz_n, slip, Target::Model)?;
        self.set_rotation(offset_rad);
        let s2 = core::f64::consts::SQRT_2;
        out[0] = self.model_d[0].0;
        for n in 1..=self.cfg.modes {
            let (dr, di) = self.model_d[n];
            let (c, s) = self.rot[n];
            out[2 * n - 1] = s2 * 0.5 * (dr * c - di * s);
            out[2 * n] = s2 * 0.5 * (dr * s + di * c);
        }
        Ok(())
    }

    /// The model's harmonics at the last estimate, into `m0`, and their derivatives with
    /// respect to ln Fz, the slip and the offset \[rad\], into `ju` (row-major, 3 per
    /// harmonic): what the estimate's report left in the estimator (its forward steps of
    /// `REPORT_STEP` = 1e-5; the offset's analytic, `∂/∂δ` of `d e^{inδ}` being `in` times
    /// it), so no model is solved. Valid right after [`Estimator::estimate_with_noise`]
    /// returned an estimate.
    pub fn solution_harmonics(&self, m0: &mut [f64], ju: &mut [f64]) -> Result<()> {
        self.check_len(m0.len())?;
        if ju.len() != 3 * m0.len() {
            return Err(Error::BufferLength {
                name: "harmonics jacobian",
                expected: 3 * m0.len(),
                got: ju.len(),
            });
        }
        let s2 = core::f64::consts::SQRT_2;
        let h = super::REPORT_STEP;
        let rotated = |d: (f64, f64), n: usize| {
            let (c, s) = self.rot[n];
            (
                s2 * 0.5 * (d.0 * c - d.1 * s),
                s2 * 0.5 * (d.0 * s + d.1 * c),
            )
        };
        m0[0] = self.model_d[0].0;
        ju[0] = (self.jac_fz[0].0 - self.model_d[0].0) / h;
        ju[1] = (self.jac_slip[0].0 - self.model_d[0].0) / h;
        ju[2] = 0.0;
        for n in 1..=self.cfg.modes {
            let (r0, i0) = rotated(self.model_d[n], n);
            let (rf, i_f) = rotated(self.jac_fz[n], n);
            let (rs, is) = rotated(self.jac_slip[n], n);
            let (a, b) = (2 * n - 1, 2 * n);
            m0[a] = r0;
            m0[b] = i0;
            ju[3 * a] = (rf - r0) / h;
            ju[3 * b] = (i_f - i0) / h;
            ju[3 * a + 1] = (rs - r0) / h;
            ju[3 * b + 1] = (is - i0) / h;
            ju[3 * a + 2] = -(n as f64) * i0;
            ju[3 * b + 2] = (n as f64) * r0;
        }
        Ok(())
    }

    /// The load points in contact of the model at `fz_n` \[N\], free rolling (what a
    /// lateral brush on the estimator's patches is sized by: the largest at the load
    /// range's top). Solves the model (forgets [`Estimator::solved`]); allocates nothing.
    pub fn patch_points_at(&mut self, fz_n: f64) -> Result<usize> {
        self.solved = None;
        self.model_coefficients(fz_n, 0.0, Target::Model)?;
        Ok(self.model.loads().points_in_contact())
    }

    fn check_len(&self, got: usize) -> Result<()> {
        if got != self.harmonics_len() {
            return Err(Error::BufferLength {
                name: "harmonics",
                expected: self.harmonics_len(),
                got,
            });
        }
        Ok(())
    }

    /// The tire the estimator was made for (with its current pressure).
    pub fn params(&self) -> &crate::Params {
        &self.params
    }

    /// The estimator's set-up.
    pub fn config(&self) -> &super::EstimatorConfig {
        &self.cfg
    }
}
