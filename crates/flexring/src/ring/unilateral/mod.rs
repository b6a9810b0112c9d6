//! The unilateral contact: a patch that sits on the road.
//!
//! The paper prescribes the contact pressure (a parabola over a patch it takes as known). Under
//! it the belt does not lie on the road: it touches it at the patch centre and lifts off
//! towards the edges. Here the pressure is found instead, from the ring, its tread and the
//! road.
//!
//! ## The problem
//! - **Road and wheel.** In the wheel frame the road is the plane `z = −R + δ`; δ \[m\] is the
//!   rim lowering, unknown, fixed by the load.
//! - **Tread** ([`crate::Params::tread`]): between the belt and the road, either
//!   - a bonded elastic layer (`e_t`, `nu_t`, `t_t`: the presets' tread, [`crate::tread`]),
//!     whose compression under a pressure is a Toeplitz kernel on the grid (it spreads the
//!     load, and is stiffer than independent springs), which spreads the load on its way to
//!     the belt (each mode's load times `T(n/R_f)`), and which adds its bending stiffness to
//!     the belt's; or
//!   - a Winkler bed of stiffness `k_t` \[N/m², load per unit arc length per metre of
//!     compression\], whose compression is `q/k_t`; `k_t = inf` is a rigid road on the belt.
//! - **Penetration** of the belt's point at φ into the road less the tread's compression,
//!   to the order the ring theory keeps (first order in the displacements, the rigid
//!   geometry exact):
//!
//!   ```text
//!   p(φ) = δ − R (1 − cos φ) + w(φ) cos φ − v(φ) sin φ        [m]
//!   ```
//!
//!   (the deformed point is `(R + w) e_r + v e_φ`, whose height is `−(R + w) cos φ + v sin φ`).
//!   For the tread layer, the point is on its road face, at the offset `t' = h/2 + t_t` from
//!   the belt's mid-surface ([`face_offset`]): R becomes `R + t'` and v becomes `v + t'β`
//!   (β the rotation of the cross-section), exact to first order. (In the flattened patch
//!   the two cancel to first order: the face stands on the flat belt.)
//! - **Contact law.** The road's vertical load per unit arc length q ≥ 0 \[N/m\] and the
//!   penetration satisfy `p = (tread compression of q)` where `q > 0`, `p ≤ (compression)`
//!   where `q = 0` (complementarity).
//! - **Load control.** `∫ q R dφ = Fz`.
//! - **Loads on the ring.** q acts as the paper's normal load does (eq. 9: radially,
//!   `q_w = −q / cos φ`, whose vertical projection is q), and the brush model (eq. 10) runs
//!   on it, with the friction limits `μ_s q`, `μ_d q` from the leading edge of the solved
//!   patch.
//!
//! ## The discrete problem
//! q is found at the midpoints `φ_i = (i + ½ − N/2)·Δφ` of a uniform contact grid
//! (Δφ = [`CONTACT_STEP_RAD`] = 2π/1260, N = 2·[`CONTACT_HALF_POINTS`], ±0.7 rad), as line
//! loads `Q_i = q_i Δφ`. A unit radial line load at φ_j displaces the ring by
//! `w(φ) = G_w(φ − φ_j)`, `v(φ) = G_v(φ − φ_j)` (the modal solution is invariant under
//! rotation), so the influence of the grid on itself is a Toeplitz kernel `G(kΔφ)`,
//! k = −(N−1)..N−1, computed once per parameter set by the same modal projection that solves
//! every load case (eq. 15), evaluated by one FFT on the circle at the contact step. Then
//!
//! ```text
//! p − c = δ + g − A q,   g_i = −R (1 − cos φ_i),
//! A_ij  = (Δφ / cos φ_j)(G_w(i−j) cos φ_i − G_v(i−j) sin φ_i) + T(|i−j|)
//! ```
//!
//! (T the tread's compliance kernel) and the contact is the linear complementarity problem
//! `s = A q − δ − g ≥ 0, q ≥ 0, qᵀs = 0` with `Σ q_i R Δφ = Fz`. The normal problem is solved
//! under the normal load alone (as the geometric patch of [`crate::patch`] is); the brush
//! loads are added after, so under slip the reported penetration can differ from zero by
//! their small radial effect, and a new slip at the same load costs no contact solve.
//!
//! ## The solvers
//! - **Symmetric (no damping: every preset), fast** (`prefix`): the set in contact is
//!   one interval about φ = 0, a prefix of the half grid, found by a walk over prefixes of
//!   one LU factorization that grows with them and is kept across loads. A warm solve (the
//!   next load near the last) costs `O(N)`; a cold one the factorization, `O(m³)` for m
//!   points of the half grid in contact.
//! - **General** (`active_set`): any damping, any set; the reference of the fast path
//!   (tested equal to 1e-10) and its fallback when the set found fails the conditions of the
//!   contact.
//!
//! A rigid road needs at least as many modes as contact points: with M modes the ring's
//! displacements span 2M + 1 functions, so more points in contact than that leave A singular;
//! that is reported as an error rather than solved by a penalty. A finite tread is always
//! well posed.

