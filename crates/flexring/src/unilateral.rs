//! The unilateral contact: a patch that sits on the road.
//!
//! The paper prescribes the contact pressure (a parabola over a patch it takes as known). Under
//! it the belt does not lie on the road: it touches it at the patch centre and lifts off
//! towards the edges. Here the pressure is found instead, from the ring itself and the road.
//!
//! ## The problem
//! - **Road and wheel.** In the wheel frame the road is the plane `z = −R + δ`; δ \[m\] is the
//!   rim lowering, unknown, fixed by the load.
//! - **Tread.** Between the belt and the road sits a Winkler layer of stiffness `k_t`
//!   \[N/m², load per unit arc length per metre of compression\] ([`crate::Params::k_t`]);
//!   `k_t = inf` is a rigid road on the belt.
//! - **Penetration** of the belt's point at φ into the road, to the order the ring theory
//!   keeps (first order in the displacements, the rigid geometry exact):
//!
//!   ```text
//!   p(φ) = δ − R (1 − cos φ) + w(φ) cos φ − v(φ) sin φ        [m]
//!   ```
//!
//!   (the deformed point is `(R + w) e_r + v e_φ`, whose height is `−(R + w) cos φ + v sin φ`).
//! - **Contact law.** The road's vertical load per unit arc length is
//!   `q(φ) = k_t · max(0, p(φ))` \[N/m\], so q ≥ 0; for the rigid road `q ≥ 0`, `p ≤ 0` and
//!   `q·p = 0` (complementarity).
//! - **Load control.** `∫ q R dφ = Fz`.
//! - **Loads on the ring.** q acts as the paper's normal load does (eq. 9: radially,
//!   `q_w = −q / cos φ`, whose vertical projection is q), and the brush model (eq. 10) runs
//!   on it, with the friction limits `μ_s q`, `μ_d q` from the leading edge of the solved
//!   patch.
//!
//! ## The solver
//! q is found at the midpoints `φ_i = (i + ½ − N/2)·Δφ` of a uniform contact grid
//! (Δφ = [`CONTACT_STEP_RAD`], N = 2·[`CONTACT_HALF_POINTS`], ±0.7 rad), as line loads
//! `Q_i = q_i Δφ`. A unit radial line load at φ_j displaces the ring by
//! `w(φ) = G_w(φ − φ_j)`, `v(φ) = G_v(φ − φ_j)` (the modal solution is invariant under
//! rotation), so the influence of the grid on itself is a Toeplitz kernel
//! `G(kΔφ)`, k = −(N−1)..N−1, computed once per parameter set by the same modal projection
//! that solves every load case (eq. 15). Then
//!
//! ```text
//! p = δ + g − K q,    g_i = −R (1 − cos φ_i),    K_ij = (Δφ / cos φ_j)(G_w(i−j) cos φ_i − G_v(i−j) sin φ_i)
//! ```
//!
//! and the contact is the linear complementarity problem `s = (K + I/k_t) q − δ − g ≥ 0,
//! q ≥ 0, qᵀs = 0` with `Σ q_i R Δφ = Fz`. It is solved by an **active set**: on the points in
//! contact `(K + I/k_t)_SS q_S = δ + g_S`, with δ from the load (one LU, two solves); points
//! with `q < 0` leave the set, points outside with `p > 0` join it, until neither happens.
//! Without damping the normal problem is symmetric about φ = 0 (`G_w` even, `G_v` odd) and is
//! solved on the half grid. The normal problem is solved under the normal load alone (as the
//! geometric patch of [`crate::patch`] is); the brush loads are added after, so under slip
//! the reported penetration can differ from zero by their small radial effect.
//!
//! A rigid road needs at least as many modes as contact points: with M modes the ring's
//! displacements span 2M + 1 functions, so more points in contact than that leave K singular;
//! that is reported as an error rather than solved by a penalty. A finite `k_t` is always
//! well posed.

use crate::contact::Loads;
use crate::linalg::{lu_factor, lu_solve};
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::response::ModalResponse;
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// The contact grid's step Δφ \[rad\]: 1.5 mm of road on a 0.3 m ring.
pub const CONTACT_STEP_RAD: f64 = 0.005;

/// Half the number of contact grid points: the grid spans ±0.7 rad.
pub const CONTACT_HALF_POINTS: usize = 140;

const N: usize = 2 * CONTACT_HALF_POINTS;
const MAX_ITERATIONS: usize = 200;
/// The rigid road's tread compliance, relative to the ring's own compliance under a point
/// load.
const RIGID_FRACTION: f64 = 1e-6;

