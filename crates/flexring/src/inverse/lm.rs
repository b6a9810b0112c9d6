//! A general Levenberg–Marquardt solver for `min_x ½‖r(x)‖²`, x in ℝⁿ, r in ℝᵐ, with
//! optional box bounds.
//!
//! ## The step
//! With the Jacobian J (m×n) at x and Marquardt's scaling `D = diag(‖J_k‖)` (the column
//! norms; 1 for a column of zeros), the step solves
//!
//! ```text
//! min_δ ‖J δ + r‖² + λ ‖D δ‖²
//! ```
//!
//! as the least-squares problem of the *scaled* Jacobian `J D⁻¹` stacked on `√λ I`, by
//! Householder QR ([`crate::linalg::Qr`]), in the variable `z = D δ`. The normal equations
//! `(JᵀJ + λD²) δ = −Jᵀr` give the same step in exact arithmetic but square the condition
//! number: where two parameters correlate at 0.98 or more (the case a fit report warns about)
//! they lose half the digits. After a trial `x + δ` (clamped into the bounds), λ falls ×1/3
//! when the cost falls and rises ×4 otherwise (Marquardt 1963; Moré 1978 for the scaling).
//!
//! ## The end
//! [`StopReason`] says why the solver stopped: the relative cost change fell below `ftol`,
//! the step below `xtol·(‖x‖ + xtol)`, the gradient `‖Jᵀr‖∞` below `gtol·(1 + cost)`, the
//! cost reached zero, λ exceeded 10¹² with no step lowering the cost, or the iteration limit.
//!
//! ## Statistics
//! [`Lm::covariance`] gives `(JᵀJ)⁻¹ = R⁻¹R⁻ᵀ` from the QR of J, not by inverting `JᵀJ`.
//!
//! Every buffer is allocated by [`Lm::new`]; [`Lm::minimize`] and [`Lm::covariance`] do not
//! allocate (the problem's own residual function may).

use crate::linalg::Qr;
use crate::math::sqrt;
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;

/// A least-squares problem: n unknowns, m residuals.
pub trait Problem {
    /// Fills the m residuals at x.
    fn residuals(&mut self, x: &[f64], r: &mut [f64]) -> Result<()>;

    /// Fills the m×n Jacobian `∂r_i/∂x_k` at x, row-major (`jac[i·n + k]`), given the
    /// residuals `r` at x. `scratch` holds 2m + n values. The default is central differences
    /// with the step `h_k = 10⁻⁵ · max(|x_k|, 1)` (2n residual evaluations; truncation error
    /// ~h²), which suits unknowns of order one such as log parameters; give the analytic
    /// Jacobian where it is known.
    fn jacobian(
        &mut self,
        x: &[f64],
        r: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> Result<()> {
        central_differences(self, x, r.len(), jac, scratch)
    }
}

/// The central-difference Jacobian of [`Problem::jacobian`]'s default, usable by problems
/// that override it for some columns.
pub fn central_differences<P: Problem + ?Sized>(
    p: &mut P,
    x: &[f64],
    m: usize,
    jac: &mut [f64],
    scratch: &mut [f64],
) -> Result<()> {
    let n = x.len();
    let (rp, rest) = scratch.split_at_mut(m);
    let (rm, t) = rest.split_at_mut(m);
    let t = &mut t[..n];
    t.copy_from_slice(x);
    for k in 0..n {
        let h = 1e-5 * x[k].abs().max(1.0);
        t[k] = x[k] + h;
        p.residuals(t, rp)?;
        t[k] = x[k] - h;
        p.residuals(t, rm)?;
        t[k] = x[k];
        for i in 0..m {
            jac[i * n + k] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    Ok(())
}

/// Why [`Lm::minimize`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StopReason {
    /// The relative cost change of an accepted step fell below `ftol`.
    CostChange,
    /// The step fell below `xtol · (‖x‖ + xtol)`.
    StepSize,
    /// The gradient `‖Jᵀr‖∞` fell below `gtol · (1 + cost)`.
    Gradient,
    /// The cost reached 10⁻³⁰: an exact fit.
    ExactFit,
    /// No step lowers the cost even with λ = 10¹²: at a minimum to working precision, or
    /// the Jacobian does not describe the residuals.
    NoDescent,
    /// The iteration limit was reached first.
    IterationLimit,
}

/// The stop reasons with their names: the one table of the names that JSON files and Python
/// (the key `stop_reason`) and the C ABI (`flexring_stop_reason_name`, hence NUL-terminated)
/// use. A reason's C code is its place here plus one (0: no solve).
pub const STOP_REASONS: [(StopReason, &core::ffi::CStr); 6] = [
    (StopReason::CostChange, c"cost_change"),
    (StopReason::StepSize, c"step_size"),
    (StopReason::Gradient, c"gradient"),
    (StopReason::ExactFit, c"exact_fit"),
    (StopReason::NoDescent, c"no_descent"),
    (StopReason::IterationLimit, c"iteration_limit"),
];

impl StopReason {
    /// The reason's C code: its place in [`STOP_REASONS`] plus one.
    pub fn code(self) -> i32 {
        STOP_REASONS
            .iter()
            .position(|(r, _)| *r == self)
            .map_or(0, |i| i as i32 + 1)
    }

    /// The name of a C code (NUL-terminated), None for 0 or an unknown code.
    pub fn c_name_of(code: i32) -> Option<&'static core::ffi::CStr> {
        usize::try_from(code)
            .ok()
            .and_then(|c| c.checked_sub(1))
            .and_then(|i| STOP_REASONS.get(i))
            .map(|(_, n)| *n)
    }

    /// The reason's name, as JSON and Python write it.
    pub fn name(self) -> &'static str {
        Self::c_name_of(self.code())
            .and_then(|n| n.to_str().ok())
            .unwrap_or("")
    }

