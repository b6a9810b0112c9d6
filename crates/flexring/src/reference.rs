//! The slow, obviously correct reference: eq. (15) as the paper writes it, a triple sum over
//! evaluation points, load points and modes, with every sine and cosine evaluated directly.
//!
//! It exists to check the fast path ([`crate::response`]) and to time it against (as RustFFT
//! keeps its naive `Dft`). Do not use it in production: it costs
//! `O(N_points · N_φ · N_modes)` trigonometric calls.

use crate::contact::Loads;
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::response::Point;

/// w, v and strain at `phi` \[rad\] and offset `y` \[m\] by direct summation of eq. (15) and
/// eq. (16) (with `n³ − n` and this crate's sign, see [`crate::response::ModalResponse`]):
///
/// ```text
/// θ = n(φ_0,i − φ + γ_n)
/// v = Σ_i Σ_n  A_n1 Q_v,i cos θ + A_n2 Q_w,i sin θ
/// w = Σ_i Σ_n  n (−A_n1 Q_v,i sin θ + A_n2 Q_w,i cos θ)
/// ε = −(y/R²) Σ_i Σ_n (n³ − n)(A_n1 Q_v,i sin θ − A_n2 Q_w,i cos θ)
/// ```
pub fn direct(basis: &ModalBasis, loads: &Loads, phi: f64, y: f64) -> Point {
    let r = basis.params().radius;
    let mut p = Point::default();
    for ((&phi0, &qw), &qv) in loads.phi().iter().zip(loads.q_w()).zip(loads.q_v()) {
        for c in basis.coefficients() {
            let n = c.n as f64;
            let theta = n * (phi0 - phi) + c.n_gamma_n;
            let (s, co) = (sin(theta), cos(theta));
            p.v += c.a_n1 * qv * co + c.a_n2 * qw * s;
            p.w += n * (-c.a_n1 * qv * s + c.a_n2 * qw * co);
            p.strain += -(y / (r * r)) * (n * n * n - n) * (c.a_n1 * qv * s - c.a_n2 * qw * co);
        }
    }
    p
}

/// [`direct`] at many angles, into the caller's buffers (each as long as `phi`; extra
/// entries are left alone).
pub fn direct_many(
    basis: &ModalBasis,
    loads: &Loads,
    phi: &[f64],
    y: f64,
    w: &mut [f64],
    v: &mut [f64],
    strain: &mut [f64],
) {
    for (j, &angle) in phi
        .iter()
        .enumerate()
        .take(w.len().min(v.len()).min(strain.len()))
    {
        let p = direct(basis, loads, angle, y);
        w[j] = p.w;
        v[j] = p.v;
        strain[j] = p.strain;
    }
}

#[cfg(feature = "std")]
pub use bench_case::ReferenceCase;

#[cfg(feature = "std")]
mod bench_case {
    use crate::response::GridEvaluator;
    use crate::{LoadCase, Model, ModelConfig, PatchSpec, Preset, Result};
    use alloc::vec;
    use alloc::vec::Vec;

    /// The speed reference case of BENCHMARKS.md, set up once: Table 2, 3000 N, no slip,
    /// distributed load, 100 load steps, 30 modes, w/v/strain at 360 grid points on the
    /// inner liner. The patch is the geometric one, solved at set-up, then held fixed, so
    /// [`ReferenceCase::run_fast`] times the load build, projection and evaluation only.
    #[derive(Debug)]
    pub struct ReferenceCase {
        /// The model.
        pub model: Model,
        /// The load case (with the patch fixed at the geometric half-angle).
        pub case: LoadCase,
        /// The grid evaluator (360 points).
        pub grid: GridEvaluator,
        /// Output buffers: w, v, strain.
        pub w: Vec<f64>,
        /// v \[m\].
        pub v: Vec<f64>,
        /// strain \[-\].
        pub strain: Vec<f64>,
        /// Sensor offset y = −h/2 \[m\].
        pub y: f64,
    }

    impl ReferenceCase {
        /// Number of evaluation points.
        pub const POINTS: usize = 360;

        /// Sets the case up (allocates).
        pub fn new() -> Result<ReferenceCase> {
            let params = Preset::Table2.params();
            let mut model = Model::new(&params, ModelConfig::default())?;
            let phi_r = model.geometric_patch(3000.0)?.phi_r;
            let case = LoadCase {
                patch: PatchSpec::HalfAngle(phi_r),
                ..LoadCase::default()
            };
            Ok(ReferenceCase {
                model,
                case,
                grid: GridEvaluator::new(Self::POINTS)?,
                w: vec![0.0; Self::POINTS],
                v: vec![0.0; Self::POINTS],
                strain: vec![0.0; Self::POINTS],
                y: -params.h / 2.0,
            })
        }

        /// The fast path: solve the load case and evaluate w, v, strain on the grid.
        pub fn run_fast(&mut self) -> Result<()> {
            self.model.solve(&self.case)?;
            self.grid.evaluate(
                self.model.response(),
                self.y,
                &mut self.w,
                &mut self.v,
                &mut self.strain,
            )
        }

        /// The direct triple sum of eq. (15) for the same outputs (after one solve for the
        /// loads).
        pub fn run_direct(&mut self) {
            let phi = self.grid.phi();
            super::direct_many(
                self.model.basis(),
                self.model.loads(),
                phi,
                self.y,
                &mut self.w,
                &mut self.v,
                &mut self.strain,
            );
        }

        /// The geometric patch solve at 3000 N.
        pub fn run_patch_solve(&mut self) -> Result<f64> {
            Ok(self.model.geometric_patch(self.case.fz_n)?.phi_r)
        }
    }
}
