//! Parameter identification: fit a tire's ring parameters to measured signals.
//!
//! Section 4 of the paper identifies EI, k_w, k_v and k_x (Tables 3 and 4) by minimising the
//! RMSE between measured and simulated signals, without saying how. flexring does it with a
//! bounded Levenberg–Marquardt on several **records** at once (one tire, several loads and
//! speeds), which all share one parameter set.
//!
//! ## The problem
//! Each [`Record`] is one test condition (Fz, speed, slip or measured Fx, optional pressure)
//! with samples of one sensor's first channel ([`SensorKind`]): the strain at the sensor
//! offset, the rim laser's `dz` (which is w) or the accelerometer's radial reading, against
//! the fixed-frame angle or against time. The model's reading is the one the sampler makes:
//! the sensor's modal fields ([`SensorKind::field_weights`]) turned into its reading
//! ([`SensorKind::readings`], exact for the accelerometer). The residual of sample i of record r is
//! `(model_i − measured_i) / s_r`, with `s_r` the RMS of the record's measured signal, so that
//! records of different units and sizes weigh alike. The model for a sample at time t is
//! taken at `φ = φ_r0 + Ω t`.
//!
//! ## The solver
//! - Unknowns: the chosen parameter keys, as `θ = ln p` (all fit parameters are positive),
//!   bounded to `p_start · [10⁻³, 10³]`; optionally, per record, the angular offset `φ_r0`
//!   \[rad\] (a measured signal is never aligned to φ = 0) and the patch half-angle.
//! - Jacobian: central differences in θ with step `10⁻⁵·max(|θ|, 1)` (truncation error
//!   ~10⁻¹⁰), 2 evaluations per unknown.
//! - Solver: the general Levenberg–Marquardt of [`super::lm`] (its step by QR of the scaled
//!   Jacobian, Marquardt's scaling, box bounds), which stops on `ftol`, `xtol`, a vanishing
//!   gradient or `max_iterations` and says which in a [`StopReason`].
//! - Multi-start: from the start values, then from them scaled by 0.7 and 1.4, keeping the
//!   best; a start that already fits to the noise-free level (RMS residual below 10⁻⁹ of the
//!   signal) ends the search.
//! - At the optimum: `cov(θ) = s² (JᵀJ)⁻¹` (from the QR of J, [`super::lm::Lm::covariance`])
//!   with `s² = SSR / (N − n_unknowns)`, the standard
//!   error of `p` is `p·σ_θ` (delta method), and the correlation matrix follows; parameters
//!   correlated beyond 0.98, or a J whose scaled R factor is singular to 10⁻¹², are reported
//!   as not identifiable; a parameter whose Jacobian column vanishes (10⁻¹⁰ of the largest)
//!   has no information and no standard error, and the others keep theirs. The report's
//!   per-record signals, patches and slips are those of a final evaluation at the optimum.
//! - `converged` only when the solver met a test, no fitted key ended on its bound and every
//!   standard error is finite; each failure is a warning.

use super::lm::{self, Lm, StopReason};
use crate::math::sqrt;
use crate::sensor::{Placement, SensorKind, wrap_angle};
use crate::{Error, LoadModel, Model, ModelConfig, Params, Result};
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

pub mod lab;
pub mod lateral;
mod records;
mod report;

pub use lab::{LabKind, LabRecord};
pub use lateral::{LATERAL_FITTABLE, LateralRecord};
use records::{check_record, initial_offset, load_case, slip_for_force};
pub use report::{FitReport, RecordFit};