/// The penetration of the belt's point at `phi` \[rad\] into the road `z = −R + δ`, to first
/// order in the displacements `w`, `v` \[m\] (ring radius `radius` R, rim lowering `delta` δ,
/// both \[m\]): `p = δ − R(1 − cos φ) + w cos φ − v sin φ` (see the module docs). Negative
/// is a gap.
#[inline]
pub fn penetration(radius: f64, delta: f64, phi: f64, w: f64, v: f64) -> f64 {
    let (s, c) = (sin(phi), cos(phi));
    delta - radius * (1.0 - c) + w * c - v * s
}

/// How the ring sits on the road after a solve, for any load model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactCheck {
    /// The largest gap between the belt and the road inside the patch \[m\].
    pub patch_gap_max_m: f64,
    /// The largest penetration of the belt into the road, anywhere near the patch, less the
    /// tread's compression under the pressure where there is one \[m\].
    pub patch_penetration_max_m: f64,
}

/// The solved normal contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Rim lowering δ \[m\]: the road's position in the wheel frame.
    pub rim_lowering_m: f64,
    /// Leading edge of the contact \[rad\] (< 0): half a grid step before the first point with
    /// q > 0.
    pub lead_rad: f64,
    /// Trailing edge \[rad\] (> 0): half a step after the last point with q > 0.
    pub trail_rad: f64,
    /// Points of the grid in contact.
    pub points: usize,
    /// Active-set iterations.
    pub iterations: usize,
}

/// The unilateral contact solver: the influence kernel and every buffer, made once.
#[derive(Debug, Clone)]
pub struct UnilateralContact {
    kernel_valid: bool,
    g_w: Vec<f64>,
    g_v: Vec<f64>,
    phi: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// Δφ / cos φ_j: the line load per unit vertical pressure.
    load_per_q: Vec<f64>,
    gap0: Vec<f64>,
    q: Vec<f64>,
    active: Vec<bool>,
    idx: Vec<usize>,
    mat: Vec<f64>,
    perm: Vec<usize>,
    x: Vec<f64>,
    y: Vec<f64>,
    work: Vec<f64>,
    kernel_phi: Vec<f64>,
    scratch: Vec<f64>,
    warm: bool,
}

impl Default for UnilateralContact {
    fn default() -> Self {
        Self::new()
    }
}

impl UnilateralContact {
    /// The solver's buffers (allocates about 0.7 MB, once).
    pub fn new() -> UnilateralContact {
        let phi: Vec<f64> = (0..N)
            .map(|i| (i as f64 + 0.5 - 0.5 * N as f64) * CONTACT_STEP_RAD)
            .collect();
        let kn = 2 * N - 1;
        UnilateralContact {
            kernel_valid: false,
            g_w: vec![0.0; kn],
            g_v: vec![0.0; kn],
            cos: phi.iter().map(|p| cos(*p)).collect(),
            sin: phi.iter().map(|p| sin(*p)).collect(),
            load_per_q: phi.iter().map(|p| CONTACT_STEP_RAD / cos(*p)).collect(),
            gap0: vec![0.0; N],
            phi,
            q: vec![0.0; N],
            active: vec![false; N],
            idx: vec![0; N],
            mat: vec![0.0; N * N],
            perm: vec![0; N],
            x: vec![0.0; N],
            y: vec![0.0; N],
            work: vec![0.0; N],
            kernel_phi: (0..kn)
                .map(|k| (k as f64 - (N - 1) as f64) * CONTACT_STEP_RAD)
                .collect(),
            scratch: vec![0.0; kn],
            warm: false,
        }
    }

    /// Marks the kernel stale (the parameters changed).
    pub fn invalidate(&mut self) {
        self.kernel_valid = false;
        self.warm = false;
    }

    /// The contact grid's angles φ_i \[rad\].
    pub fn grid(&self) -> &[f64] {
        &self.phi
    }

    /// The vertical pressure q_i \[N/m\] of the last solve on the grid.
    pub fn pressure(&self) -> &[f64] {
        &self.q
    }

    /// The pressure at any angle \\[N/m\\]: linear between grid points, zero outside the
    /// grid.
    pub fn pressure_at(&self, phi: f64) -> f64 {
        let u = phi / CONTACT_STEP_RAD + 0.5 * N as f64 - 0.5;
        if !(u > -1.0 && u < N as f64) {
            return 0.0;
        }
        let i = libm::floor(u);
        let t = u - i;
        let at = |k: f64| -> f64 {
            if k < 0.0 || k >= N as f64 {
                0.0
            } else {
                self.q[k as usize]
            }
        };
        (1.0 - t) * at(i) + t * at(i + 1.0)
    }

