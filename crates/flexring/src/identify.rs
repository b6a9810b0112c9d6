//! Parameter identification: fit a tire's ring parameters to measured signals.
//!
//! Section 4 of the paper identifies EI, k_w, k_v and k_x (Tables 3 and 4) by minimising the
//! RMSE between measured and simulated signals, without saying how. flexring does it with a
//! bounded Levenberg–Marquardt on several **records** at once (one tire, several loads and
//! speeds), which all share one parameter set.
//!
//! ## The problem
//! Each [`Record`] is one test condition (Fz, speed, slip or measured Fx, optional pressure)
//! with samples of one signal: the strain at the sensor offset, the radial displacement (the
//! rim laser's `dz`, which is w) or the accelerometer's radial reading, against the
//! fixed-frame angle or against time. The residual of sample i of record r is
//! `(model_i − measured_i) / s_r`, with `s_r` the RMS of the record's measured signal, so that
//! records of different units and sizes weigh alike. The model for a sample at time t is
//! taken at `φ = φ_r0 + Ω t`.
//!
//! ## The solver
//! - Unknowns: the chosen parameter keys, as `θ = ln p` (all fit parameters are positive),
//!   bounded to `p_start · [10⁻³, 10³]`; optionally, per record, the angular offset `φ_r0`
//!   \[rad\] (a measured signal is never aligned to φ = 0) and the patch half-angle.
//! - Jacobian: central differences in θ with step 10⁻⁵ (a relative step of 10⁻⁵ in p,
//!   truncation error ~10⁻¹⁰), 2 evaluations per unknown.
//! - Step: `(JᵀJ + λ diag JᵀJ) δ = −Jᵀr` (Marquardt's scaling) by Cholesky; λ falls ×1/3 on
//!   success and rises ×4 on failure.
//! - Stops when the relative cost change falls below `ftol`, the step below `xtol`, the
//!   gradient vanishes, or after `max_iterations`.
//! - Multi-start: from the start values, then from them scaled by 0.7 and 1.4, keeping the
//!   best; a start that already fits to the noise-free level (RMS residual below 10⁻⁹ of the
//!   signal) ends the search.
//! - At the optimum: `cov(θ) = s² (JᵀJ)⁻¹` with `s² = SSR / (N − n_unknowns)`, the standard
//!   error of `p` is `p·σ_θ` (delta method), and the correlation matrix follows; parameters
//!   correlated beyond 0.98, or a `JᵀJ` that is singular to 10⁻¹², are reported as not
//!   identifiable.

use crate::contact::PatchSpec;
use crate::math::sqrt;
use crate::model::check_sensor_offset;
use crate::sensor::wrap_angle;
use crate::{Error, LoadCase, LoadModel, Model, ModelConfig, Params, Result};
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

/// The keys that can be fitted.
pub const FITTABLE: [&str; 9] = [
    "ei", "k_w", "k_v", "k_x", "c_w", "c_v", "mu_s", "mu_d", "p0",
];

/// What a record measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Circumferential strain at the sensor offset \[-\] (INT1).
    Strain,
    /// Radial displacement w \[m\]: the rim laser's `dz` (INT2).
    RadialDisplacement,
    /// The accelerometer's radial reading \[m/s²\] (see [`crate::sensor`]; no gravity).
    RadialAcceleration,
}

/// The longitudinal condition of a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Longitudinal {
    /// A known slip ratio (SAE/ISO sign).
    Slip(f64),
    /// A measured longitudinal force Fx \[N\] (positive forward): the slip that gives it is
    /// solved at every evaluation.
    Force(f64),
}

