//! The lateral brush on the solved contact pressure, with combined slip and a flexible
//! carcass.

use super::{KernelTable, LateralParams, LateralRing};
use crate::contact::Loads;
use crate::linalg::{lu_factor, lu_solve};
use crate::math::{hypot, tan};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// The half-span of the contact kernel's table \[rad\]: differences of angles in a patch of
/// half-angle up to 0.6 rad (some 3 times a passenger tire's at its rated load); beyond it
/// the series is summed.
const KERNEL_SPAN_RAD: f64 = 1.2;

/// The kernel table's intervals (a step of 5.9e-4 rad, a tenth of the brush's grid).
const KERNEL_POINTS: usize = 4096;

/// The most iterations of the stick-slip split of one solve.
const MAX_ITERATIONS: usize = 100;

/// Below this slip angle \[rad\] the pneumatic trail is the small-α limit
/// `(∂Mz/∂α)/C_α` (Fy and Mz are then too small for their ratio).
const SMALL_SLIP_ANGLE_RAD: f64 = 1e-9;

/// The lateral results of one load case ([`LateralContact::solve`]); signs as
/// [ISO 8855](crate::ring::lateral#signs-iso-8855-once).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LateralSummary {
    /// The slip angle α \[rad\].
    pub slip_angle_rad: f64,
    /// The lateral force `Fy = Σ τ_y,i R Δφ` \[N\].
    pub fy_n: f64,
    /// The self-aligning moment `Mz = Σ x_i τ_y,i R Δφ` \[N m\], `x_i = −R φ_i`: the
    /// inextensible belt laid flat on the road, its arc length along x.
    pub mz_nm: f64,
    /// The longitudinal force of the combined brush \[N\] (the in-plane one at α = 0).
    pub fx_combined_n: f64,
    /// The pneumatic trail `t_p = −Mz/Fy` \[m\] (at α = 0 its small-α limit).
    pub pneumatic_trail_m: f64,
    /// The cornering stiffness `C_α = −∂Fy/∂α` at α = 0 \[N/rad\].
    pub cornering_stiffness_n_per_rad: f64,
    /// The aligning stiffness `∂Mz/∂α` at α = 0 \[N m/rad\].
    pub aligning_stiffness_nm_per_rad: f64,
    /// The share of the patch's points that slide \[-\].
    pub sliding_share: f64,
    /// The iterations of the stick-slip split.
    pub iterations: usize,
}