/// The keys that can be fitted: the in-plane ones, then the out-of-plane ones
/// ([`LATERAL_FITTABLE`], from records with a lateral channel).
pub const FITTABLE: [&str; 14] = [
    "ei",
    "k_w",
    "k_v",
    "k_x",
    "c_w",
    "c_v",
    "mu_s",
    "mu_d",
    "p0",
    "ei_lat",
    "gj",
    "k_y",
    "k_theta",
    "k_y_tread",
];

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
    /// Rolling speed \[km/h\] (needed for time records and with damping).
    pub speed_kmh: f64,
    /// Slip or measured Fx.
    pub longitudinal: Longitudinal,
    /// Inflation pressure of this test \[Pa\] (the record's condition `p0_pa`), overriding
    /// the parameter set's `p0`.
    pub p0_pa: Option<f64>,
    /// The sensor whose first channel was measured (strain, laser dz or radial
    /// acceleration; the accelerometer record has no gravity).
    pub sensor: SensorKind,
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
    /// Its lateral channel, when it was made under a slip angle ([`lateral`]).
    pub lateral: Option<LateralRecord>,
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
    /// The contact load model of every record's solve (the unilateral contact by default, on
    /// the ring of `modes` modes, as a record made with those modes; it finds its own patch,
    /// so `fit_patch` does not go with it).
    pub load: LoadModel,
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
            load: LoadModel::default(),
        }
    }
}

struct Unknowns {
    keys: Vec<&'static str>,
    offsets: Vec<Option<usize>>,
    patches: Vec<Option<usize>>,
    n: usize,
}

/// The fitting machinery for one set of records: one model per record, built once.
struct FitProblem<'a> {
    base: Params,
    records: &'a [Record],
    /// The lab records ([`lab`]), each with its model at rest and its last values.
    lab: &'a [LabRecord],
    lab_models: Vec<Model>,
    lab_out: Vec<Vec<f64>>,
    models: Vec<Model>,
    scales: Vec<f64>,
    offsets0: Vec<f64>,
    u: Unknowns,
    phi: Vec<Vec<f64>>,
    out: Vec<Vec<f64>>,
    /// The accelerometer's second and third fields at each record's samples.
    fields: Vec<[Vec<f64>; 2]>,
    evaluations: usize,
    load: LoadModel,
    last_patch: Vec<f64>,
    last_slip: Vec<f64>,
    /// The records' lateral channels.
    lateral: lateral::LateralFits,
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidInput {
        name,
        value,
        reason,
    }
}