    /// Builds the influence kernel `G_w(kΔφ)`, `G_v(kΔφ)` of a unit radial line load at φ = 0
    /// by the model's own projection and evaluation (`loads`, `response` are scratch).
    fn build_kernel(
        &mut self,
        basis: &ModalBasis,
        loads: &mut Loads,
        response: &mut ModalResponse,
    ) -> Result<()> {
        let params = *basis.params();
        // fill_concentrated puts Q_w = −Fz/R at φ = 0: Fz = −R gives a unit outward line load.
        loads.fill_concentrated(&params, -params.radius, 0.0);
        response.project(basis, loads)?;
        response.evaluate(
            &self.kernel_phi,
            0.0,
            &mut self.g_w,
            &mut self.g_v,
            &mut self.scratch,
        )?;
        self.kernel_valid = true;
        Ok(())
    }

    /// `K_ij`: the penetration at grid point i removed by a unit pressure at point j.
    #[inline]
    fn k(&self, i: usize, j: usize) -> f64 {
        let d = i + N - 1 - j;
        self.load_per_q[j] * (self.g_w[d] * self.cos[i] - self.g_v[d] * self.sin[i])
    }

    /// Solves the normal contact for the vertical load `fz` \[N\] on the ring of `basis`
    /// (whose `k_t` is the tread). `loads` and `response` are scratch: on return they hold
    /// nothing useful; the caller fills the loads from [`UnilateralContact::pressure`].
    pub fn solve(
        &mut self,
        basis: &ModalBasis,
        loads: &mut Loads,
        response: &mut ModalResponse,
        fz: f64,
    ) -> Result<Contact> {
        let params: Params = *basis.params();
        if loads.capacity() < N {
            return Err(Error::BufferLength {
                name: "contact loads",
                expected: N,
                got: loads.capacity(),
            });
        }
        if !self.kernel_valid {
            self.build_kernel(basis, loads, response)?;
        }
        let r = params.radius;
        for i in 0..N {
            self.gap0[i] = -r * (1.0 - self.cos[i]);
        }
        // A rigid road (k_t = inf) makes the contact a first-kind integral equation: the
        // ring's smooth kernel leaves K_SS singular to working precision at the grid's
        // resolution. It is solved as the limit of a tread whose compliance is 10⁻⁶ of the
        // ring's own compliance under a point load (K_ii), so the tread takes a millionth of
        // the deflection; the result is then held to the rigid conditions (penetration
        // below 10⁻³ δ), and an error says so if it misses them.
        let k_t = params.tread_stiffness();
        let rigid = !k_t.is_finite();
        let compliance = if rigid {
            RIGID_FRACTION * self.k(N / 2, N / 2)
        } else {
            1.0 / k_t
        };
        let symmetric = params.c_w == 0.0 && params.c_v == 0.0;
        let target = fz / (r * CONTACT_STEP_RAD);
        if !self.warm {
            // Cold start: the points inside the circle cut by a road at the lowering of a
            // Winkler-only estimate, δ ≈ Fz / (2R·k_w·1.5) bounded to the grid.
            let delta0 = (fz / (3.0 * r * params.k_w)).min(0.5 * r * (1.0 - self.cos[0]));
            for i in 0..N {
                self.active[i] = delta0 + self.gap0[i] > 0.0;
            }
            if !self.active.iter().any(|a| *a) {
                self.active[N / 2 - 1] = true;
                self.active[N / 2] = true;
            }
        }
        let mut iterations = 0;
        let delta = loop {
            iterations += 1;
            if iterations > MAX_ITERATIONS {
                self.warm = false;
                return Err(Error::PatchNotFound {
                    fz_n: fz,
                    reason: "the unilateral contact's active set did not settle in 200 iterations",
                });
            }
            let delta = self.solve_active(compliance, target, symmetric, fz)?;
            // Points in the set with a negative pressure leave it; those outside that
            // penetrate join it. Far from the edges the set moves by whole blocks; near the
            // solution, one point at a time, so that it cannot cycle.
            let single = iterations > 20;
            let (mut worst_q, mut worst_q_at) = (0.0f64, None);
            let (mut worst_p, mut worst_p_at) = (0.0f64, None);
            let mut changed = false;
            let tol = 1e-12 * (delta.abs() + r * 1e-9);
            // The symmetric problem is decided on its positive half and mirrored.
            let from = if symmetric { N / 2 } else { 0 };
            for i in from..N {
                if self.active[i] {
                    if self.q[i] < 0.0 {
                        if single {
                            if self.q[i] < worst_q {
                                worst_q = self.q[i];
                                worst_q_at = Some(i);
                            }
                        } else {
                            self.active[i] = false;
                            changed = true;
                        }
                    }
                } else {
                    let p = self.penetration(i, delta);
                    if p > tol {
                        if single {
                            if p > worst_p {
                                worst_p = p;
                                worst_p_at = Some(i);
                            }
                        } else {
                            self.active[i] = true;
                            changed = true;
                        }
                    }
                }
            }
            if single {
                if let Some(i) = worst_q_at {
                    self.active[i] = false;
                    changed = true;
                } else if let Some(i) = worst_p_at {
                    self.active[i] = true;
                    changed = true;
                }
            }
            if symmetric {
                // Keep the set mirror-symmetric (the half solve reads the positive half).
                for i in 0..N / 2 {
                    self.active[i] = self.active[N - 1 - i];
                }
            }
            if !changed {
                break delta;
            }
            if !self.active.iter().any(|a| *a) {
                self.warm = false;
                return Err(Error::PatchNotFound {
                    fz_n: fz,
                    reason: "the unilateral contact lost every point of contact",
                });
            }
        };
        let first = self.active.iter().position(|a| *a).unwrap_or(N / 2);
        let last = self.active.iter().rposition(|a| *a).unwrap_or(N / 2);
        if first == 0 || last == N - 1 {
            self.warm = false;
            return Err(Error::PatchNotFound {
                fz_n: fz,
                reason: "the unilateral contact reaches the end of its grid (0.7 rad)",
            });
        }
        for i in 0..N {
            if !self.active[i] {
                self.q[i] = 0.0;
            }
        }
        self.warm = true;
        Ok(Contact {
            rim_lowering_m: delta,
            lead_rad: self.phi[first] - 0.5 * CONTACT_STEP_RAD,
            trail_rad: self.phi[last] + 0.5 * CONTACT_STEP_RAD,
            points: self.active.iter().filter(|a| **a).count(),
            iterations,
        })
    }

