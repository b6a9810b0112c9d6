//! The general active set: any damping, any shape of the set in contact. The reference the
//! fast symmetric path ([`super::prefix`]) is checked against, and its fallback.
//!
//! On the points in contact S, `A_SS q_S = δ·1 + g_S` with `Σ q R Δφ = Fz` (one LU with
//! partial pivoting, two solves); points with `q < 0` leave the set, points outside that
//! penetrate (`p > tol`) join it, until neither happens. Far from the solution the set moves
//! by whole blocks; after 20 iterations, one point at a time. Without damping the problem is
//! symmetric and solved on the half grid.
//!
//! One point at a time can still cycle where the system is nearly singular (a rigid road,
//! `k_t = inf`, near its mode limit, where the points in contact are isolated). Without
//! damping the contact is the convex quadratic programme
//! `min ½ qᵀA q − gᵀq` subject to `q ≥ 0`, `Σ q = T` (δ its multiplier), so the fallback
//! there is the primal active-set method (as Lawson and Hanson's NNLS): from a feasible q, it
//! solves on the set, steps back to the first pressure that would turn negative and drops
//! that point, or, when every pressure is positive, adds the most penetrating point. The
//! cost falls at every step, so it cannot cycle.

use super::kernel::Kernel;
use super::{MAX_ITERATIONS, N};
use crate::linalg::{lu_factor, lu_solve};
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;

/// The penetration above which a point outside the set must join it \[m\], for the lowering
/// `delta` and radius `r` \[m\].
fn penetration_tol(delta: f64, r: f64) -> f64 {
    1e-12 * (delta.abs() + r * 1e-9)
}

/// The solver's buffers (the N × N system of the largest set).
#[derive(Debug, Clone)]
pub(super) struct ActiveSet {
    pub active: Vec<bool>,
    idx: Vec<usize>,
    mat: Vec<f64>,
    perm: Vec<usize>,
    x: Vec<f64>,
    y: Vec<f64>,
    work: Vec<f64>,
    /// The primal fallback's feasible pressures.
    cur: Vec<f64>,
    /// The set of the last solve is a valid start.
    pub warm: bool,
}

/// What the general solver found.
#[derive(Debug, Clone, Copy)]
pub(super) struct Found {
    pub delta: f64,
    pub iterations: usize,
}

impl ActiveSet {
    pub fn new() -> ActiveSet {
        ActiveSet {
            active: vec![false; N],
            idx: vec![0; N],
            mat: vec![0.0; N * N],
            perm: vec![0; N],
            x: vec![0.0; N],
            y: vec![0.0; N],
            work: vec![0.0; N],
            cur: vec![0.0; N],
            warm: false,
        }
    }