impl<'a> FitProblem<'a> {
    fn new(
        base: &Params,
        records: &'a [Record],
        lab: &'a [LabRecord],
        keys: &[&str],
        cfg: &FitConfig,
    ) -> Result<Self> {
        base.validate()?;
        if records.is_empty() && lab.is_empty() {
            return Err(Error::InvalidChoice {
                name: "records",
                reason: "a fit needs at least one record",
            });
        }
        let mut fit_keys = Vec::new();
        for k in keys {
            match FITTABLE.iter().find(|f| *f == k) {
                Some(f) if !fit_keys.contains(f) => fit_keys.push(*f),
                Some(_) => {
                    return Err(Error::DuplicateKey {
                        name: "fit",
                        key: k.to_string(),
                    });
                }
                None => {
                    return Err(Error::UnknownKey {
                        key: k.to_string(),
                        known: &FITTABLE,
                    });
                }
            }
        }
        if fit_keys.is_empty() {
            return Err(Error::InvalidChoice {
                name: "fit",
                reason: "choose at least one parameter to fit",
            });
        }
        if fit_keys.contains(&"p0") && records.iter().any(|r| r.p0_pa.is_some()) {
            return Err(Error::InvalidChoice {
                name: "p0",
                reason: "p0 cannot be fitted when records give their own pressure: remove \
                         their `# p0_pa=` lines (or the `p0_pa=` of --data FILE:...) to fit one \
                         pressure to them all",
            });
        }
        if cfg.load == LoadModel::Unilateral && records.iter().any(|r| r.fit_patch) {
            return Err(Error::InvalidChoice {
                name: "fit_patch",
                reason: "the unilateral contact finds its own patch: it cannot be fitted",
            });
        }
        let lateral = lateral::LateralFits::new(records, base)?;
        if let Some(k) = fit_keys.iter().find(|k| LATERAL_FITTABLE.contains(k))
            && lateral.index.is_empty()
        {
            return Err(Error::InvalidChoice {
                name: k,
                reason: "an out-of-plane key is fitted to lateral channels: give a record made \
                         under a slip angle with its strain_diff or a_y_mps2",
            });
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
            if let Some(p0) = r.p0_pa {
                p.p0 = p0;
            }
            let mut model = Model::new(
                &p,
                ModelConfig {
                    speed_kmh: r.speed_kmh,
                    modes: cfg.modes,
                    load_steps: cfg.load_steps,
                },
            )?;
            if cfg.load == LoadModel::Unilateral {
                model.prepare_unilateral()?;
            }
            models.push(model);
            let rms = sqrt(r.y.iter().map(|v| v * v).sum::<f64>() / r.y.len() as f64);
            if rms <= 0.0 {
                return Err(Error::InvalidChoice {
                    name: "signal",
                    reason: "a record's signal is zero everywhere",
                });
            }
            scales.push(rms);
            offsets0.push(initial_offset(r, base.radius));
        }
        let mut lab_models = vec![];
        for l in lab {
            l.check(cfg.modes)?;
            lab_models.push(lab::lab_model(base, cfg.modes, cfg.load_steps, cfg.load)?);
        }
        let total: usize = records.iter().map(|r| r.y.len()).sum::<usize>()
            + lab.iter().map(|l| l.y.len()).sum::<usize>()
            + lateral.total(records);
        if total <= n {
            return Err(invalid(
                "samples",
                total as f64,
                "a fit needs more samples than unknowns (the fitted keys and offsets)",
            ));
        }
        Ok(FitProblem {
            base: *base,
            records,
            lab,
            lab_models,
            lab_out: lab.iter().map(|l| vec![0.0; l.y.len()]).collect(),
            phi: records.iter().map(|r| vec![0.0; r.y.len()]).collect(),
            out: records.iter().map(|r| vec![0.0; r.y.len()]).collect(),
            fields: records
                .iter()
                .map(|r| {
                    let n = if r.sensor.field_count() > 1 {
                        r.y.len()
                    } else {
                        0
                    };
                    [vec![0.0; n], vec![0.0; n]]
                })
                .collect(),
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
            load: cfg.load,
            last_patch: vec![0.0; records.len()],
            last_slip: vec![0.0; records.len()],
            lateral,
        })
    }