    /// A sentence for reports.
    pub fn describe(self) -> &'static str {
        match self {
            StopReason::CostChange => "relative cost change below ftol",
            StopReason::StepSize => "step below xtol",
            StopReason::Gradient => "gradient vanished",
            StopReason::ExactFit => "exact fit",
            StopReason::NoDescent => "damping limit: no step lowers the cost",
            StopReason::IterationLimit => "iteration limit",
        }
    }

    /// Whether the solver met a convergence test (all reasons but the iteration limit; a
    /// [`StopReason::NoDescent`] end is at the precision of the residuals).
    pub fn converged(self) -> bool {
        self != StopReason::IterationLimit
    }
}

impl core::fmt::Display for StopReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.describe())
    }
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative cost change that stops the solver.
    pub ftol: f64,
    /// Relative step size that stops the solver.
    pub xtol: f64,
    /// Gradient size that stops the solver, relative to `1 + cost`.
    pub gtol: f64,
    /// Iteration limit (each iteration is one Jacobian).
    pub max_iterations: usize,
    /// Starting damping λ.
    pub lambda0: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            ftol: 1e-12,
            xtol: 1e-10,
            gtol: 1e-15,
            max_iterations: 100,
            lambda0: 1e-3,
        }
    }
}

/// The result of [`Lm::minimize`]; the solution itself is [`Lm::x`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// `‖r‖²` at the solution.
    pub cost: f64,
    /// Iterations (Jacobians) taken.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: StopReason,
}

/// The solver's workspace for m residuals and n unknowns, allocated once.
#[derive(Debug, Clone)]
pub struct Lm {
    m: usize,
    n: usize,
    x: Vec<f64>,
    trial: Vec<f64>,
    r: Vec<f64>,
    rt: Vec<f64>,
    jac: Vec<f64>,
    aug: Vec<f64>,
    rhs: Vec<f64>,
    rdiag: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    scratch: Vec<f64>,
    gram: Vec<f64>,
    cov_work: Vec<f64>,
}

impl Lm {
    /// A workspace for `m` residuals and `n` unknowns (1 ≤ n ≤ m), unbounded.
    pub fn new(m: usize, n: usize) -> Result<Lm> {
        if n == 0 || m < n {
            return Err(Error::InvalidInput {
                name: "unknowns",
                value: n as f64,
                reason: "least squares needs at least one unknown and no more unknowns than residuals",
            });
        }
        Ok(Lm {
            m,
            n,
            x: vec![0.0; n],
            trial: vec![0.0; n],
            r: vec![0.0; m],
            rt: vec![0.0; m],
            jac: vec![0.0; m * n],
            aug: vec![0.0; (m + n) * n],
            rhs: vec![0.0; m + n],
            rdiag: vec![0.0; n],
            d: vec![1.0; n],
            z: vec![0.0; n],
            lo: vec![f64::NEG_INFINITY; n],
            hi: vec![f64::INFINITY; n],
            scratch: vec![0.0; 2 * m + n],
            gram: vec![0.0; n * n],
            cov_work: vec![0.0; n * n],
        })
    }