/// The lateral brush with a flexible carcass, planned once for a tire, a speed and a
/// number of load points.
///
/// A bristle at φ entered the patch at its leading edge φ_f; its tip sticks to the road
/// where its base then was, while the wheel moves sideways at `tan α` per metre rolled and
/// the base moves with the carcass's lateral deflection `u`. Its lateral deflection and the
/// stress on the tire \[N/m\], per unit arc length:
///
/// ```text
/// δ_y(φ) = −R(φ − φ_f) tan α + u(φ_f) − u(φ)                              (L4)
/// τ_y^a  = k_y_tread δ_y,   τ_x^a = k_x s (φ − φ_f)                       (L5, eq. 10)
/// adhesion  |(τ_x^a, τ_y^a)| ≤ μ_s q_z:  τ = τ^a
/// sliding   elsewhere:                   τ = μ_d q_z τ^a/|τ^a|            (L6)
/// u(φ_i) = Σ_j g(φ_i − φ_j) τ_y,j R Δφ                                    (L7)
/// ```
///
/// `g` is [`LateralRing::kernel`]: the carcass's lateral displacement under a unit lateral
/// force at the road, `ℓ = h/2 + t_t` outward of the belt's centreline (so with the twisting
/// moment `−ℓ` about `e_φ`). (L4)-(L7) are linear where the bristles adhere; the
/// stick-slip split is found by iteration (each step one LU solve of the patch's points),
/// as the sliding direction of (L6) is the adhesion stress's. One friction limit bounds
/// the resultant: at full sliding `|(Fx, Fy)| = μ_d Fz`, the friction circle.
///
/// Departures, chosen: the sliding direction is the adhesion stress's (not the sliding
/// velocity's), as the brush models of Pacejka's chapter 3 do with one friction
/// coefficient; the longitudinal bristle does not feel the carcass's tangential
/// deflection, as eq. (10) does not.
#[derive(Debug, Clone)]
pub struct LateralContact {
    ring: LateralRing,
    table: KernelTable,
    radius: f64,
    lever: f64,
    k_y_tread: f64,
    k_x: f64,
    mu_s: f64,
    mu_d: f64,
    capacity: usize,
    len: usize,
    dphi: f64,
    lead: f64,
    slip: f64,
    phi: Vec<f64>,
    q: Vec<f64>,
    tau_y: Vec<f64>,
    tau_x: Vec<f64>,
    dir: Vec<f64>,
    sliding: Vec<bool>,
    kernel: Vec<f64>,
    lead_kernel: Vec<f64>,
    a: Vec<f64>,
    perm: Vec<usize>,
    /// The all-adhering system `I + k w (G − G_f)` of the prepared patch, factored once.
    full: Vec<f64>,
    full_perm: Vec<usize>,
    full_ready: bool,
    /// `F⁻¹ b̂`, `b̂_i = −k R (φ_i − φ_f)`: the all-adhering stress per unit `tan α`.
    adhering: Vec<f64>,
    /// The sliding rows' residuals `η` of the last split (0 where a point adheres).
    eta: Vec<f64>,
    /// Columns of its inverse for the points that slide (column j at `j·capacity`), made
    /// when a point first slides on the patch.
    inverse_columns: Vec<f64>,
    column_ready: Vec<bool>,
    /// The sliding points of an iteration, their Schur system and its solution.
    slide_index: Vec<usize>,
    schur: Vec<f64>,
    schur_perm: Vec<usize>,
    schur_rhs: Vec<f64>,
    rhs: Vec<f64>,
    work: Vec<f64>,
}

impl LateralContact {
    /// Plans the brush for `params` with the out-of-plane keys `lateral`, at `speed_kmh`
    /// \[km/h\], for up to `capacity` load points (the in-plane model's load steps), with the
    /// ring's [`crate::config::LATERAL_MODES`] modes.
    pub fn new(
        params: &Params,
        lateral: &LateralParams,
        speed_kmh: f64,
        capacity: usize,
    ) -> Result<LateralContact> {
        let ring = LateralRing::new(params, lateral, speed_kmh, crate::config::LATERAL_MODES)?;
        let capacity = crate::contact::check_load_steps(capacity)?;
        if capacity > crate::config::LATERAL_MAX_POINTS {
            return Err(Error::InvalidInput {
                name: "load_steps",
                value: capacity as f64,
                reason: "the lateral brush solves its points densely: at most 1200",
            });
        }
        let n = capacity;
        let lever = 0.5 * params.h + params.t_t;
        let table = ring.kernel_table(lever, KERNEL_SPAN_RAD, KERNEL_POINTS);
        Ok(LateralContact {
            ring,
            table,
            radius: params.radius,
            lever: 0.5 * params.h + params.t_t,
            k_y_tread: lateral.k_y_tread,
            k_x: params.k_x,
            mu_s: params.mu_s,
            mu_d: params.mu_d,
            capacity,
            len: 0,
            dphi: 0.0,
            lead: 0.0,
            slip: 0.0,
            phi: vec![0.0; n],
            q: vec![0.0; n],
            tau_y: vec![0.0; n],
            tau_x: vec![0.0; n],
            dir: vec![0.0; n],
            sliding: vec![false; n],
            kernel: vec![0.0; 2 * n],
            lead_kernel: vec![0.0; n],
            a: vec![0.0; n * n],
            perm: vec![0; n],
            full: vec![0.0; n * n],
            full_perm: vec![0; n],
            full_ready: false,
            adhering: vec![0.0; n],
            eta: vec![0.0; n],
            inverse_columns: vec![0.0; n * n],
            column_ready: vec![false; n],
            slide_index: vec![0; n],
            schur: vec![0.0; n * n],
            schur_perm: vec![0; n],
            schur_rhs: vec![0.0; n],
            rhs: vec![0.0; n],
            work: vec![0.0; n],
        })
    }