mod active_set;
mod kernel;
mod prefix;

use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// Points of the whole circle at the contact step.
pub const FFT_POINTS: usize = 1260;

/// The contact grid's step Δφ = 2π/1260 \[rad\]: 1.5 mm of road on a 0.3 m ring.
pub const CONTACT_STEP_RAD: f64 = 2.0 * core::f64::consts::PI / FFT_POINTS as f64;

/// Half the number of contact grid points: the grid spans ±0.698 rad.
pub const CONTACT_HALF_POINTS: usize = 140;

const N: usize = 2 * CONTACT_HALF_POINTS;
const MAX_ITERATIONS: usize = 200;
/// The rigid road's tread compliance, relative to the ring's own compliance under a point
/// load.
const RIGID_FRACTION: f64 = 1e-6;

/// The penetration of the belt's point at `phi` \[rad\] into the road `z = −R + δ`, to first
/// order in the displacements `w`, `v` \[m\] (ring radius `radius` R, rim lowering `delta` δ,
/// both \[m\]): `p = δ − R(1 − cos φ) + w cos φ − v sin φ` (see the module docs). Negative
/// is a gap. For the road face of a tread layer, R is the face's radius and v the face's
/// tangential displacement ([`face_offset`]).
#[inline]
pub fn penetration(radius: f64, delta: f64, phi: f64, w: f64, v: f64) -> f64 {
    let (s, c) = (sin(phi), cos(phi));
    delta - radius * (1.0 - c) + w * c - v * s
}

/// The offset of the road face from the belt's mid-surface, `t' = h/2 + t_t` \[m\], for the
/// tread layer; 0 for a Winkler tread (independent springs on the belt). The face's point at
/// φ moves by the belt's w radially and by `v + t'β` tangentially (β = (v − ∂w/∂φ)/R, the
/// rotation of the cross-section), and the undeformed face has the radius `R + t'`.
pub fn face_offset(params: &Params) -> f64 {
    crate::tread::face_radius(params) - params.radius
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

/// Which solver found a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolvePath {
    /// The fast symmetric path (a prefix of the half grid).
    Prefix,
    /// The general active set.
    General,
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
    /// Steps of the solver (prefixes walked, or active-set iterations).
    pub iterations: usize,
    /// The solver that found it.
    pub path: SolvePath,
}

/// The unilateral contact solver: the influence kernel and every buffer, made once.
#[derive(Debug, Clone)]
pub struct UnilateralContact {
    kernel: kernel::Kernel,
    prefix: prefix::Prefix,
    general: active_set::ActiveSet,
    q: Vec<f64>,
    half: Vec<f64>,
    only_general: bool,
    last_path: Option<SolvePath>,
}

impl Default for UnilateralContact {
    fn default() -> Self {
        Self::new()
    }
}

impl UnilateralContact {
    /// The solver's buffers (allocates about 1 MB, once).
    pub fn new() -> UnilateralContact {
        UnilateralContact {
            kernel: kernel::Kernel::new(),
            prefix: prefix::Prefix::new(),
            general: active_set::ActiveSet::new(),
            q: vec![0.0; N],
            half: vec![0.0; N / 2],
            only_general: false,
            last_path: None,
        }
    }

    /// Marks the kernel stale (the parameters changed).
    pub fn invalidate(&mut self) {
        self.kernel.valid = false;
        self.general.warm = false;
    }

    /// Solves every contact by the general active set, not the fast symmetric path (the
    /// reference, for tests and the bench's comparison).
    pub fn set_general_only(&mut self, only: bool) {
        self.only_general = only;
    }

    /// Makes the buffers of a kernel for `basis`'s modes (allocates; nothing when they are
    /// there already).
    pub fn prepare(&mut self, basis: &ModalBasis) -> Result<()> {
        self.kernel.prepare(basis)
    }

    /// The solver of the last solve (None before any).
    pub fn last_path(&self) -> Option<SolvePath> {
        self.last_path
    }