/// One test condition with its measured signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// A name for reports (the file name).
    pub name: String,
    /// Vertical load Fz \[N\].
    pub fz_n: f64,
    /// Rolling speed V \[m/s\] (needed for time records and with damping).
    pub speed_mps: f64,
    /// Slip or measured Fx.
    pub longitudinal: Longitudinal,
    /// Inflation pressure of this test \[Pa\], overriding the parameter set's `p0`.
    pub p0: Option<f64>,
    /// What was measured.
    pub signal: Signal,
    /// Strain gauge or accelerometer offset y \[m\] (default −h/2).
    pub sensor_offset_m: Option<f64>,
    /// True when `x` holds times \[s\], false for fixed-frame angles \[rad\].
    pub x_is_time: bool,
    /// The abscissae: angles \[rad\] or times \[s\], increasing.
    pub x: Vec<f64>,
    /// The measured values, in the signal's SI unit.
    pub y: Vec<f64>,
    /// Fit this record's angular offset.
    pub fit_offset: bool,
    /// Fit this record's patch half-angle (instead of the geometric rule).
    pub fit_patch: bool,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitConfig {
    /// Highest mode number of the model.
    pub modes: usize,
    /// Load steps of the model.
    pub load_steps: usize,
    /// Relative cost change that stops the solver.
    pub ftol: f64,
    /// Relative step size that stops the solver.
    pub xtol: f64,
    /// Iteration limit per start.
    pub max_iterations: usize,
    /// Number of starts (1 to 3).
    pub starts: usize,
}

impl Default for FitConfig {
    fn default() -> Self {
        FitConfig {
            modes: 30,
            load_steps: 100,
            ftol: 1e-12,
            xtol: 1e-10,
            max_iterations: 100,
            starts: 3,
        }
    }
}

/// Per-record outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordFit {
    /// The record's name.
    pub name: String,
    /// Samples.
    pub samples: usize,
    /// RMS of (model − measured), in the signal's unit.
    pub rmse: f64,
    /// The angular offset used \[rad\] (fitted or from the record).
    pub offset_rad: f64,
    /// The patch half-angle of the final solve \[rad\].
    pub patch_half_angle_rad: f64,
    /// The slip of the final solve (given, or solved from Fx).
    pub slip: f64,
    /// The model's signal at the record's samples, at the optimum.
    pub fitted: Vec<f64>,
}

/// The result of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The full parameter set with the fitted values.
    pub params: Params,
    /// The fitted keys, in the order of the vectors below.
    pub keys: Vec<&'static str>,
    /// Their fitted values (SI).
    pub values: Vec<f64>,
    /// Their standard errors (SI).
    pub std_errors: Vec<f64>,
    /// Correlation matrix of the fitted keys.
    pub correlation: Vec<Vec<f64>>,
    /// Overall RMS residual, normalised by each record's signal RMS \[-\].
    pub rmse_normalised: f64,
    /// Overall RMS residual in the signal unit (meaningful when all records measure the
    /// same signal).
    pub rmse: f64,
    /// Per record.
    pub records: Vec<RecordFit>,
    /// Levenberg–Marquardt iterations (all starts).
    pub iterations: usize,
    /// Residual evaluations (all starts, Jacobians included).
    pub evaluations: usize,
    /// Why the best start stopped.
    pub stop_reason: &'static str,
    /// Identifiability warnings.
    pub warnings: Vec<String>,
}

struct Unknowns {
    keys: Vec<&'static str>,
    offsets: Vec<Option<usize>>,
    patches: Vec<Option<usize>>,
    n: usize,
}

/// The fitting machinery for one set of records: one model per record, built once.
struct Problem<'a> {
    base: Params,
    records: &'a [Record],
    models: Vec<Model>,
    scales: Vec<f64>,
    offsets0: Vec<f64>,
    u: Unknowns,
    phi: Vec<Vec<f64>>,
    out: Vec<Vec<f64>>,
    scratch: Vec<Vec<f64>>,
    evaluations: usize,
    last_patch: Vec<f64>,
    last_slip: Vec<f64>,
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidInput {
        name,
        value,
        reason,
    }
}