    /// The brush re-planned in place for another tire or speed (its capacity and modes
    /// kept): the ring's modes, the kernel's table and the tread's keys, as
    /// [`LateralContact::new`] makes them; the next solve prepares its patch afresh.
    /// Allocation-free (some 8 Mflop: the table's 4097 angles over 256 modes); on an error
    /// the brush is as it was.
    pub fn set_tire(
        &mut self,
        params: &Params,
        lateral: &LateralParams,
        speed_kmh: f64,
    ) -> Result<()> {
        self.ring.set_tire(params, lateral, speed_kmh)?;
        self.lever = 0.5 * params.h + params.t_t;
        self.ring.kernel_table_into(self.lever, &mut self.table);
        self.radius = params.radius;
        self.k_y_tread = lateral.k_y_tread;
        self.k_x = params.k_x;
        self.mu_s = params.mu_s;
        self.mu_d = params.mu_d;
        self.len = 0;
        self.full_ready = false;
        self.column_ready.fill(false);
        Ok(())
    }

    /// The lateral brush of a solved in-plane case: planned for the model's tire (its
    /// out-of-plane keys resolved by [`LateralParams::of`]) and speed, sized by the points in
    /// contact, then solved at `slip_angle_rad` \[rad\] with the case's slip. The one way
    /// every interface (the CLI's `simulate --slip-angle-rad`, Python's
    /// `Model.simulate(slip_angle_rad=...)`) runs it; for many slip angles on one case, keep
    /// the brush and call [`LateralContact::solve`].
    pub fn of_solved(
        model: &crate::Model,
        summary: &crate::Summary,
        slip_angle_rad: f64,
    ) -> Result<(LateralContact, LateralSummary)> {
        let params = model.params();
        let loads = model.loads();
        let in_contact = loads.points_in_contact();
        let mut brush = LateralContact::new(
            params,
            &LateralParams::of(params),
            model.config().speed_kmh,
            in_contact.max(1),
        )?;
        let out = brush.solve(loads, summary.patch_lead_rad, summary.slip, slip_angle_rad)?;
        Ok((brush, out))
    }

    /// The out-of-plane ring.
    pub fn ring(&self) -> &LateralRing {
        &self.ring
    }

    /// The lateral force's lever `ℓ = h/2 + t_t` \[m\] outward of the belt's centreline.
    pub fn lever(&self) -> f64 {
        self.lever
    }

    /// The solved lateral stress τ_y at the load points in contact \[N/m\] (ISO y, on the
    /// tire), at [`LateralContact::phi`].
    pub fn tau_y(&self) -> &[f64] {
        &self.tau_y[..self.len]
    }

    /// The solved combined longitudinal stress τ_x at the load points \[N/m\].
    pub fn tau_x(&self) -> &[f64] {
        &self.tau_x[..self.len]
    }

