//! The influence kernel of the contact grid: the penetration at grid point i removed by a
//! unit vertical pressure at grid point j, made once per tire (plan once, solve many).

#[cfg(feature = "std")]
use super::FFT_POINTS;
use super::{CONTACT_STEP_RAD, N, RIGID_FRACTION};
use crate::contact::Loads;
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::response::ModalResponse;
use crate::{Error, Params, Result, Tread};
use alloc::vec;
use alloc::vec::Vec;

/// Cells of the flat periodic layer the tread's compression kernel is summed over
/// ([`crate::tread::compression_kernel`]): 1024 cells of 1.5 mm, some 200 tread
/// thicknesses.
const LAYER_PERIOD: usize = 1024;

/// The kernel and the grid's geometry.
///
/// ```text
/// A_ij = (Δφ / cos φ_j)(G_w(i−j) cos φ_i − G_v(i−j) sin φ_i) + T(|i−j|)
/// ```
///
/// `G_w`, `G_v`: the radial and tangential displacement of the road face under a unit outward
/// radial line load at φ = 0 (through the tread basis, [`crate::tread::set_ring_basis`]):
/// the belt's w, and its v plus the rotation β = (v − ∂w/∂φ)/R of its cross-section times the
/// face's offset `t' = h/2 + t_t` from the belt's mid-surface (0 for a Winkler tread); `T`: the
/// tread's compression per unit pressure, `1/k_t` on the diagonal for a Winkler tread, the
/// layer's Toeplitz kernel `(R/(b R_f)) κ(|i−j|)` for the layer (a pressure q per unit arc of
/// the belt is `q R/(b R_f)` \[Pa\] on the face of radius R_f).
#[derive(Debug, Clone)]
pub(super) struct Kernel {
    pub valid: bool,
    /// `G_w((k − (N−1))Δφ)`, k = 0..2N−1.
    pub g_w: Vec<f64>,
    /// `G_v((k − (N−1))Δφ)`.
    pub g_v: Vec<f64>,
    /// The tread's compression at |i − j| per unit pressure at j.
    pub tread: Vec<f64>,
    pub phi: Vec<f64>,
    pub cos: Vec<f64>,
    pub sin: Vec<f64>,
    /// Δφ / cos φ_j: the line load per unit vertical pressure.
    pub load_per_q: Vec<f64>,
    /// `−R_f(1 − cos φ_i)`: the undeformed road face's height above the road at δ = 0.
    pub gap0: Vec<f64>,
    // Scratch of the build.
    loads: Loads,
    response: Option<ModalResponse>,
    #[cfg(feature = "std")]
    grid: Option<crate::response::GridEvaluator>,
    #[cfg(feature = "std")]
    grid_w: Vec<f64>,
    #[cfg(feature = "std")]
    grid_v: Vec<f64>,
    grid_s: Vec<f64>,
    #[cfg_attr(feature = "std", allow(dead_code))]
    kernel_phi: Vec<f64>,
    layer: Vec<f64>,
    layer_scratch: Vec<f64>,
    /// The tread the layer kernel was made for: (e_t, nu_t, t_t, face cell width).
    layer_key: [f64; 4],
}

impl Kernel {
    pub fn new() -> Kernel {
        let phi: Vec<f64> = (0..N)
            .map(|i| (i as f64 + 0.5 - 0.5 * N as f64) * CONTACT_STEP_RAD)
            .collect();
        let kn = 2 * N - 1;
        Kernel {
            valid: false,
            g_w: vec![0.0; kn],
            g_v: vec![0.0; kn],
            tread: vec![0.0; N],
            cos: phi.iter().map(|p| cos(*p)).collect(),
            sin: phi.iter().map(|p| sin(*p)).collect(),
            load_per_q: phi.iter().map(|p| CONTACT_STEP_RAD / cos(*p)).collect(),
            gap0: vec![0.0; N],
            phi,
            loads: Loads::new(1).expect("one load step"),
            response: None,
            #[cfg(feature = "std")]
            grid: None,
            #[cfg(feature = "std")]
            grid_w: Vec::new(),
            #[cfg(feature = "std")]
            grid_v: Vec::new(),
            grid_s: Vec::new(),
            kernel_phi: (0..kn)
                .map(|k| (k as f64 - (N - 1) as f64) * CONTACT_STEP_RAD)
                .collect(),
            layer: vec![0.0; N],
            layer_scratch: vec![0.0; LAYER_PERIOD],
            layer_key: [f64::NAN; 4],
        }
    }

    /// Makes the buffers for a basis of `modes` modes (allocates; nothing when they are
    /// there already).
    pub fn prepare(&mut self, basis: &ModalBasis) -> Result<()> {
        let modes = basis.modes();
        if self.response.as_ref().is_none_or(|r| r.modes() != modes) {
            self.response = Some(ModalResponse::new(basis, 1));
        }
        #[cfg(feature = "std")]
        {
            // The circle at the contact step, times m so that 4M < points (the evaluator's
            // fast path, exact for M modes).
            let points = FFT_POINTS * (4 * modes + 1).div_ceil(FFT_POINTS);
            if self.grid.as_ref().is_none_or(|g| g.len() != points) {
                self.grid = Some(crate::response::GridEvaluator::new(points)?);
                self.grid_w = vec![0.0; points];
                self.grid_v = vec![0.0; points];
                self.grid_s = vec![0.0; points];
            }
        }
        #[cfg(not(feature = "std"))]
        if self.grid_s.len() != self.kernel_phi.len() {
            self.grid_s = vec![0.0; self.kernel_phi.len()];
        }
        Ok(())
    }