    fn total(&self) -> usize {
        self.records.iter().map(|r| r.y.len()).sum::<usize>()
            + self.lab.iter().map(|l| l.y.len()).sum::<usize>()
            + self.lateral.total(self.records)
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
            let v = if LATERAL_FITTABLE.contains(key) {
                lateral::start_value(&self.base, key)?
            } else {
                self.base.get(key)?
            };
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
    fn fill_residuals(&mut self, theta: &[f64], res: &mut [f64]) -> Result<()> {
        self.evaluations += 1;
        let params = self.params_of(theta)?;
        let mut at = 0;
        // The lateral channels' residuals follow the records' and the lab records'.
        let mut lat_at = self.records.iter().map(|r| r.y.len()).sum::<usize>()
            + self.lab.iter().map(|l| l.y.len()).sum::<usize>();
        let mut lat_k = 0;
        for r in 0..self.records.len() {
            let rec = &self.records[r];
            let mut p = params;
            if let Some(p0) = rec.p0_pa {
                p.p0 = p0;
            }
            let model = &mut self.models[r];
            model.set_params(&p)?;
            let load = self.load;
            // The patch: fitted, the geometric rule, or (unilateral) found by the solve.
            let patch = match (self.u.patches[r], load) {
                (Some(i), _) => {
                    let a = libm::exp(theta[i]);
                    if a >= core::f64::consts::FRAC_PI_2 {
                        return Err(invalid("patch_half_angle_rad", a, "above pi/2"));
                    }
                    a
                }
                (None, LoadModel::Unilateral) => 0.0,
                (None, _) => model.geometric_patch(rec.fz_n)?.phi_r,
            };
            let slip = match rec.longitudinal {
                Longitudinal::Slip(s) => s,
                Longitudinal::Force(fx) => slip_for_force(model, load, rec.fz_n, fx, patch)?,
            };
            let summary = model.solve(&load_case(load, rec.fz_n, slip, patch))?;
            self.last_patch[r] = summary.patch_half_angle_rad;
            self.last_slip[r] = slip;
            let offset = match self.u.offsets[r] {
                Some(i) => theta[i],
                None => self.offsets0[r],
            };
            let omega = crate::kmh_to_mps(rec.speed_kmh) / p.radius;
            for (phi, x) in self.phi[r].iter_mut().zip(&rec.x) {
                *phi = wrap_angle(if rec.x_is_time {
                    offset + omega * x
                } else {
                    offset + x
                });
            }
            let place = Placement {
                radius_m: p.radius,
                sensor_offset_m: rec.sensor_offset_m.unwrap_or(p.inner_liner_offset()),
                omega_rad_per_s: omega,
            };
            // The sensor's reading as the sampler makes it: its fields, then the readings
            // (exact for the accelerometer; the record has no gravity).
            let kind = rec.sensor;
            model.response().evaluate_series(
                &self.phi[r],
                |n| kind.field_weights(0, n, &place),
                kind.field_constant(0, &place),
                &mut self.out[r],
            )?;
            if kind.field_count() > 1 {
                let [f1, f2] = &mut self.fields[r];
                for (f, buf) in [(1, &mut *f1), (2, &mut *f2)] {
                    model.response().evaluate_series(
                        &self.phi[r],
                        |n| kind.field_weights(f, n, &place),
                        kind.field_constant(f, &place),
                        buf,
                    )?;
                }
                for (i, o) in self.out[r].iter_mut().enumerate() {
                    *o = kind.readings([*o, f1[i], f2[i]], self.phi[r][i], false).0;
                }
            }
            let s = self.scales[r];
            for (i, (m, v)) in self.out[r].iter().zip(&rec.y).enumerate() {
                res[at + i] = (m - v) / s;
            }
            at += rec.y.len();
            if let Some(l) = &rec.lateral {
                let n = l.y.len();
                self.lateral.fill(
                    lat_k,
                    rec,
                    &self.models[r],
                    &summary,
                    &self.phi[r],
                    &mut res[lat_at..lat_at + n],
                )?;
                lat_at += n;
                lat_k += 1;
            }
        }
        // The lab records: each point's value, over its σ.
        for (l, rec) in self.lab.iter().enumerate() {
            let sigma = rec.sigma();
            for (i, (x, y)) in rec.x.iter().zip(&rec.y).enumerate() {
                let v = lab::lab_value(
                    &mut self.lab_models[l],
                    &params,
                    self.load,
                    rec.kind,
                    *x,
                    rec.fz_n,
                )?;
                self.lab_out[l][i] = v;
                res[at + i] = (v - y) / sigma;
            }
            at += rec.y.len();
        }
        Ok(())
    }
}

impl lm::Problem for FitProblem<'_> {
    fn residuals(&mut self, x: &[f64], r: &mut [f64]) -> Result<()> {
        self.fill_residuals(x, r)
    }
}