    /// The load points φ_i in contact \[rad\] of the last solve (where the pressure is
    /// positive).
    pub fn phi(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// Solves the lateral brush at slip angle `slip_angle_rad` \[rad\] and slip ratio `slip`
    /// on the contact pressure of `loads` (a distributed fill of the in-plane model, on its
    /// uniform grid) with leading edge `lead_rad` \[rad\] ([`crate::Summary::patch_lead_rad`]):
    /// [`LateralContact::prepare`] then [`LateralContact::solve_prepared`]. Allocation-free.
    pub fn solve(
        &mut self,
        loads: &Loads,
        lead_rad: f64,
        slip: f64,
        slip_angle_rad: f64,
    ) -> Result<LateralSummary> {
        crate::rules::SLIP_ANGLE_RAD.check(slip_angle_rad)?;
        self.prepare(loads, lead_rad, slip)?;
        self.solve_prepared(slip_angle_rad)
    }

    /// Takes the patch of `loads` (the points in contact, their pressure, the leading edge
    /// `lead_rad` \[rad\]) and the slip ratio `slip`, and fills the carcass kernel (L7) of
    /// those points: what every slip angle on that patch shares. Allocation-free.
    pub fn prepare(&mut self, loads: &Loads, lead_rad: f64, slip: f64) -> Result<()> {
        crate::rules::SLIP.check(slip)?;
        let (phi, q, dphi) = (loads.phi(), loads.pressure(), loads.dphi());
        // Only the points in contact carry a stress (a tabulated pressure's grid is wider
        // than its patch).
        let first = q.iter().position(|v| *v > 0.0).unwrap_or(0);
        let last = q.iter().rposition(|v| *v > 0.0).map_or(0, |i| i + 1);
        let (phi, q) = if first < last {
            (&phi[first..last], &q[first..last])
        } else {
            (&phi[..0], &q[..0])
        };
        let m = phi.len();
        if dphi <= 0.0 || m == 0 {
            return Err(Error::InvalidChoice {
                name: "load",
                reason: "the lateral brush needs a distributed contact pressure (not the \
                         concentrated load)",
            });
        }
        if m > self.capacity {
            return Err(Error::BufferLength {
                name: "loads",
                expected: self.capacity,
                got: m,
            });
        }
        let uniform = phi
            .windows(2)
            .all(|w| ((w[1] - w[0]) - dphi).abs() <= 1e-9 * dphi.max(1e-300));
        if !uniform || !lead_rad.is_finite() {
            return Err(Error::InvalidChoice {
                name: "loads",
                reason: "the lateral brush needs the load points on a uniform grid and a finite \
                         leading edge",
            });
        }
        self.len = m;
        self.dphi = dphi;
        self.lead = lead_rad;
        self.full_ready = false;
        self.column_ready[..m].fill(false);
        self.slip = slip;
        self.phi[..m].copy_from_slice(phi);
        self.q[..m].copy_from_slice(q);
        for k in 0..2 * m - 1 {
            let delta = (k as f64 - (m - 1) as f64) * dphi;
            self.kernel[k] = self.kernel_at(delta);
        }
        for j in 0..m {
            self.lead_kernel[j] = self.kernel_at(lead_rad - self.phi[j]);
        }
        Ok(())
    }

    /// Solves the prepared patch ([`LateralContact::prepare`]) at `slip_angle_rad` \[rad\]:
    /// the stress, Fy, Mz, and the slopes at α = 0. Allocation-free.
    pub fn solve_prepared(&mut self, slip_angle_rad: f64) -> Result<LateralSummary> {
        crate::rules::SLIP_ANGLE_RAD.check(slip_angle_rad)?;
        if self.len == 0 {
            return Err(Error::InvalidChoice {
                name: "loads",
                reason: "no patch prepared: call prepare (or solve) first",
            });
        }
        let m = self.len;
        let (c_alpha, c_mz) = self.slopes()?;
        let (fy, mz, fx, sliding, iterations) = self.run(tan(slip_angle_rad))?;
        let trail = if slip_angle_rad.abs() < SMALL_SLIP_ANGLE_RAD || fy == 0.0 {
            c_mz / c_alpha
        } else {
            -mz / fy
        };
        let out = LateralSummary {
            slip_angle_rad,
            fy_n: fy,
            mz_nm: mz,
            fx_combined_n: fx,
            pneumatic_trail_m: trail,
            cornering_stiffness_n_per_rad: c_alpha,
            aligning_stiffness_nm_per_rad: c_mz,
            sliding_share: sliding as f64 / m as f64,
            iterations,
        };
        for (name, v) in [
            ("fy_n", out.fy_n),
            ("mz_nm", out.mz_nm),
            ("fx_n", out.fx_combined_n),
            ("pneumatic_trail_m", out.pneumatic_trail_m),
            (
                "cornering_stiffness_n_per_rad",
                out.cornering_stiffness_n_per_rad,
            ),
        ] {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    name,
                    value: v,
                    cause: "extreme out-of-plane stiffnesses or pressures",
                });
            }
        }
        Ok(out)
    }

    /// The stress alone at `slip_angle_rad` on the prepared patch (no slopes): `(Fy, Mz)`
    /// \[N, N m\], the stress left in [`LateralContact::tau_y`]. What an estimator iterates
    /// on. Allocation-free.
    pub fn stress_at(&mut self, slip_angle_rad: f64) -> Result<(f64, f64)> {
        crate::rules::SLIP_ANGLE_RAD.check(slip_angle_rad)?;
        let (fy, mz, _, _, _) = self.run(tan(slip_angle_rad))?;
        Ok((fy, mz))
    }

    /// [`LateralContact::stress_at`] with the stick-slip split started from the last
    /// solve's on this patch (an estimator's next slip angle is near its last): the same
    /// split wherever it settles on one, in fewer factorisations. Allocation-free.
    pub fn stress_near(&mut self, slip_angle_rad: f64) -> Result<(f64, f64)> {
        crate::rules::SLIP_ANGLE_RAD.check(slip_angle_rad)?;
        let (fy, mz, _, _, _) = self.run_from(tan(slip_angle_rad), true)?;
        Ok((fy, mz))
    }

    /// The share of the patch's points that slide under the last stress (1: the patch slides
    /// whole, and its stress no longer depends on the slip angle).
    pub fn sliding_share(&self) -> f64 {
        let m = self.len;
        if m == 0 {
            return 0.0;
        }
        self.sliding[..m].iter().filter(|s| **s).count() as f64 / m as f64
    }

    /// The ring's harmonics n = 0..out.len() of `(u, θ)` under the last stress
    /// ([`LateralRing::harmonics`]): `u = Re Σ U_n e^{inφ}`. Allocation-free.
    pub fn harmonics(&mut self, out: &mut [[(f64, f64); 2]]) {
        let m = self.len;
        let w = self.radius * self.dphi;
        for i in 0..m {
            self.work[i] = self.tau_y[i] * w;
        }
        self.ring
            .harmonics(self.lever, &self.phi[..m], &self.work[..m], out);
    }

    /// The contact kernel at `delta` \[rad\]: the table's, or the series beyond it.
    fn kernel_at(&self, delta: f64) -> f64 {
        self.table
            .at(delta)
            .unwrap_or_else(|| self.ring.kernel(self.lever, delta))
    }

    /// `G_ij − G_fj`: the carcass's lateral displacement at point i less that at the leading
    /// edge, per unit force at point j.
    fn relative(&self, i: usize, j: usize) -> f64 {
        self.kernel[i + self.len - 1 - j] - self.lead_kernel[j]
    }

    /// The slopes `(C_α, ∂Mz/∂α)` at α = 0: (L4)-(L7) linearised there, one solve. A point
    /// that adheres at α = 0 keeps `τ_y = k δ_y`; one that slides under the longitudinal
    /// stress alone (or carries no pressure) takes `τ_y = μ_d q_z τ_y^a/|τ_x^a|` (its
    /// direction's first-order turn), so each row is the adhesion row scaled by
    /// `f_i = 1` or `μ_d q_z/|τ_x^a|`, at `tan α = 1`.
    fn slopes(&mut self) -> Result<(f64, f64)> {
        let m = self.len;
        let w = self.radius * self.dphi;
        let k = self.k_y_tread;
        for i in 0..m {
            let tx = self.k_x * self.slip * (self.phi[i] - self.lead);
            let f = if self.q[i] <= 0.0 {
                0.0
            } else if tx.abs() > self.mu_s * self.q[i] {
                self.mu_d * self.q[i] / tx.abs()
            } else {
                1.0
            };
            for j in 0..m {
                self.a[i * m + j] = f * k * w * self.relative(i, j);
            }
            self.a[i * m + i] += 1.0;
            self.rhs[i] = -f * k * self.radius * (self.phi[i] - self.lead);
        }
        self.factor_and_solve()?;
        let (mut fy, mut mz) = (0.0, 0.0);
        for i in 0..m {
            fy += self.tau_y[i] * w;
            mz += -self.radius * self.phi[i] * self.tau_y[i] * w;
        }
        Ok((-fy, mz))
    }

    /// Solves (L4)-(L7) for τ_y on the current stick-slip split at `tan α = t`, the sliding
    /// points' stress `σ_s = μ_d q_z dir` given. With `F = I + k w (G − G_f)` the all-adhering
    /// system and `b̂_i = −k R (φ_i − φ_f)`, both the patch's, and `S` the sliding points:
    ///
    /// ```text
    /// F τ = t b̂ + Σ_{s∈S} η_s e_s        (the adhering rows hold, the sliding ones get η_s)
    /// τ = t z + Σ_s η_s c_s,   z = F⁻¹ b̂,   c_s = F⁻¹ e_s
    /// (c_{s'})_s η_{s'} = σ_s − t z_s      (the |S|×|S| Schur system: τ_s = σ_s)
    /// ```
    ///
    /// `F` is factored, and `z` solved, once per patch; a column `c_s` when its point first
    /// slides on the patch. A split then costs `M(|S| + 1)` and `|S|³/3`, where the dense
    /// solve was `2M³/3`. The adhesion stress (L4)-(L5) the split is checked with is then
    /// `t b̂ − k w (G − G_f) τ = τ − η` (with η = 0 off S): no product with the kernel.
    fn solve_split(&mut self, t: f64) -> Result<()> {
        let m = self.len;
        let w = self.radius * self.dphi;
        let k = self.k_y_tread;
        if !self.full_ready {
            for i in 0..m {
                for j in 0..m {
                    self.full[i * m + j] = k * w * self.relative(i, j);
                }
                self.full[i * m + i] += 1.0;
            }
            if !lu_factor(&mut self.full[..m * m], m, &mut self.full_perm[..m], 1e-14) {
                return Err(Error::InvalidParameter {
                    name: "k_y_tread",
                    value: self.k_y_tread,
                    reason: "the lateral brush's system is singular: bristles far stiffer than \
                             the carcass under them (k_y_tread against ei_lat, gj, k_y)",
                });
            }
            for i in 0..m {
                self.adhering[i] = -k * self.radius * (self.phi[i] - self.lead);
            }
            lu_solve(
                &self.full[..m * m],
                m,
                &self.full_perm[..m],
                &mut self.adhering[..m],
                &mut self.work[..m],
            );
            self.full_ready = true;
        }
        let mut n_slide = 0;
        for i in 0..m {
            self.tau_y[i] = t * self.adhering[i];
            self.eta[i] = 0.0;
            if self.sliding[i] {
                self.slide_index[n_slide] = i;
                n_slide += 1;
            }
        }
        if n_slide == 0 {
            return Ok(());
        }
        let cap = self.capacity;
        for a in 0..n_slide {
            let s = self.slide_index[a];
            if !self.column_ready[s] {
                let col = &mut self.inverse_columns[s * cap..s * cap + m];
                col.fill(0.0);
                col[s] = 1.0;
                lu_solve(
                    &self.full[..m * m],
                    m,
                    &self.full_perm[..m],
                    col,
                    &mut self.work[..m],
                );
                self.column_ready[s] = true;
            }
        }
        for a in 0..n_slide {
            let sa = self.slide_index[a];
            for b in 0..n_slide {
                let sb = self.slide_index[b];
                self.schur[a * n_slide + b] = self.inverse_columns[sb * cap + sa];
            }
            self.schur_rhs[a] = self.mu_d * self.q[sa] * self.dir[sa] - self.tau_y[sa];
        }
        let ns = n_slide;
        if !lu_factor(
            &mut self.schur[..ns * ns],
            ns,
            &mut self.schur_perm[..ns],
            1e-14,
        ) {
            return Err(Error::InvalidParameter {
                name: "k_y_tread",
                value: self.k_y_tread,
                reason: "the lateral brush's sliding points' system is singular",
            });
        }
        lu_solve(
            &self.schur[..ns * ns],
            ns,
            &self.schur_perm[..ns],
            &mut self.schur_rhs[..ns],
            &mut self.work[..ns],
        );
        for b in 0..ns {
            let (sb, y) = (self.slide_index[b], self.schur_rhs[b]);
            self.eta[sb] = y;
            let col = &self.inverse_columns[sb * cap..sb * cap + m];
            for (tau, z) in self.tau_y[..m].iter_mut().zip(col) {
                *tau += y * z;
            }
        }
        Ok(())
    }

    /// LU-solves the assembled `a τ_y = rhs`.
    fn factor_and_solve(&mut self) -> Result<()> {
        let m = self.len;
        if !lu_factor(&mut self.a[..m * m], m, &mut self.perm[..m], 1e-14) {
            return Err(Error::InvalidParameter {
                name: "k_y_tread",
                value: self.k_y_tread,
                reason: "the lateral brush's system is singular: bristles far stiffer than the \
                         carcass under them (k_y_tread against ei_lat, gj, k_y)",
            });
        }
        self.tau_y[..m].copy_from_slice(&self.rhs[..m]);
        lu_solve(
            &self.a[..m * m],
            m,
            &self.perm[..m],
            &mut self.tau_y[..m],
            &mut self.work[..m],
        );
        Ok(())
    }

    /// One solve at `tan α = t`: (Fy, Mz, Fx, sliding points, iterations).
    fn run(&mut self, t: f64) -> Result<(f64, f64, f64, usize, usize)> {
        self.run_from(t, false)
    }

    /// [`LateralContact::run`], the stick-slip split started from the last solve's when
    /// `warm` (its points sliding in their directions) instead of all adhering.
    fn run_from(&mut self, t: f64, warm: bool) -> Result<(f64, f64, f64, usize, usize)> {
        let m = self.len;
        let w = self.radius * self.dphi;
        if !warm {
            self.sliding[..m].fill(false);
            self.dir[..m].fill(0.0);
        }
        let mut iterations = 0;
        loop {
            iterations += 1;
            self.solve_split(t)?;
            let mut changed = false;
            for i in 0..m {
                // The adhesion stress (L4)-(L5) under the solved τ: τ − η
                // ([`LateralContact::solve_split`]).
                let ty = self.tau_y[i] - self.eta[i];
                let tx = self.k_x * self.slip * (self.phi[i] - self.lead);
                let mag = hypot(tx, ty);
                let slides = mag > self.mu_s * self.q[i];
                let dir = if mag > 0.0 { ty / mag } else { 0.0 };
                if slides != self.sliding[i] || (slides && (dir - self.dir[i]).abs() > 1e-12) {
                    changed = true;
                }
                self.sliding[i] = slides;
                self.dir[i] = dir;
                self.tau_x[i] = if slides {
                    if mag > 0.0 {
                        self.mu_d * self.q[i] * tx / mag
                    } else {
                        0.0
                    }
                } else {
                    tx
                };
            }
            if !changed {
                break;
            }
            if iterations >= MAX_ITERATIONS {
                return Err(Error::InvalidParameter {
                    name: "k_y_tread",
                    value: self.k_y_tread,
                    reason: "the lateral brush's stick-slip split did not settle in 100 \
                             iterations at this slip angle: bristles far stiffer than the \
                             carcass under them",
                });
            }
        }
        let (mut fy, mut mz, mut fx) = (0.0, 0.0, 0.0);
        let mut sliding = 0;
        for i in 0..m {
            fy += self.tau_y[i] * w;
            fx += self.tau_x[i] * w;
            mz += -self.radius * self.phi[i] * self.tau_y[i] * w;
            sliding += usize::from(self.sliding[i]);
        }
        Ok((fy, mz, fx, sliding, iterations))
    }

    /// The carcass's lateral displacement `u` \[m\] and twist `θ` \[rad\] at `phi_out` under the
    /// last solve's lateral stress. Allocation-free.
    pub fn respond(
        &mut self,
        phi_out: &[f64],
        u_out: &mut [f64],
        theta_out: &mut [f64],
    ) -> Result<()> {
        let m = self.len;
        let w = self.radius * self.dphi;
        for i in 0..m {
            self.work[i] = self.tau_y[i] * w;
        }
        self.ring.respond(
            self.lever,
            &self.phi[..m],
            &self.work[..m],
            phi_out,
            u_out,
            theta_out,
        )
    }

    /// [`LateralContact::respond`] with the second φ-derivatives of u \[m/rad²\] and θ
    /// \[1/rad\] ([`LateralRing::respond_with_second`]): what the lateral sensor channels
    /// need. Allocation-free.
    pub fn respond_with_second(
        &mut self,
        phi_out: &[f64],
        first: (&mut [f64], &mut [f64]),
        second: (&mut [f64], &mut [f64]),
    ) -> Result<()> {
        let m = self.len;
        let w = self.radius * self.dphi;
        for i in 0..m {
            self.work[i] = self.tau_y[i] * w;
        }
        self.ring.respond_with_second(
            self.lever,
            &self.phi[..m],
            &self.work[..m],
            phi_out,
            first,
            second,
        )
    }
}