    /// Sets box bounds `lo ≤ x ≤ hi` (infinite for none); trial points are clamped into them.
    pub fn set_bounds(&mut self, lo: &[f64], hi: &[f64]) -> Result<()> {
        if lo.len() != self.n || hi.len() != self.n {
            return Err(Error::BufferLength {
                name: "bounds",
                expected: self.n,
                got: lo.len().min(hi.len()),
            });
        }
        if let Some(k) = (0..self.n).find(|&k| lo[k].is_nan() || hi[k].is_nan() || lo[k] > hi[k]) {
            return Err(Error::InvalidInput {
                name: "bounds",
                value: lo[k],
                reason: "a lower bound is above its upper bound",
            });
        }
        self.lo.copy_from_slice(lo);
        self.hi.copy_from_slice(hi);
        Ok(())
    }

    /// The lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lo
    }

    /// The upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.hi
    }

    /// The solution of the last [`Lm::minimize`].
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The residuals at [`Lm::x`] (the last accepted point).
    pub fn residuals(&self) -> &[f64] {
        &self.r
    }

    /// The Jacobian of the last [`Lm::covariance`] or iteration, row-major m×n.
    pub fn jacobian(&self) -> &[f64] {
        &self.jac
    }

    /// Minimises `‖r(x)‖²` from `x0` (clamped into the bounds). Allocation-free.
    pub fn minimize<P: Problem + ?Sized>(
        &mut self,
        p: &mut P,
        x0: &[f64],
        s: &Settings,
    ) -> Result<Outcome> {
        let (m, n) = (self.m, self.n);
        if x0.len() != n {
            return Err(Error::BufferLength {
                name: "x0",
                expected: n,
                got: x0.len(),
            });
        }
        for (k, x) in self.x.iter_mut().enumerate() {
            *x = x0[k].clamp(self.lo[k], self.hi[k]);
        }
        p.residuals(&self.x, &mut self.r)?;
        let mut cost = sum_sq(&self.r);
        if !cost.is_finite() {
            return Err(Error::InvalidInput {
                name: "x0",
                value: cost,
                reason: "the residuals are not finite at the start",
            });
        }
        let mut lambda = s.lambda0;
        let mut iterations = 0;
        let stop = 'outer: loop {
            if iterations >= s.max_iterations {
                break StopReason::IterationLimit;
            }
            iterations += 1;
            p.jacobian(&self.x, &self.r, &mut self.jac, &mut self.scratch)?;
            // Column norms (Marquardt's scaling) and the gradient Jᵀr.
            let mut gmax = 0.0f64;
            for k in 0..n {
                let (mut ss, mut g) = (0.0, 0.0);
                for i in 0..m {
                    let j = self.jac[i * n + k];
                    ss += j * j;
                    g += j * self.r[i];
                }
                self.d[k] = if ss > 0.0 { sqrt(ss) } else { 1.0 };
                gmax = gmax.max(g.abs());
            }
            if gmax <= s.gtol * (1.0 + cost) {
                break StopReason::Gradient;
            }
            loop {
                if !self.step(lambda) {
                    lambda *= 4.0;
                    if lambda > 1e12 {
                        break 'outer StopReason::NoDescent;
                    }
                    continue;
                }
                for k in 0..n {
                    self.trial[k] =
                        (self.x[k] + self.z[k] / self.d[k]).clamp(self.lo[k], self.hi[k]);
                }
                let tcost = match p.residuals(&self.trial, &mut self.rt) {
                    Ok(()) => sum_sq(&self.rt),
                    Err(_) => f64::INFINITY,
                };
                if tcost < cost {
                    let rel = (cost - tcost) / cost.max(1e-300);
                    let snorm = sqrt(
                        (0..n)
                            .map(|k| (self.trial[k] - self.x[k]) * (self.trial[k] - self.x[k]))
                            .sum(),
                    );
                    let xnorm = sqrt(sum_sq(&self.x));
                    self.x.copy_from_slice(&self.trial);
                    self.r.copy_from_slice(&self.rt);
                    cost = tcost;
                    lambda = (lambda / 3.0).max(1e-12);
                    if cost <= 1e-30 {
                        break 'outer StopReason::ExactFit;
                    }
                    if rel < s.ftol {
                        break 'outer StopReason::CostChange;
                    }
                    if snorm < s.xtol * (xnorm + s.xtol) {
                        break 'outer StopReason::StepSize;
                    }
                    break;
                }
                lambda *= 4.0;
                if lambda > 1e12 {
                    break 'outer StopReason::NoDescent;
                }
            }
        };
        Ok(Outcome {
            cost,
            iterations,
            stop,
        })
    }

    /// The scaled step `z = D δ` for damping λ into `self.z`, by QR of `[J D⁻¹; √λ I]`.
    fn step(&mut self, lambda: f64) -> bool {
        let (m, n) = (self.m, self.n);
        let rows = m + n;
        let sl = sqrt(lambda);
        for k in 0..n {
            let col = &mut self.aug[k * rows..(k + 1) * rows];
            for (i, c) in col[..m].iter_mut().enumerate() {
                *c = self.jac[i * n + k] / self.d[k];
            }
            col[m..].fill(0.0);
            col[m + k] = sl;
        }
        for i in 0..m {
            self.rhs[i] = -self.r[i];
        }
        self.rhs[m..].fill(0.0);
        let Some(qr) = Qr::new(&mut self.aug, &mut self.rdiag, rows, n) else {
            return false;
        };
        qr.solve_least_squares(&mut self.rhs, &mut self.z) && self.z.iter().all(|v| v.is_finite())
    }

    /// The unscaled covariance `(JᵀJ)⁻¹` at `x` into `out` (n×n, row-major), with J from
    /// the problem at x (its residuals are left in [`Lm::residuals`], its Jacobian in
    /// [`Lm::jacobian`]).
    ///
    /// An unknown whose Jacobian column is below 10⁻¹⁰ of the largest column (in norm) does
    /// not affect the residuals: it has no information, its row and column of `out` are NaN,
    /// and the others get the covariance of the problem without it. Returns `Ok(false)` when
    /// the remaining columns are still rank-deficient (a column of R below 10⁻¹² of the
    /// largest, after scaling the columns to unit norm): unknowns that the data cannot tell
    /// apart. Allocation-free.
    pub fn covariance<P: Problem + ?Sized>(
        &mut self,
        p: &mut P,
        x: &[f64],
        out: &mut [f64],
    ) -> Result<bool> {
        let (m, n) = (self.m, self.n);
        if x.len() != n || out.len() < n * n {
            return Err(Error::BufferLength {
                name: "covariance",
                expected: n * n,
                got: out.len(),
            });
        }
        self.x.copy_from_slice(x);
        p.residuals(&self.x, &mut self.r)?;
        p.jacobian(&self.x, &self.r, &mut self.jac, &mut self.scratch)?;
        // The Jacobian's own evaluations leave the problem at a perturbed point: evaluate at
        // x once more so that the problem's state is that of the solution.
        p.residuals(&self.x, &mut self.r)?;
        for k in 0..n {
            let ss: f64 = (0..m)
                .map(|i| self.jac[i * n + k] * self.jac[i * n + k])
                .sum();
            self.d[k] = sqrt(ss);
        }
        let largest = self.d.iter().fold(0.0f64, |a, &b| a.max(b));
        if !largest.is_finite() {
            return Ok(false);
        }
        // The live columns, scaled to unit norm and packed; `z[k]` marks column k live.
        let mut live = 0;
        for k in 0..n {
            let alive = self.d[k] > 1e-10 * largest;
            self.z[k] = if alive { 1.0 } else { 0.0 };
            if alive {
                let col = &mut self.aug[live * m..(live + 1) * m];
                for (i, c) in col.iter_mut().enumerate() {
                    *c = self.jac[i * n + k] / self.d[k];
                }
                live += 1;
            }
        }
        out[..n * n].fill(f64::NAN);
        if live == 0 {
            return Ok(true);
        }
        let Some(qr) = Qr::new(&mut self.aug[..m * live], &mut self.rdiag[..live], m, live) else {
            return Ok(false);
        };
        if !qr.is_full_rank(1e-12) || !qr.inverse_gram(&mut self.gram, &mut self.cov_work) {
            return Ok(false);
        }
        // Scatter the live covariance (live×live in `gram`) into out, unscaling.
        let (mut a_live, z, d) = (0, &self.z, &self.d);
        for a in 0..n {
            if z[a] == 0.0 {
                continue;
            }
            let mut b_live = 0;
            for b in 0..n {
                if z[b] == 0.0 {
                    continue;
                }
                out[a * n + b] = self.gram[a_live * live + b_live] / (d[a] * d[b]);
                b_live += 1;
            }
            a_live += 1;
        }
        Ok(true)
    }
}

fn sum_sq(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}