impl FitProblem<'_> {
    /// The bounds of the unknowns: each log parameter within ×10⁻³..×10³ of its start, each
    /// patch half-angle within 10⁻⁴..π/2 rad, offsets free.
    fn bounds(&self, theta0: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.u.n;
        let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
        for k in 0..self.u.keys.len() {
            lo[k] = theta0[k] - libm::log(1e3);
            hi[k] = theta0[k] + libm::log(1e3);
        }
        for i in self.u.patches.iter().flatten() {
            lo[*i] = libm::log(1e-4);
            hi[*i] = libm::log(core::f64::consts::FRAC_PI_2 - 1e-6);
        }
        (lo, hi)
    }

    /// Runs LM from the start values and from them scaled by 0.7 and 1.4 (up to `starts`),
    /// keeping the best; a start that fits to the noise-free level ends the search. Returns
    /// the best unknowns, its outcome and the iterations of all starts.
    fn multistart(
        &mut self,
        lm: &mut Lm,
        theta0: &[f64],
        cfg: &FitConfig,
    ) -> Result<(Vec<f64>, lm::Outcome, usize)> {
        let settings = lm::Settings {
            ftol: cfg.ftol,
            xtol: cfg.xtol,
            max_iterations: cfg.max_iterations,
            ..lm::Settings::default()
        };
        let m = self.total();
        let nk = self.u.keys.len();
        let mut best: Option<(Vec<f64>, lm::Outcome)> = None;
        let mut iterations = 0;
        let mut t0 = theta0.to_vec();
        for (s, scale) in [1.0, 0.7, 1.4]
            .iter()
            .enumerate()
            .take(cfg.starts.clamp(1, 3))
        {
            t0.copy_from_slice(theta0);
            for v in t0.iter_mut().take(nk) {
                *v += libm::log(*scale);
            }
            let out = match lm.minimize(self, &t0, &settings) {
                Ok(o) => o,
                Err(e) if s == 0 => return Err(e),
                Err(_) => continue,
            };
            iterations += out.iterations;
            let done = sqrt(out.cost / m as f64) < 1e-9;
            if best.as_ref().is_none_or(|b| out.cost < b.1.cost) {
                best = Some((lm.x().to_vec(), out));
            }
            if done {
                break;
            }
        }
        let (theta, out) = best.ok_or(Error::InvalidChoice {
            name: "starts",
            reason: "no start of the fit could be evaluated",
        })?;
        Ok((theta, out, iterations))
    }

    /// Standard errors and the correlation of the fitted keys from `cov(θ) = s²(JᵀJ)⁻¹`, and
    /// the correlation warnings. Leaves the problem evaluated at `theta`.
    fn statistics(
        &mut self,
        lm: &mut Lm,
        theta: &[f64],
        cost: f64,
        values: &[f64],
        warnings: &mut Vec<String>,
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let (n, nk, m) = (self.u.n, self.u.keys.len(), self.total());
        let mut inv = vec![0.0; n * n];
        if !lm.covariance(self, theta, &mut inv)? {
            warnings.push(
                "the Jacobian is singular: some fitted parameters do not affect the records".into(),
            );
            return Ok((vec![f64::NAN; nk], vec![vec![f64::NAN; nk]; nk]));
        }
        let s2 = cost / (m - n) as f64;
        // A NaN diagonal: the key does not affect the records (`Lm::covariance`).
        let se: Vec<f64> = (0..nk)
            .map(|k| match inv[k * n + k] {
                v if v.is_nan() => f64::NAN,
                v => values[k] * sqrt((s2 * v).max(0.0)),
            })
            .collect();
        for (k, e) in se.iter().enumerate() {
            if e.is_nan() {
                warnings.push(alloc::format!(
                    "`{}` does not affect the records: it has no information (no standard \
                     error); fix it, or add records that excite it",
                    self.u.keys[k]
                ));
            }
        }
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
                        self.u.keys[a],
                        self.u.keys[b],
                        c
                    ));
                }
            }
        }
        Ok((se, corr))
    }
}

/// A fitted record is a misfit (the fit is not `converged`) when its residual is above this
/// many times its sample noise ([`crate::sensor::sample_noise`])...
pub const FIT_MISFIT_NOISE: f64 = 5.0;
/// ... and above this share of its signal's RMS (a noiseless record's residual is the
/// model's own discretisation, well below 1 %).
pub const FIT_MISFIT_SHARE: f64 = 0.05;

/// Fits the parameters `keys` (from [`FITTABLE`]) of `start` to `records`.
pub fn fit(
    start: &Params,
    keys: &[&str],
    records: &[Record],
    cfg: &FitConfig,
) -> Result<FitReport> {
    fit_with_lab(start, keys, records, &[], cfg)
}