    /// Solves the contact on kernel `k` for `fz` \[N\] (`radius` R \[m\], `k_w` for the cold
    /// start) into `q` (length N, zero off the set).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        k: &Kernel,
        fz: f64,
        radius: f64,
        k_w: f64,
        symmetric: bool,
        q: &mut [f64],
    ) -> Result<Found> {
        let r = radius;
        let target = fz / (r * super::CONTACT_STEP_RAD);
        if !self.warm {
            // Cold start: the points inside the circle cut by a road at the lowering of a
            // Winkler-only estimate, δ ≈ Fz / (2R·k_w·1.5) bounded to the grid.
            let delta0 = (fz / (3.0 * r * k_w)).min(0.5 * r * (1.0 - k.cos[0]));
            for i in 0..N {
                self.active[i] = delta0 + k.gap0[i] > 0.0;
            }
            if !self.active.iter().any(|a| *a) {
                self.active[N / 2 - 1] = true;
                self.active[N / 2] = true;
            }
        }
        let mut iterations = 0;
        let delta = loop {
            iterations += 1;
            if iterations > MAX_ITERATIONS && symmetric {
                let (delta, more) = self.solve_primal(k, target, fz, r, q)?;
                iterations += more;
                break delta;
            }
            if iterations > MAX_ITERATIONS {
                self.warm = false;
                return Err(Error::PatchNotFound {
                    fz_n: fz,
                    reason: "the unilateral contact's active set did not settle in 200 iterations",
                });
            }
            let delta = self.solve_active(k, target, symmetric, fz, q)?;
            let single = iterations > 20;
            let (mut worst_q, mut worst_q_at) = (0.0f64, None);
            let (mut worst_p, mut worst_p_at) = (0.0f64, None);
            let mut changed = false;
            let tol = penetration_tol(delta, r);
            // The symmetric problem is decided on its positive half and mirrored.
            let from = if symmetric { N / 2 } else { 0 };
            for i in from..N {
                if self.active[i] {
                    if q[i] < 0.0 {
                        if single {
                            if q[i] < worst_q {
                                worst_q = q[i];
                                worst_q_at = Some(i);
                            }
                        } else {
                            self.active[i] = false;
                            changed = true;
                        }
                    }
                } else {
                    let p = self.penetration(k, i, delta, q);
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
        for (q, a) in q.iter_mut().zip(&self.active) {
            if !a {
                *q = 0.0;
            }
        }
        self.warm = true;
        Ok(Found { delta, iterations })
    }

    // Indexing: each point and its mirror N − 1 − i move together.
    #[allow(clippy::needless_range_loop)]
    /// The primal active-set method on the symmetric problem (see the module docs), from all
    /// the load on the two centre points; returns δ and its iterations.
    fn solve_primal(
        &mut self,
        k: &Kernel,
        target: f64,
        fz: f64,
        radius: f64,
        q: &mut [f64],
    ) -> Result<(f64, usize)> {
        let c = N / 2;
        self.active.fill(false);
        self.cur.fill(0.0);
        self.active[c] = true;
        self.active[N - 1 - c] = true;
        // The pressures are kept on the decided half (c..N) only.
        self.cur[c] = target / 2.0;
        for it in 1..=8 * N {
            let delta = self.solve_active(k, target, true, fz, q)?;
            // Step from the feasible pressures towards the set's solution, up to the first
            // that would turn negative.
            let (mut alpha, mut block) = (1.0f64, None);
            for i in c..N {
                if self.active[i] && q[i] < 0.0 {
                    let a = self.cur[i] / (self.cur[i] - q[i]);
                    if a < alpha {
                        alpha = a;
                        block = Some(i);
                    }
                }
            }
            for i in c..N {
                if self.active[i] {
                    self.cur[i] += alpha * (q[i] - self.cur[i]);
                }
            }
            if let Some(b) = block {
                self.active[b] = false;
                self.active[N - 1 - b] = false;
                self.cur[b] = 0.0;
                continue;
            }
            // Every pressure on the set is positive: add the most penetrating point, if any.
            let tol = penetration_tol(delta, radius);
            let (mut worst, mut at) = (tol, None);
            for i in c..N {
                if !self.active[i] {
                    let p = self.penetration(k, i, delta, q);
                    if p > worst {
                        worst = p;
                        at = Some(i);
                    }
                }
            }
            match at {
                None => return Ok((delta, it)),
                Some(i) => {
                    self.active[i] = true;
                    self.active[N - 1 - i] = true;
                }
            }
        }
        self.warm = false;
        Err(Error::PatchNotFound {
            fz_n: fz,
            reason: "the unilateral contact's active set did not settle (nor its primal fallback)",
        })
    }

    /// The penetration p_i at grid point i for the pressure `q` and lowering δ.
    fn penetration(&self, k: &Kernel, i: usize, delta: f64, q: &[f64]) -> f64 {
        let mut kq = 0.0;
        for (j, (a, q)) in self.active.iter().zip(q).enumerate() {
            if *a {
                kq += k.a(i, j) * q;
            }
        }
        delta + k.gap0[i] - kq
    }

    /// Solves `A_SS q_S = δ + g_S`, `Σ q = target` on the active set (its mirror half when
    /// `symmetric`), into `q`; returns δ.
    fn solve_active(
        &mut self,
        k: &Kernel,
        target: f64,
        symmetric: bool,
        fz: f64,
        q: &mut [f64],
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
                let mut v = k.a(i, j);
                if symmetric {
                    v += k.a(i, N - 1 - j);
                }
                self.mat[a * m + b] = v;
            }
            self.x[a] = 1.0;
            self.y[a] = k.gap0[i];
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
            let qa = delta * self.x[a] + self.y[a];
            q[i] = qa;
            if symmetric {
                q[N - 1 - i] = qa;
            }
        }
        Ok(delta)
    }
}