impl<'a> Problem<'a> {
    fn new(base: &Params, records: &'a [Record], keys: &[&str], cfg: &FitConfig) -> Result<Self> {
        base.validate()?;
        if records.is_empty() {
            return Err(invalid("records", 0.0, "a fit needs at least one record"));
        }
        let mut fit_keys = Vec::new();
        for k in keys {
            match FITTABLE.iter().find(|f| *f == k) {
                Some(f) if !fit_keys.contains(f) => fit_keys.push(*f),
                Some(_) => return Err(invalid("fit", 0.0, "a parameter is listed twice")),
                None => {
                    return Err(Error::UnknownKey {
                        key: k.to_string(),
                        known: "ei, k_w, k_v, k_x, c_w, c_v, mu_s, mu_d, p0",
                    });
                }
            }
        }
        if fit_keys.is_empty() {
            return Err(invalid("fit", 0.0, "choose at least one parameter to fit"));
        }
        if fit_keys.contains(&"p0") && records.iter().any(|r| r.p0.is_some()) {
            return Err(invalid(
                "p0",
                0.0,
                "p0 cannot be fitted when records give their own pressure",
            ));
        }
        let mut n = fit_keys.len();
        let mut offsets = vec![];
        let mut patches = vec![];
        let mut models = vec![];
        let mut scales = vec![];
        let mut offsets0 = vec![];
        for r in records {
            check_record(r, base)?;
            offsets.push(r.fit_offset.then(|| {
                n += 1;
                n - 1
            }));
            patches.push(r.fit_patch.then(|| {
                n += 1;
                n - 1
            }));
            let mut p = *base;
            if let Some(p0) = r.p0 {
                p.p0 = p0;
            }
            models.push(Model::new(
                &p,
                ModelConfig {
                    speed_mps: r.speed_mps,
                    modes: cfg.modes,
                    load_steps: cfg.load_steps,
                },
            )?);
            let rms = sqrt(r.y.iter().map(|v| v * v).sum::<f64>() / r.y.len() as f64);
            if rms <= 0.0 {
                return Err(invalid(
                    "signal",
                    0.0,
                    "a record's signal is zero everywhere",
                ));
            }
            scales.push(rms);
            offsets0.push(initial_offset(r, base.radius));
        }
        let total: usize = records.iter().map(|r| r.y.len()).sum();
        if total <= n {
            return Err(invalid(
                "samples",
                total as f64,
                "fewer samples than unknowns",
            ));
        }
        Ok(Problem {
            base: *base,
            records,
            phi: records.iter().map(|r| vec![0.0; r.y.len()]).collect(),
            out: records.iter().map(|r| vec![0.0; r.y.len()]).collect(),
            scratch: records.iter().map(|r| vec![0.0; 2 * r.y.len()]).collect(),
            models,
            scales,
            offsets0,
            u: Unknowns {
                keys: fit_keys,
                offsets,
                patches,
                n,
            },
            evaluations: 0,
            last_patch: vec![0.0; records.len()],
            last_slip: vec![0.0; records.len()],
        })
    }

    fn total(&self) -> usize {
        self.records.iter().map(|r| r.y.len()).sum()
    }

    fn params_of(&self, theta: &[f64]) -> Result<Params> {
        let mut p = self.base;
        for (k, key) in self.u.keys.iter().enumerate() {
            p.set(key, libm::exp(theta[k]))?;
        }
        p.validate()?;
        Ok(p)
    }

    /// The start vector: log parameters, offsets, log patch half-angles (geometric at start).
    fn start(&mut self) -> Result<Vec<f64>> {
        let mut t = vec![0.0; self.u.n];
        for (k, key) in self.u.keys.iter().enumerate() {
            let v = self.base.get(key)?;
            // Damping may start at zero; a small positive start keeps the log finite.
            let v = if v > 0.0 { v } else { 1.0 };
            t[k] = libm::log(v);
        }
        for r in 0..self.records.len() {
            if let Some(i) = self.u.offsets[r] {
                t[i] = self.offsets0[r];
            }
            if let Some(i) = self.u.patches[r] {
                let fz = self.records[r].fz_n;
                t[i] = libm::log(self.models[r].geometric_patch(fz)?.phi_r);
            }
        }
        Ok(t)
    }