    /// The contact grid's angles φ_i \[rad\].
    pub fn grid(&self) -> &[f64] {
        &self.kernel.phi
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

    /// The tread's compression under the last solve's pressure at grid point i \[m\]
    /// (`q_i/k_t` for a Winkler tread, the layer's kernel applied to q for the layer).
    pub fn tread_compression(&self, i: usize) -> f64 {
        if i >= N {
            return 0.0;
        }
        (0..N)
            .filter(|&j| self.q[j] != 0.0)
            .map(|j| self.kernel.tread[i.abs_diff(j)] * self.q[j])
            .sum()
    }

    /// The tread's compression at any angle \[m\]: linear between grid points (as
    /// [`UnilateralContact::pressure_at`]).
    pub fn compression_at(&self, phi: f64) -> f64 {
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
                self.tread_compression(k as usize)
            }
        };
        (1.0 - t) * at(i) + t * at(i + 1.0)
    }

    /// Solves the normal contact for the vertical load `fz` \[N\] on the tread ring `basis`
    /// (made by [`crate::tread::set_ring_basis`] from `params`, whose tread it uses). The
    /// kernel is made on the first solve after [`UnilateralContact::invalidate`];
    /// allocation-free after [`UnilateralContact::prepare`].
    pub fn solve(&mut self, basis: &ModalBasis, params: &Params, fz: f64) -> Result<Contact> {
        if !self.kernel.valid {
            self.kernel.prepare(basis)?;
            self.kernel.build(basis, params)?;
            self.prefix.reset(&self.kernel);
            self.general.warm = false;
        }
        let r = params.radius;
        let symmetric = params.c_w == 0.0 && params.c_v == 0.0;
        let grid_end = || Error::PatchNotFound {
            fz_n: fz,
            reason: "the unilateral contact reaches the end of its grid (0.7 rad)",
        };
        if symmetric && !self.only_general {
            let f = 0.5 * fz / (r * CONTACT_STEP_RAD);
            match self.prefix.solve(f, r, &mut self.half) {
                Ok(s) => {
                    let c = N / 2;
                    self.q.fill(0.0);
                    for (k, q) in self.half[..s.m].iter().enumerate() {
                        self.q[c + k] = *q;
                        self.q[c - 1 - k] = *q;
                    }
                    // The general solver starts from this set next time.
                    for (i, a) in self.general.active.iter_mut().enumerate() {
                        *a = i + s.m >= c && i < c + s.m;
                    }
                    self.general.warm = true;
                    self.last_path = Some(SolvePath::Prefix);
                    return Ok(Contact {
                        rim_lowering_m: s.delta,
                        lead_rad: self.kernel.phi[c - s.m] - 0.5 * CONTACT_STEP_RAD,
                        trail_rad: self.kernel.phi[c + s.m - 1] + 0.5 * CONTACT_STEP_RAD,
                        points: 2 * s.m,
                        iterations: s.steps,
                        path: SolvePath::Prefix,
                    });
                }
                Err(prefix::Fallback::GridEnd) => return Err(grid_end()),
                Err(prefix::Fallback::General) => {}
            }
        }
        let found = self
            .general
            .solve(&self.kernel, fz, r, params.k_w, symmetric, &mut self.q)?;
        let active = &self.general.active;
        let first = active.iter().position(|a| *a).unwrap_or(N / 2);
        let last = active.iter().rposition(|a| *a).unwrap_or(N / 2);
        if first == 0 || last == N - 1 {
            self.general.warm = false;
            return Err(grid_end());
        }
        self.last_path = Some(SolvePath::General);
        Ok(Contact {
            rim_lowering_m: found.delta,
            lead_rad: self.kernel.phi[first] - 0.5 * CONTACT_STEP_RAD,
            trail_rad: self.kernel.phi[last] + 0.5 * CONTACT_STEP_RAD,
            points: active.iter().filter(|a| **a).count(),
            iterations: found.iterations,
            path: SolvePath::General,
        })
    }

    /// The grid points `first..end` that hold the pressure of the last solve, widened to be
    /// symmetric about φ = 0 (the load fill's grid is centred).
    pub fn loaded_window(&self) -> (usize, usize) {
        let first = self.q.iter().position(|q| *q != 0.0).unwrap_or(N / 2 - 1);
        let last = self.q.iter().rposition(|q| *q != 0.0).unwrap_or(N / 2);
        let half = (N / 2 - first).max(last + 1 - N / 2);
        (N / 2 - half, N / 2 + half)
    }
}