/// [`fit`] to sensor `records` and `lab` records ([`lab`]: deflections, footprints, modal
/// frequencies, slip curves) in one cost, each residual over its record's noise. The report's
/// records are the sensor records, then the lab records.
pub fn fit_with_lab(
    start: &Params,
    keys: &[&str],
    records: &[Record],
    lab: &[LabRecord],
    cfg: &FitConfig,
) -> Result<FitReport> {
    let mut p = FitProblem::new(start, records, lab, keys, cfg)?;
    let theta0 = p.start()?;
    let m = p.total();
    let mut lm = Lm::new(m, p.u.n)?;
    let (lo, hi) = p.bounds(&theta0);
    lm.set_bounds(&lo, &hi)?;
    let (theta, best, iterations) = p.multistart(&mut lm, &theta0, cfg)?;
    let params = p.params_of(&theta)?;
    let values: Vec<f64> =
        p.u.keys
            .iter()
            .map(|k| params.get(k))
            .collect::<Result<_>>()?;
    let mut warnings = vec![];
    if best.stop == StopReason::IterationLimit {
        warnings.push(alloc::format!(
            "stopped at the iteration limit ({} iterations) before converging",
            cfg.max_iterations
        ));
    }
    let mut on_bound = false;
    for (k, key) in p.u.keys.iter().enumerate() {
        let side = if theta[k] <= lo[k] + 1e-9 {
            "lower (1/1000 of its start)"
        } else if theta[k] >= hi[k] - 1e-9 {
            "upper (1000 times its start)"
        } else {
            continue;
        };
        on_bound = true;
        warnings.push(alloc::format!(
            "`{key}` ended on its {side} bound: the records push it out of range"
        ));
    }
    let (std_errors, correlation) =
        p.statistics(&mut lm, &theta, best.cost, &values, &mut warnings)?;
    // `statistics` ends with an evaluation at the optimum: the residuals, signals, patches
    // and slips below are those of the solution, not of a Jacobian column.
    let (records_out, rmse) = p.record_fits(&theta, lm.residuals());
    // A record the optimum does not fit: its residual far above its own sample noise and a
    // visible share of its signal (a wrong condition, such as fz_n, fits "converged"
    // otherwise, #24 item 11).
    let mut misfit = false;
    let mut work = vec![0.0; records.iter().map(|r| r.y.len()).max().unwrap_or(0)];
    for (rec, out) in records.iter().zip(&records_out) {
        let noise = crate::sensor::sample_noise(&rec.y, &mut work);
        let rms = sqrt(rec.y.iter().map(|v| v * v).sum::<f64>() / rec.y.len().max(1) as f64);
        if out.rmse > FIT_MISFIT_NOISE * noise && out.rmse > FIT_MISFIT_SHARE * rms {
            misfit = true;
            warnings.push(alloc::format!(
                "`{}` is not fitted: its residual {:.3e} is {:.0} times its sample noise and {:.0} % \
                 of its signal (RMS): the model does not describe this record (check its \
                 conditions: fz_n, slip or fx_n, speed_kmh, p0_pa, the sensor)",
                rec.name,
                out.rmse,
                out.rmse / noise.max(f64::MIN_POSITIVE),
                100.0 * out.rmse / rms
            ));
        }
    }
    for (rec, out) in lab.iter().zip(&records_out[records.len()..]) {
        if out.rmse > FIT_MISFIT_NOISE * rec.sigma() {
            misfit = true;
            warnings.push(alloc::format!(
                "`{}` ({}) is not fitted: its residual {:.3e} is {:.0} times its noise",
                rec.name,
                rec.kind.name(),
                out.rmse,
                out.rmse / rec.sigma()
            ));
        }
    }
    let first_lateral = records.len() + lab.len();
    misfit |= p
        .lateral
        .misfits(records, &records_out[first_lateral..], &mut warnings);
    let converged =
        best.stop.converged() && !on_bound && !misfit && std_errors.iter().all(|e| e.is_finite());
    Ok(FitReport {
        params,
        keys: p.u.keys.clone(),
        values,
        std_errors,
        correlation,
        rmse_normalised: sqrt(best.cost / m as f64),
        rmse,
        records: records_out,
        iterations,
        evaluations: p.evaluations,
        stop_reason: best.stop,
        converged,
        warnings,
    })
}