    /// Fills the normalised residuals into `res`.
    fn residuals(&mut self, theta: &[f64], res: &mut [f64]) -> Result<()> {
        self.evaluations += 1;
        let params = self.params_of(theta)?;
        let mut at = 0;
        for r in 0..self.records.len() {
            let rec = &self.records[r];
            let mut p = params;
            if let Some(p0) = rec.p0 {
                p.p0 = p0;
            }
            let model = &mut self.models[r];
            model.set_params(&p)?;
            let patch = match self.u.patches[r] {
                Some(i) => {
                    let a = libm::exp(theta[i]);
                    if a >= core::f64::consts::FRAC_PI_2 {
                        return Err(invalid("patch_half_angle_rad", a, "above pi/2"));
                    }
                    a
                }
                None => model.geometric_patch(rec.fz_n)?.phi_r,
            };
            let slip = match rec.longitudinal {
                Longitudinal::Slip(s) => s,
                Longitudinal::Force(fx) => slip_for_force(model, rec.fz_n, fx, patch)?,
            };
            model.solve(&LoadCase {
                fz_n: rec.fz_n,
                slip,
                load: LoadModel::Distributed,
                patch: PatchSpec::HalfAngle(patch),
            })?;
            self.last_patch[r] = patch;
            self.last_slip[r] = slip;
            let offset = match self.u.offsets[r] {
                Some(i) => theta[i],
                None => self.offsets0[r],
            };
            let omega = rec.speed_mps / p.radius;
            for (phi, x) in self.phi[r].iter_mut().zip(&rec.x) {
                *phi = wrap_angle(if rec.x_is_time {
                    offset + omega * x
                } else {
                    offset + x
                });
            }
            let y = rec.sensor_offset_m.unwrap_or(-p.h / 2.0);
            model_signal(
                model,
                rec.signal,
                &self.phi[r],
                y,
                omega,
                &mut self.out[r],
                &mut self.scratch[r],
            )?;
            let s = self.scales[r];
            for (i, (m, v)) in self.out[r].iter().zip(&rec.y).enumerate() {
                res[at + i] = (m - v) / s;
            }
            at += rec.y.len();
        }
        Ok(())
    }
}

/// The signal of a solved model at angles `phi`, into `out`; `scratch` holds 2·len.
fn model_signal(
    model: &Model,
    signal: Signal,
    phi: &[f64],
    y: f64,
    omega: f64,
    out: &mut [f64],
    scratch: &mut [f64],
) -> Result<()> {
    let n = phi.len();
    let (a, b) = scratch.split_at_mut(n);
    let r = model.params().radius;
    match signal {
        Signal::Strain => model.response().evaluate(phi, y, a, b, out),
        Signal::RadialDisplacement => model.response().evaluate(phi, y, out, b, a),
        Signal::RadialAcceleration => {
            // G = w + w'' is the strain at the offset y = −R² (ε = −(y/R²) G).
            model.response().evaluate(phi, -r * r, a, b, out)?;
            let om2 = omega * omega;
            for g in out.iter_mut() {
                *g = om2 * (r + y) - om2 * (1.0 + 2.0 * y / r) * *g;
            }
            Ok(())
        }
    }
}