    /// `A_ij` (type docs).
    #[inline]
    pub fn a(&self, i: usize, j: usize) -> f64 {
        self.ring(i, j) + self.tread[i.abs_diff(j)]
    }

    /// The ring's part of `A_ij`.
    #[inline]
    pub fn ring(&self, i: usize, j: usize) -> f64 {
        let d = i + N - 1 - j;
        self.load_per_q[j] * (self.g_w[d] * self.cos[i] - self.g_v[d] * self.sin[i])
    }

    /// Builds the kernel for the tread basis `basis` (made by
    /// [`crate::tread::set_ring_basis`] from `params`) and the tread of `params`.
    /// Allocation-free after [`Kernel::prepare`].
    pub fn build(&mut self, basis: &ModalBasis, params: &Params) -> Result<()> {
        self.prepare_check(basis)?;
        let r = params.radius;
        // A unit outward radial line load at φ = 0: fill_concentrated puts Q_w = −Fz/R.
        self.loads.fill_concentrated(params, -r, 0.0);
        let response = self.response.as_mut().expect("prepared");
        response.project(basis, &self.loads)?;
        #[cfg(feature = "std")]
        {
            let grid = self.grid.as_mut().expect("prepared");
            grid.evaluate(
                response,
                0.0,
                &mut self.grid_w,
                &mut self.grid_v,
                &mut self.grid_s,
            )?;
            // The grid is φ_j = −π + 2πj/P at the contact step (P a multiple of FFT_POINTS):
            // kΔφ is the point P/2 + k·(P/FFT_POINTS).
            let points = self.grid_w.len();
            let stride = points / FFT_POINTS;
            let at = |k: usize| {
                let j = (points / 2) as isize + (k as isize - (N - 1) as isize) * stride as isize;
                j.rem_euclid(points as isize) as usize
            };
            for (k, (gw, gv)) in self.g_w.iter_mut().zip(self.g_v.iter_mut()).enumerate() {
                *gw = self.grid_w[at(k)];
                *gv = self.grid_v[at(k)];
            }
            // The face's offset times the rotation: β = Σ (1 − n²)/R P_n, the "v" of the
            // coefficients so scaled.
            let offset = super::face_offset(params);
            if offset != 0.0 {
                response.scale_modes(|n| (1.0 - (n * n) as f64) / r);
                grid.evaluate(
                    response,
                    0.0,
                    &mut self.grid_w,
                    &mut self.grid_v,
                    &mut self.grid_s,
                )?;
                for (k, gv) in self.g_v.iter_mut().enumerate() {
                    *gv += offset * self.grid_v[at(k)];
                }
            }
        }
        #[cfg(not(feature = "std"))]
        {
            response.evaluate(
                &self.kernel_phi,
                0.0,
                &mut self.g_w,
                &mut self.g_v,
                &mut self.grid_s,
            )?;
            let offset = super::face_offset(params);
            if offset != 0.0 {
                // β as above, by the direct series.
                let mut beta = [0.0; 1];
                for (k, phi) in self.kernel_phi.iter().enumerate() {
                    response.evaluate_series(
                        &[*phi],
                        |n| ((1.0 - (n * n) as f64) / r, 0.0),
                        0.0,
                        &mut beta,
                    )?;
                    self.g_v[k] += offset * beta[0];
                }
            }
        }
        // The road face's height above the road at δ = 0: −R_f(1 − cos φ).
        let rf = r + super::face_offset(params);
        for i in 0..N {
            self.gap0[i] = -rf * (1.0 - self.cos[i]);
        }
        self.tread.fill(0.0);
        match params.tread() {
            Tread::Winkler(k_t) if k_t.is_finite() => self.tread[0] = 1.0 / k_t,
            // A rigid road (k_t = inf) makes the contact a first-kind integral equation: the
            // ring's smooth kernel leaves A singular to working precision at the grid's
            // resolution. It is solved as the limit of a tread whose compliance is 10⁻⁶ of the
            // ring's own compliance under a point load (A_ii).
            Tread::Winkler(_) => self.tread[0] = RIGID_FRACTION * self.ring(N / 2, N / 2),
            Tread::Layer { e_t, nu_t, t_t } => {
                let rf = crate::tread::face_radius(params);
                let dx = rf * CONTACT_STEP_RAD;
                let key = [e_t, nu_t, t_t, dx];
                if key != self.layer_key {
                    crate::tread::compression_kernel(
                        dx,
                        t_t,
                        e_t,
                        nu_t,
                        &mut self.layer,
                        &mut self.layer_scratch,
                    );
                    self.layer_key = key;
                }
                let to_pa = r / (params.b * rf);
                for (t, l) in self.tread.iter_mut().zip(&self.layer) {
                    *t = to_pa * l;
                }
            }
        }
        let finite = self
            .g_w
            .iter()
            .chain(&self.g_v)
            .chain(&self.tread)
            .all(|v| v.is_finite());
        if !finite {
            return Err(Error::InvalidInput {
                name: "contact kernel",
                value: f64::NAN,
                reason: "the ring's response to a unit load is not finite: the parameters are out of the model's range",
            });
        }
        self.valid = true;
        Ok(())
    }

    fn prepare_check(&self, basis: &ModalBasis) -> Result<()> {
        let ok = self
            .response
            .as_ref()
            .is_some_and(|r| r.modes() == basis.modes());
        if ok {
            Ok(())
        } else {
            Err(Error::BufferLength {
                name: "contact kernel modes",
                expected: basis.modes(),
                got: self.response.as_ref().map_or(0, |r| r.modes()),
            })
        }
    }
}