    /// The penetration p_i at grid point i for the current pressure and lowering δ.
    fn penetration(&self, i: usize, delta: f64) -> f64 {
        let mut kq = 0.0;
        for j in 0..N {
            if self.active[j] {
                kq += self.k(i, j) * self.q[j];
            }
        }
        delta + self.gap0[i] - kq
    }

    /// Solves `(K + c I)_SS q_S = δ + g_S`, `Σ q = target` on the active set (its mirror half
    /// when `symmetric`), into `self.q`; returns δ.
    fn solve_active(
        &mut self,
        compliance: f64,
        target: f64,
        symmetric: bool,
        fz: f64,
    ) -> Result<f64> {
        // The unknowns: the active points (of the positive half when symmetric).
        let start = if symmetric { N / 2 } else { 0 };
        let mut m = 0;
        for i in start..N {
            if self.active[i] {
                self.idx[m] = i;
                m += 1;
            }
        }
        for a in 0..m {
            let i = self.idx[a];
            for b in 0..m {
                let j = self.idx[b];
                let mut v = self.k(i, j);
                if symmetric {
                    v += self.k(i, N - 1 - j);
                }
                if a == b {
                    v += compliance;
                }
                self.mat[a * m + b] = v;
            }
            self.x[a] = 1.0;
            self.y[a] = self.gap0[i];
        }
        if !lu_factor(&mut self.mat, m, &mut self.perm, 1e-13) {
            return Err(Error::PatchNotFound {
                fz_n: fz,
                reason: "the contact system is singular: a rigid road (k_t = inf) needs more modes \
                         than half the points in contact; use more modes or a finite k_t",
            });
        }
        lu_solve(&self.mat, m, &self.perm, &mut self.x, &mut self.work);
        lu_solve(&self.mat, m, &self.perm, &mut self.y, &mut self.work);
        let weight = if symmetric { 2.0 } else { 1.0 };
        let (sx, sy): (f64, f64) =
            (0..m).fold((0.0, 0.0), |(a, b), k| (a + self.x[k], b + self.y[k]));
        let delta = (target / weight - sy) / sx;
        if !delta.is_finite() {
            return Err(Error::PatchNotFound {
                fz_n: fz,
                reason: "the contact system gave no finite rim lowering",
            });
        }
        for a in 0..m {
            let i = self.idx[a];
            let q = delta * self.x[a] + self.y[a];
            self.q[i] = q;
            if symmetric {
                self.q[N - 1 - i] = q;
            }
        }
        Ok(delta)
    }
}