/// The slip whose brush force is `fx` \[N\] on the patch `phi_r`, by bisection on \[−1, 1\]
/// (the brush force is monotone in slip).
fn slip_for_force(model: &mut Model, fz: f64, fx: f64, phi_r: f64) -> Result<f64> {
    let force = |m: &mut Model, s: f64| -> Result<f64> {
        m.solve(&LoadCase {
            fz_n: fz,
            slip: s,
            load: LoadModel::Distributed,
            patch: PatchSpec::HalfAngle(phi_r),
        })
        .map(|x| x.fx_n)
    };
    let (mut lo, mut hi) = (-1.0, 1.0);
    if fx <= force(model, lo)? || fx >= force(model, hi)? {
        return Err(invalid(
            "fx_n",
            fx,
            "the measured Fx is beyond what the brush model can transmit (mu_d Fz)",
        ));
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if force(model, mid)? < fx {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The offset that puts the record's patch passage (strain peak, deepest w, a_r dip) at
/// φ = 0: `−Ω t_peak` for a time record (Ω = V/R with the start radius), 0 for angles.
fn initial_offset(r: &Record, radius: f64) -> f64 {
    if !r.x_is_time {
        return 0.0;
    }
    let sign = match r.signal {
        Signal::Strain => 1.0,
        _ => -1.0,
    };
    let mut best = 0;
    for i in 0..r.y.len() {
        if sign * r.y[i] > sign * r.y[best] {
            best = i;
        }
    }
    -(r.speed_mps / radius) * r.x[best]
}

fn check_record(r: &Record, base: &Params) -> Result<()> {
    if r.x.len() != r.y.len() {
        return Err(Error::BufferLength {
            name: "record samples",
            expected: r.x.len(),
            got: r.y.len(),
        });
    }
    if r.y.len() < 8 {
        return Err(invalid(
            "samples",
            r.y.len() as f64,
            "a record needs at least 8 samples",
        ));
    }
    if !r.fz_n.is_finite() || r.fz_n <= 0.0 {
        return Err(invalid(
            "fz_n",
            r.fz_n,
            "vertical load must be finite and positive",
        ));
    }
    if !r.speed_mps.is_finite() || r.speed_mps < 0.0 {
        return Err(invalid(
            "speed_mps",
            r.speed_mps,
            "speed must be finite and not negative",
        ));
    }
    if r.x_is_time && r.speed_mps <= 0.0 {
        return Err(invalid(
            "speed_mps",
            r.speed_mps,
            "a record against time needs a positive speed",
        ));
    }
    if let Some(y) = r.sensor_offset_m {
        check_sensor_offset(y, base)?;
    }
    if let Some(bad) = r.x.iter().chain(&r.y).find(|v| !v.is_finite()) {
        return Err(invalid(
            "samples",
            *bad,
            "a record holds a non-finite value",
        ));
    }
    if r.x.windows(2).any(|w| w[1] <= w[0]) {
        return Err(invalid(
            "samples",
            0.0,
            "record abscissae must increase strictly",
        ));
    }
    Ok(())
}

/// Solves `A x = b` for a symmetric positive definite A (n×n, row-major) by Cholesky, in place
/// (A is overwritten). Returns false when A is not positive definite.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = sqrt(d);
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// The inverse of a symmetric positive definite matrix (by n Cholesky solves).
fn spd_inverse(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut inv = vec![0.0; n * n];
    for c in 0..n {
        let mut m = a.to_vec();
        let mut e = vec![0.0; n];
        e[c] = 1.0;
        if !cholesky_solve(&mut m, &mut e, n) {
            return None;
        }
        for r in 0..n {
            inv[r * n + c] = e[r];
        }
    }
    Some(inv)
}

struct LmOutcome {
    theta: Vec<f64>,
    cost: f64,
    iterations: usize,
    stop: &'static str,
}

fn jacobian(p: &mut Problem, theta: &[f64], jac: &mut [f64], m: usize) -> Result<()> {
    let n = p.u.n;
    let h = 1e-5;
    let mut rp = vec![0.0; m];
    let mut rm = vec![0.0; m];
    let mut t = theta.to_vec();
    for k in 0..n {
        t[k] = theta[k] + h;
        p.residuals(&t, &mut rp)?;
        t[k] = theta[k] - h;
        p.residuals(&t, &mut rm)?;
        t[k] = theta[k];
        for i in 0..m {
            jac[i * n + k] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    Ok(())
}

fn lm(
    p: &mut Problem,
    theta0: Vec<f64>,
    lo: &[f64],
    hi: &[f64],
    cfg: &FitConfig,
) -> Result<LmOutcome> {
    let n = p.u.n;
    let m = p.total();
    let mut theta = theta0;
    let mut r = vec![0.0; m];
    p.residuals(&theta, &mut r)?;
    let mut cost: f64 = r.iter().map(|v| v * v).sum();
    let mut jac = vec![0.0; m * n];
    let mut lambda = 1e-3;
    let mut trial = vec![0.0; n];
    let mut rt = vec![0.0; m];
    let mut stop = "iteration limit";
    let mut iterations = 0;
    'outer: while iterations < cfg.max_iterations {
        iterations += 1;
        jacobian(p, &theta, &mut jac, m)?;
        let mut jtj = vec![0.0; n * n];
        let mut g = vec![0.0; n];
        for i in 0..m {
            let row = &jac[i * n..(i + 1) * n];
            for a in 0..n {
                g[a] += row[a] * r[i];
                for b in 0..=a {
                    jtj[a * n + b] += row[a] * row[b];
                }
            }
        }
        for a in 0..n {
            for b in 0..a {
                jtj[b * n + a] = jtj[a * n + b];
            }
        }
        if g.iter().all(|x| x.abs() <= 1e-15 * (1.0 + cost)) {
            stop = "gradient vanished";
            break;
        }
        loop {
            let mut a = jtj.clone();
            for k in 0..n {
                a[k * n + k] += lambda * jtj[k * n + k].max(1e-12);
            }
            let mut step: Vec<f64> = g.iter().map(|x| -x).collect();
            if !cholesky_solve(&mut a, &mut step, n) {
                lambda *= 4.0;
                if lambda > 1e12 {
                    stop = "damping limit: no descent direction";
                    break 'outer;
                }
                continue;
            }
            for k in 0..n {
                trial[k] = (theta[k] + step[k]).clamp(lo[k], hi[k]);
            }
            let ok = p.residuals(&trial, &mut rt).is_ok();
            let tcost: f64 = if ok {
                rt.iter().map(|v| v * v).sum()
            } else {
                f64::INFINITY
            };
            if tcost < cost {
                let rel = (cost - tcost) / cost.max(1e-300);
                let snorm = sqrt(step.iter().map(|s| s * s).sum::<f64>());
                let tnorm = sqrt(theta.iter().map(|t| t * t).sum::<f64>());
                theta.copy_from_slice(&trial);
                r.copy_from_slice(&rt);
                cost = tcost;
                lambda = (lambda / 3.0).max(1e-12);
                if rel < cfg.ftol {
                    stop = "relative cost change below ftol";
                    break 'outer;
                }
                if snorm < cfg.xtol * (tnorm + cfg.xtol) {
                    stop = "step below xtol";
                    break 'outer;
                }
                if cost <= 1e-30 {
                    stop = "exact fit";
                    break 'outer;
                }
                break;
            }
            lambda *= 4.0;
            if lambda > 1e12 {
                stop = "damping limit: no step lowers the cost";
                break 'outer;
            }
        }
    }
    Ok(LmOutcome {
        theta,
        cost,
        iterations,
        stop,
    })
}

/// Fits the parameters `keys` (from [`FITTABLE`]) of `start` to `records`.
pub fn fit(
    start: &Params,
    keys: &[&str],
    records: &[Record],
    cfg: &FitConfig,
) -> Result<FitReport> {
    let mut p = Problem::new(start, records, keys, cfg)?;
    let theta0 = p.start()?;
    let n = p.u.n;
    let nk = p.u.keys.len();
    let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
    for k in 0..nk {
        lo[k] = theta0[k] - libm::log(1e3);
        hi[k] = theta0[k] + libm::log(1e3);
    }
    for r in 0..records.len() {
        if let Some(i) = p.u.patches[r] {
            lo[i] = libm::log(1e-4);
            hi[i] = libm::log(core::f64::consts::FRAC_PI_2 - 1e-6);
        }
    }
    let mut best: Option<LmOutcome> = None;
    let mut iterations = 0;
    let m = p.total();
    for (s, scale) in [1.0, 0.7, 1.4]
        .iter()
        .enumerate()
        .take(cfg.starts.clamp(1, 3))
    {
        let mut t0 = theta0.clone();
        for v in t0.iter_mut().take(nk) {
            *v += libm::log(*scale);
        }
        let out = match lm(&mut p, t0, &lo, &hi, cfg) {
            Ok(o) => o,
            Err(e) if s == 0 => return Err(e),
            Err(_) => continue,
        };
        iterations += out.iterations;
        let better = best.as_ref().is_none_or(|b| out.cost < b.cost);
        let done = sqrt(out.cost / m as f64) < 1e-9;
        if better {
            best = Some(out);
        }
        if done {
            break;
        }
    }
    let best = best.expect("the first start either succeeds or returns its error");
    // Statistics at the optimum.
    let mut r = vec![0.0; m];
    p.residuals(&best.theta, &mut r)?;
    let mut jac = vec![0.0; m * n];
    jacobian(&mut p, &best.theta, &mut jac, m)?;
    let mut jtj = vec![0.0; n * n];
    for i in 0..m {
        for a in 0..n {
            for b in 0..n {
                jtj[a * n + b] += jac[i * n + a] * jac[i * n + b];
            }
        }
    }
    let s2 = best.cost / (m - n) as f64;
    let params = p.params_of(&best.theta)?;
    let values: Vec<f64> =
        p.u.keys
            .iter()
            .map(|k| params.get(k).unwrap_or(f64::NAN))
            .collect();
    let mut warnings = vec![];
    let (std_errors, correlation) = match spd_inverse(&jtj, n) {
        Some(inv) => {
            let se: Vec<f64> = (0..nk)
                .map(|k| values[k] * sqrt((s2 * inv[k * n + k]).max(0.0)))
                .collect();
            let corr: Vec<Vec<f64>> = (0..nk)
                .map(|a| {
                    (0..nk)
                        .map(|b| inv[a * n + b] / sqrt(inv[a * n + a] * inv[b * n + b]))
                        .collect()
                })
                .collect();
            for (a, row) in corr.iter().enumerate() {
                for (b, c) in row.iter().enumerate().take(a) {
                    if c.abs() > 0.98 {
                        warnings.push(alloc::format!(
                            "`{}` and `{}` are correlated at {:.3}: the records cannot tell them apart",
                            p.u.keys[a],
                            p.u.keys[b],
                            c
                        ));
                    }
                }
            }
            (se, corr)
        }
        None => {
            warnings.push(
                "the Jacobian is singular: some fitted parameters do not affect the records".into(),
            );
            (vec![f64::NAN; nk], vec![vec![f64::NAN; nk]; nk])
        }
    };
    let mut records_out = vec![];
    let mut at = 0;
    let mut ssr_unit = 0.0;
    for (i, rec) in records.iter().enumerate() {
        let k = rec.y.len();
        let s = p.scales[i];
        let ssr: f64 = r[at..at + k].iter().map(|v| v * v * s * s).sum();
        ssr_unit += ssr;
        records_out.push(RecordFit {
            name: rec.name.clone(),
            samples: k,
            rmse: sqrt(ssr / k as f64),
            offset_rad: match p.u.offsets[i] {
                Some(j) => best.theta[j],
                None => p.offsets0[i],
            },
            patch_half_angle_rad: p.last_patch[i],
            slip: p.last_slip[i],
            fitted: p.out[i].clone(),
        });
        at += k;
    }
    Ok(FitReport {
        params,
        keys: p.u.keys.clone(),
        values,
        std_errors,
        correlation,
        rmse_normalised: sqrt(best.cost / m as f64),
        rmse: sqrt(ssr_unit / m as f64),
        records: records_out,
        iterations,
        evaluations: p.evaluations,
        stop_reason: best.stop,
        warnings,
    })
}
