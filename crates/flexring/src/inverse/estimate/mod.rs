//! Real-time estimation: Fz, slip, Fx, the contact patch and the rim lowering from one
//! revolution of a sensor signal.
//!
//! ## Method
//! The model is linear in the modal coefficients, and a harmonic n of the response depends
//! only on the load's projection on mode n (eq. 15), not on how many modes are kept. So the
//! estimator compares the revolution with the model **in the Fourier domain**, on the first M
//! harmonics:
//!
//! 1. From the N samples of one revolution, uniform in angle with step `Δ = Ω/f_s`, and the
//!    patch passage found on the signal (its peak, sub-sample), the measured coefficients
//!    `C_n = (1/N) Σ_j y_j e^{−i n φ_j}`, n = 0..M, with `φ_j = (j − j_peak) Δ`: `O(N·M)` once per
//!    revolution. (With `NΔ` within half a sample of 2π, the leakage is below `1/(2N)`.)
//! 2. The model's coefficients of the same signal for a load case (Fz, slip), from the
//!    sensor's first-order reading ([`SensorKind::coefficient`]: exact for the strain gauge
//!    and the laser), and for the accelerometer's radial reading its terms beyond first
//!    order, some 1 % of its range (`second_order`); the tangential axis is not
//!    used. The load case is
//!    solved with the patch half-angle read from a table of the geometric patch φ_r(Fz), made at
//!    set-up with `patch_modes` modes (the same rule, and modes, that made the signal), so a
//!    load case costs one load fill and projection (1-3 µs), no root solve.
//! 3. Least squares on `u = (ln Fz, slip, δ)`, δ the angle between the signal's peak and the
//!    model's patch centre: residuals `√w_n (d_n e^{inδ}/2 − C_n)` (w_0 = 1, w_n = 2: Parseval,
//!    so the cost is the mean squared misfit of the band ≤ M), Levenberg–Marquardt with
//!    forward differences in ln Fz and slip and the analytic δ derivative, warm-started from
//!    the previous revolution.
//! 4. Standard errors from `(σ²/N)(JᵀJ)⁻¹`, σ the sample noise estimated from the median
//!    absolute second difference of the samples (robust to the signal); Fx, contact length and
//!    rim lowering by the delta method.
//!
//! The feature-based [`Baseline`]: contact length from [`crate::sensor::extract_features`],
//! then Fz by inverting the model's load–length curve `L(Fz) = 2R sin φ_r(Fz)`.
//!
//! The solver is a three-unknown Levenberg–Marquardt of its own rather than the general
//! [`super::lm`]: its unknowns are fixed (so its buffers are arrays), the δ column of its
//! Jacobian is analytic, and it stops when the decrease it predicts falls below the noise's
//! own cost. Its 3×3 systems are solved by [`crate::linalg::solve3`].
//!
//! Everything is allocated in [`Estimator::new`]; [`Estimator::estimate`], cold or warm, does
//! not allocate (checked by the counting-allocator test).

use crate::inverse::lm::StopReason;
use crate::math::{catmull_rom, sin, sqrt};
use crate::sensor::{SensorKind, extract_features, patch_peak};
use crate::{Error, LoadModel, Model, ModelConfig, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

pub mod flags;
mod harmonics;

/// The forward steps in ln Fz and slip of an estimate's report (the delta method), whose
/// model coefficients the estimator then holds ([`Estimator::solution_harmonics`]).
const REPORT_STEP: f64 = 1e-5;
mod quality;
mod solve;

use quality::extremes;
use solve::covariance;

pub use crate::sensor::sample_noise;
pub use quality::{
    MISFIT_ALPHA, MISFIT_Z, SLIDING_FORCE, SLIDING_SLOPE, clipped, misfit_cost, model_error_floor,
};

/// Estimator set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorConfig {
    /// The sensor.
    pub kind: SensorKind,
    /// Harmonics M compared (the model's modes).
    pub modes: usize,
    /// Load steps of the model.
    pub load_steps: usize,
    /// Modes of the geometric patch table and of the unilateral contact's ring (as the model
    /// that made the signal); [`crate::config::MODES_CONVERGED`] (0, the default): the
    /// converged rule for the tire, as `flexring signal` uses.
    pub patch_modes: usize,
    /// Sensor offset y from the mid-surface \[m\] (None: −h/2).
    pub sensor_offset_m: Option<f64>,
    /// Load range of the patch table \[N\].
    pub fz_min_n: f64,
    /// Load range of the patch table \[N\].
    pub fz_max_n: f64,
    /// Longest revolution, in samples (buffers are sized for it).
    pub max_samples: usize,
    /// The contact load model of the model's solves: the unilateral contact (the default),
    /// which finds its own patch at every solve on the ring of `patch_modes` modes (a few
    /// µs each, warm), or the paper's parabola, its patch read from the table.
    pub load: LoadModel,
    /// The accelerometer's reading includes gravity (as `flexring signal --gravity`): the
    /// model then adds `g cos φ`, the radial component that turns once per revolution with
    /// the patch at φ = 0, and its first-order change with the section's tilt β
    /// (`− g β sin φ`). Accelerometer only.
    pub gravity: bool,
    /// The inflation pressures \[Pa\] the estimator may be set to
    /// ([`Estimator::set_pressure`], e.g. a TPMS reading per revolution): the patch tables are
    /// made at set-up at [`PRESSURES`] pressures evenly over this range (which must hold the
    /// tire's own `p0`). None: the tire's `p0` only.
    pub p0_range_pa: Option<[f64; 2]>,
}

/// The starts of the fit's last resort, loads evenly in ln Fz over the patch table's range
/// (see `Estimator::solve`).
const RESCUE_STARTS: usize = 5;

/// Pressures of the patch tables over [`EstimatorConfig::p0_range_pa`].
pub const PRESSURES: usize = 9;

impl EstimatorConfig {
    /// Defaults for a sensor ([`crate::config`]): 30 harmonics, 100 load steps, the patch
    /// table on the tire's converged modes (as `flexring signal` makes its signals) over
    /// 100-10000 N, revolutions of up to 200 000 samples, the unilateral contact.
    pub fn new(kind: SensorKind) -> EstimatorConfig {
        EstimatorConfig {
            kind,
            modes: crate::config::HARMONICS,
            load_steps: crate::config::LOAD_STEPS,
            patch_modes: crate::config::MODES_CONVERGED,
            sensor_offset_m: None,
            fz_min_n: crate::config::PATCH_TABLE_FZ_N[0],
            fz_max_n: crate::config::PATCH_TABLE_FZ_N[1],
            max_samples: crate::config::MAX_REVOLUTION_SAMPLES,
            load: LoadModel::default(),
            gravity: false,
            p0_range_pa: None,
        }
    }
}

/// One revolution's estimate. Standard errors are one sigma. With the `serde` feature the
/// field names are the JSON keys (and Python dict keys) of an estimate; `flags` serialises
/// as the list of its names.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Estimate {
    /// Vertical load \[N\].
    pub fz_n: f64,
    /// Its standard error \[N\].
    pub fz_se_n: f64,
    /// Slip ratio (SAE sign); None when the tire slides ([`flags::SLIDING`]): Fx no longer
    /// depends on the slip, so the signal cannot tell it.
    pub slip: Option<f64>,
    /// Its standard error; None when sliding.
    pub slip_se: Option<f64>,
    /// Longitudinal force \[N\], positive forward.
    pub fx_n: f64,
    /// Its standard error \[N\] (through Fz alone when sliding).
    pub fx_se_n: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Its standard error \[m\].
    pub contact_length_se_m: f64,
    /// Rim lowering \[m\].
    pub rim_lowering_m: f64,
    /// Its standard error \[m\].
    pub rim_lowering_se_m: f64,
    /// RMS misfit of the compared band, in the signal's unit.
    pub rms: f64,
    /// The sample noise estimated from the signal, in its unit.
    pub noise: f64,
    /// Angle between the signal's peak and the model's patch centre \[rad\].
    pub offset_rad: f64,
    /// Rolling speed used \[km/h\].
    pub speed_kmh: f64,
    /// Inflation pressure modelled \[Pa\] (the tire's, or [`Estimator::set_pressure`]'s).
    pub p0_pa: f64,
    /// LM iterations.
    pub iterations: usize,
    /// Why the solver stopped: the reasons of [`crate::inverse::lm`]; `IterationLimit` sets
    /// [`flags::NOT_CONVERGED`].
    pub stop_reason: StopReason,
    /// A bit set of [`flags`].
    #[cfg_attr(feature = "serde", serde(serialize_with = "flags::serialize"))]
    pub flags: u32,
}

/// The feature-based estimate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Baseline {
    /// Vertical load \[N\] from the contact length.
    pub fz_n: f64,
    /// Contact length from the features \[m\].
    pub contact_length_m: f64,
    /// Time of the middle of the patch passage from the revolution's first sample \[s\].
    pub centre_t_s: f64,
}

/// Which coefficient buffer a model solve fills: the model at the current unknowns, or the
/// model at a forward step in ln Fz or in slip (for the Jacobian and the delta method).
#[derive(Clone, Copy)]
enum Target {
    Model,
    StepFz,
    StepSlip,
}

/// One LM run.
struct Fit {
    lnf: f64,
    slip: f64,
    delta: f64,
    cost: f64,
    iterations: usize,
    /// Why it stopped (the reasons of [`crate::inverse::lm`]).
    stop: StopReason,
    jtj: [[f64; 3]; 3],
}

impl Fit {
    /// Whether the solver stopped on a criterion, not on its iteration limit.
    fn converged(&self) -> bool {
        self.stop != StopReason::IterationLimit
    }
}

/// The estimator: a model, the patch table and every buffer, made once.
#[derive(Debug, Clone)]
pub struct Estimator {
    params: Params,
    cfg: EstimatorConfig,
    y: f64,
    model: Model,
    ln_fz: Vec<f64>,
    /// The patch table at the current pressure.
    phi_r: Vec<f64>,
    /// The patch tables at the pressures of `p0s` (row-major, [`TABLE`] per pressure); empty
    /// without a pressure range.
    phi_r_p: Vec<f64>,
    p0s: Vec<f64>,
    meas: Vec<(f64, f64)>,
    model_d: Vec<(f64, f64)>,
    jac_fz: Vec<(f64, f64)>,
    jac_slip: Vec<(f64, f64)>,
    rot: Vec<(f64, f64)>,
    work: Vec<f64>,
    /// The rolling speed of the current revolution [m/s] (the physics works in m/s).
    speed: f64,
    warm: Option<(f64, f64, f64)>,
    /// Cost decrease below which the solver stops: a hundredth of the noise's own cost.
    cost_tol: f64,
    /// The cost above which a revolution is a misfit ([`misfit_cost`]).
    misfit_cost: f64,
    /// The accelerometer's reading beyond first order (None for the other sensors).
    second: Option<super::second_order::SecondOrder>,
    /// The last revolution's solved case (its model's summary at the estimate) and frame.
    solved: Option<SolvedFrame>,
}

/// The in-plane case of the last revolution estimated ([`Estimator::solved`]): what a
/// lateral estimate of the same revolution works on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolvedFrame {
    /// The model's summary at the estimate (its patch, its slip).
    pub summary: crate::Summary,
    /// The model angle of the revolution's first sample \[rad\]: sample j is at
    /// `φ₀ + jΔ` in the model's frame (the patch centred on φ = 0), from the signal's peak
    /// and the fitted offset.
    pub phi0_rad: f64,
    /// The angle step Δ per sample \[rad\] (2π/N for a whole revolution).
    pub dphi_rad: f64,
}

const TABLE: usize = 160;

fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let mut lo = 0;
    let mut hi = n - 1;
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if xs[mid] <= x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // Cubic (Catmull–Rom) on the uniform ln Fz grid.
    let h = xs[1] - xs[0];
    let t = (x - xs[lo]) / h;
    let y = |i: isize| ys[(i.clamp(0, n as isize - 1)) as usize];
    let i = lo as isize;
    catmull_rom(y(i - 1), y(i), y(i + 1), y(i + 2), t)
}

impl Estimator {
    /// Builds the model (rolling at `speed_kmh`, which only matters with damping) and the
    /// patch table. Allocates.
    pub fn new(params: &Params, speed_kmh: f64, mut cfg: EstimatorConfig) -> Result<Estimator> {
        params.validate()?;
        cfg.patch_modes = crate::modes::resolve_modes(params, cfg.patch_modes);
        cfg.kind.check_gravity(cfg.gravity)?;
        if cfg.modes < 4 {
            return Err(Error::InvalidInput {
                name: "modes",
                value: cfg.modes as f64,
                reason: "the estimator compares at least 4 harmonics (3 unknowns are fitted)",
            });
        }
        if !(cfg.fz_min_n > 0.0 && cfg.fz_max_n > cfg.fz_min_n && cfg.fz_max_n.is_finite()) {
            return Err(Error::InvalidInput {
                name: "fz_range",
                value: cfg.fz_min_n,
                reason: "the load range must be positive and increasing",
            });
        }
        let y = params
            .check_sensor_offset(cfg.sensor_offset_m.unwrap_or(params.inner_liner_offset()))?;
        let mut table_model = Model::new(
            params,
            ModelConfig {
                speed_kmh,
                modes: cfg.patch_modes,
                load_steps: cfg.load_steps,
            },
        )?;
        let (l0, l1) = (libm::log(cfg.fz_min_n), libm::log(cfg.fz_max_n));
        let mut ln_fz = vec![0.0; TABLE];
        let mut phi_r = vec![0.0; TABLE];
        for i in 0..TABLE {
            ln_fz[i] = l0 + (l1 - l0) * i as f64 / (TABLE - 1) as f64;
            phi_r[i] = table_model.geometric_patch(libm::exp(ln_fz[i]))?.phi_r;
        }
        let (mut p0s, mut phi_r_p) = (vec![], vec![]);
        if let Some([lo, hi]) = cfg.p0_range_pa {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo)
                || params.p0 < lo
                || params.p0 > hi
            {
                return Err(Error::InvalidInput {
                    name: "p0_range_pa",
                    value: lo,
                    reason: "the pressure range must be positive, increasing and hold the tire's p0",
                });
            }
            for k in 0..PRESSURES {
                let p0 = lo + (hi - lo) * k as f64 / (PRESSURES - 1) as f64;
                let mut q = *params;
                q.p0 = p0;
                table_model.set_params(&q)?;
                p0s.push(p0);
                for &l in &ln_fz {
                    phi_r_p.push(table_model.geometric_patch(libm::exp(l))?.phi_r);
                }
            }
        }
        let m = cfg.modes + 1;
        let mut est = Estimator {
            params: *params,
            cfg,
            y,
            model: Model::new(
                params,
                ModelConfig {
                    speed_kmh,
                    modes: cfg.modes,
                    load_steps: cfg.load_steps,
                },
            )?,
            ln_fz,
            phi_r,
            phi_r_p,
            p0s,
            meas: vec![(0.0, 0.0); m],
            model_d: vec![(0.0, 0.0); m],
            jac_fz: vec![(0.0, 0.0); m],
            jac_slip: vec![(0.0, 0.0); m],
            rot: vec![(0.0, 0.0); m],
            work: vec![0.0; cfg.max_samples.max(3 * (cfg.modes + 1)).max(16)],
            speed: crate::kmh_to_mps(speed_kmh),
            warm: None,
            cost_tol: 0.0,
            misfit_cost: f64::INFINITY,
            second: (cfg.kind == SensorKind::Accelerometer)
                .then(|| super::second_order::SecondOrder::new(cfg.modes)),
            solved: None,
        };
        if cfg.load == LoadModel::Unilateral {
            // The contact is found on the converged ring (the patch table's modes): the
            // pressure depends on every mode, the harmonics compared only on theirs.
            est.model.prepare_unilateral_with(cfg.patch_modes)?;
        }
        Ok(est)
    }

    /// The inflation pressure the estimator models \[Pa\].
    pub fn pressure(&self) -> f64 {
        self.params.p0
    }

    /// Sets the inflation pressure \[Pa\] for the revolutions that follow, within the
    /// configuration's [`EstimatorConfig::p0_range_pa`]: the model's basis is rebuilt in place
    /// (`O(modes)`) and the patch table interpolated between the tables made at set-up
    /// (Catmull–Rom in p0 over [`PRESSURES`] pressures). Allocation-free.
    pub fn set_pressure(&mut self, p0_pa: f64) -> Result<()> {
        if p0_pa == self.params.p0 {
            return Ok(());
        }
        let (Some(&lo), Some(&hi)) = (self.p0s.first(), self.p0s.last()) else {
            return Err(Error::InvalidInput {
                name: "p0_pa",
                value: p0_pa,
                reason: "the estimator was made for its tire's pressure only: give a pressure \
                         range (p0_range_pa) to follow a measured pressure",
            });
        };
        if !(p0_pa >= lo && p0_pa <= hi) {
            return Err(Error::InvalidInput {
                name: "p0_pa",
                value: p0_pa,
                reason: "the pressure is outside the estimator's pressure range (p0_range_pa)",
            });
        }
        let mut q = self.params;
        q.p0 = p0_pa;
        self.model.set_params(&q)?;
        self.params = q;
        // Catmull–Rom in p0 on the uniform pressure grid, per load.
        let h = (hi - lo) / (PRESSURES - 1) as f64;
        let x = (p0_pa - lo) / h;
        let k = (libm::floor(x) as usize).min(PRESSURES - 2);
        let t = x - k as f64;
        for i in 0..TABLE {
            let y =
                |j: isize| self.phi_r_p[(j.clamp(0, PRESSURES as isize - 1)) as usize * TABLE + i];
            let j = k as isize;
            self.phi_r[i] = catmull_rom(y(j - 1), y(j), y(j + 1), y(j + 2), t);
        }
        Ok(())
    }

    /// The geometric patch half-angle at `fz` \[N\], from the table \[rad\].
    pub fn patch_half_angle(&self, fz: f64) -> f64 {
        interp(&self.ln_fz, &self.phi_r, libm::log(fz))
    }

    /// The last revolution's in-plane case, right after [`Estimator::estimate`] (or
    /// [`Estimator::estimate_with_noise`]) returned an estimate: the model's loads at the
    /// estimate (its contact pressure on the load grid) and the [`SolvedFrame`]. None after
    /// an error, and stale once the model is solved at another load
    /// ([`Estimator::model_harmonics`]).
    pub fn solved(&self) -> Option<(&crate::contact::Loads, SolvedFrame)> {
        self.solved.map(|f| (self.model.loads(), f))
    }

    /// Forgets the warm start.
    pub fn reset(&mut self) {
        self.warm = None;
    }

    /// The feature-based estimate of one revolution (see the module docs).
    pub fn baseline(
        &mut self,
        signal: &[f64],
        sample_rate_hz: f64,
        speed_kmh: f64,
    ) -> Result<Baseline> {
        let n = signal.len();
        if n > self.work.len() {
            return Err(Error::BufferLength {
                name: "revolution",
                expected: self.work.len(),
                got: n,
            });
        }
        crate::rules::SAMPLE_RATE_HZ.check(sample_rate_hz)?;
        crate::rules::ROLLING_SPEED_KMH.check(speed_kmh)?;
        let dt = 1.0 / sample_rate_hz;
        let omega = crate::kmh_to_mps(speed_kmh) / self.params.radius;
        let t = &mut self.work[..n];
        for (j, x) in t.iter_mut().enumerate() {
            *x = j as f64 * dt;
        }
        let f = extract_features(self.cfg.kind, t, signal, omega, self.params.radius, 0.0)?;
        // Invert L(Fz) = 2R sin φ_r(Fz), monotone, by bisection on the table.
        let target = f.contact_length_m;
        let radius = self.params.radius;
        let (ln_fz, phi_r) = (&self.ln_fz, &self.phi_r);
        let ln = crate::numeric::roots::bisect_increasing(
            &mut |lnf| Ok(2.0 * radius * sin(interp(ln_fz, phi_r, lnf))),
            target,
            ln_fz[0],
            ln_fz[TABLE - 1],
            60,
        )?;
        Ok(Baseline {
            fz_n: libm::exp(ln),
            contact_length_m: target,
            centre_t_s: 0.5 * (f.entry_t_s + f.exit_t_s),
        })
    }

    /// Estimates one revolution: `signal` holds N uniformly spaced samples at `sample_rate_hz`
    /// covering one revolution (the patch passage anywhere inside, best near the middle);
    /// `speed_kmh` is the rolling speed, or None to take it from the revolution's length
    /// (`V = 2πR f_s / N`). Allocation-free, cold or warm.
    pub fn estimate(
        &mut self,
        signal: &[f64],
        sample_rate_hz: f64,
        speed_kmh: Option<f64>,
    ) -> Result<Estimate> {
        self.estimate_with_noise(signal, sample_rate_hz, speed_kmh, None)
    }

    /// [`Self::estimate`] with the sample noise given (in the signal's unit) instead of
    /// estimated from `signal`: for a revolution resampled to uniform angle
    /// ([`super::stream`]), whose interpolation smooths the noise, the noise of the raw
    /// samples. None estimates it from `signal`. Allocation-free.
    pub fn estimate_with_noise(
        &mut self,
        signal: &[f64],
        sample_rate_hz: f64,
        speed_kmh: Option<f64>,
        noise: Option<f64>,
    ) -> Result<Estimate> {
        self.solved = None;
        let speed = self.check_revolution(signal, sample_rate_hz, speed_kmh)?;
        self.speed = speed;
        let n = signal.len();
        let dphi = speed / self.params.radius / sample_rate_hz;
        let noise = match noise {
            Some(v) if v.is_finite() && v >= 0.0 => v,
            Some(v) => {
                return Err(Error::InvalidInput {
                    name: "noise",
                    value: v,
                    reason: "the sample noise must be finite and non-negative",
                });
            }
            None => sample_noise(signal, &mut self.work),
        };
        let mut flags = self.signal_flags(signal, noise);
        let (jp, off) = patch_peak(signal, self.cfg.kind.patch_sign());
        self.measure(signal, jp as f64 + off, dphi);
        let m = self.cfg.modes + 1;
        let var = noise * noise / n as f64;
        let len = 2 * m - 1;
        self.cost_tol = 1e-2 * len as f64 * var;
        let (max, min) = extremes(signal);
        self.misfit_cost = misfit_cost(self.cfg.kind, len - 3, n, var, max - min);
        let fit = self.solve(signal, sample_rate_hz, jp as f64 + off, dphi)?;
        let (lmin, lmax) = (self.ln_fz[0], self.ln_fz[TABLE - 1]);
        if !fit.converged() {
            flags |= flags::NOT_CONVERGED;
        }
        if fit.lnf <= lmin + 1e-9 || fit.lnf >= lmax - 1e-9 {
            flags |= flags::OUT_OF_RANGE;
        }
        if fit.cost > self.misfit_cost {
            flags |= flags::MISFIT;
        }
        let est = self
            .report(&fit, noise, var, flags)
            .inspect_err(|_| self.solved = None)?;
        if let Some(f) = self.solved.as_mut() {
            // x(φ_j) = s(φ_j + δ): measured C_n = D_n e^{inδ} (`set_rotation`).
            f.phi0_rad = -(jp as f64 + off) * dphi + fit.delta;
            f.dphi_rad = dphi;
        }
        self.warm = if flags & (flags::NO_PATCH | flags::NOT_CONVERGED) == 0 {
            Some((fit.lnf, fit.slip, fit.delta))
        } else {
            None
        };
        Ok(est)
    }

    /// Checks one revolution's input and returns the Rolling speed \[km/h\] to use.
    fn check_revolution(
        &self,
        signal: &[f64],
        sample_rate_hz: f64,
        speed_kmh: Option<f64>,
    ) -> Result<f64> {
        let n = signal.len();
        if n < 32 {
            return Err(Error::InvalidInput {
                name: "samples",
                value: n as f64,
                reason: "a revolution needs at least 32 samples",
            });
        }
        if n > self.work.len() {
            return Err(Error::BufferLength {
                name: "revolution",
                expected: self.work.len(),
                got: n,
            });
        }
        crate::rules::SAMPLE_RATE_HZ.check(sample_rate_hz)?;
        if let Some(bad) = signal.iter().find(|v| !v.is_finite()) {
            return Err(Error::InvalidInput {
                name: "signal",
                value: *bad,
                reason: "the signal must be finite",
            });
        }
        let r = self.params.radius;
        let speed = speed_kmh
            .map(crate::kmh_to_mps)
            .unwrap_or(2.0 * core::f64::consts::PI * r * sample_rate_hz / n as f64);
        crate::rules::ROLLING_SPEED_KMH.check(crate::mps_to_kmh(speed))?;
        Ok(speed)
    }

    /// The `CLIPPED` and `NO_PATCH` flags of a revolution with sample noise `noise`.
    fn signal_flags(&mut self, signal: &[f64], noise: f64) -> u32 {
        let n = signal.len();
        let mut flags = 0u32;
        if clipped(signal) {
            flags |= flags::CLIPPED;
        }
        let median_level = {
            let w = &mut self.work[..n];
            w.copy_from_slice(signal);
            *w.select_nth_unstable_by(n / 2, f64::total_cmp).1
        };
        let sign = self.cfg.kind.patch_sign();
        let peak = signal
            .iter()
            .fold(f64::NEG_INFINITY, |m, v| m.max(sign * v));
        if peak - sign * median_level < 8.0 * noise.max(1e-300) {
            flags |= flags::NO_PATCH;
        }
        flags
    }

    /// The measured coefficients `C_n = (1/N) Σ_j y_j e^{−inφ_j}`, `φ_j = (j − peak)Δ`, into
    /// `self.meas`, by Goertzel's recurrence ([`crate::numeric::dft::uniform_dft`]).
    fn measure(&mut self, signal: &[f64], peak: f64, dphi: f64) {
        let m = self.cfg.modes + 1;
        crate::numeric::dft::uniform_dft(signal, -peak * dphi, dphi, &mut self.meas[..m]);
        let inv = 1.0 / signal.len() as f64;
        for c in self.meas[..m].iter_mut() {
            *c = (c.0 * inv, c.1 * inv);
        }
    }

    /// The fit: warm from the previous revolution; when that fits badly (or there is no warm
    /// start), from the baseline load and offset with slips of 0 and ±0.1, keeping the best.
    fn solve(&mut self, signal: &[f64], sample_rate_hz: f64, peak: f64, dphi: f64) -> Result<Fit> {
        let mut best: Option<Fit> = None;
        if let Some(w) = self.warm {
            best = Some(self.lm(w)?);
        }
        if best
            .as_ref()
            .is_none_or(|b| b.cost > self.misfit_cost || !b.converged())
        {
            // The baseline gives the load and, from the middle of the patch passage, the
            // offset between the signal's peak and the patch centre (slip moves the peak).
            let (fz0, delta0) =
                match self.baseline(signal, sample_rate_hz, crate::mps_to_kmh(self.speed)) {
                    Ok(b) => (b.fz_n, -(b.centre_t_s * sample_rate_hz - peak) * dphi),
                    Err(_) => (1000.0, 0.0),
                };
            let fz0 = fz0.clamp(self.cfg.fz_min_n, self.cfg.fz_max_n);
            // All three: the cost has local minima in slip (the stick/slip transition moves
            // cell by cell), so a fit that looks good need not be the best.
            for slip0 in [0.0, -0.1, 0.1] {
                let f = self.lm((libm::log(fz0), slip0, delta0))?;
                if best.as_ref().is_none_or(|b| f.cost < b.cost) {
                    best = Some(f);
                }
            }
            // The baseline can be far off (a revolution whose features mislead it): then the
            // starts above all end in a wrong minimum. Loads over the table's range, free
            // rolling, the patch centred on the peak, as a last resort.
            if best
                .as_ref()
                .is_none_or(|b| b.cost > self.misfit_cost || !b.converged())
            {
                let (lo, hi) = (libm::log(self.cfg.fz_min_n), libm::log(self.cfg.fz_max_n));
                for k in 1..=RESCUE_STARTS {
                    let lnf = lo + (hi - lo) * k as f64 / (RESCUE_STARTS + 1) as f64;
                    let f = self.lm((lnf, 0.0, 0.0))?;
                    if best.as_ref().is_none_or(|b| f.cost < b.cost) {
                        best = Some(f);
                    }
                }
            }
        }
        best.ok_or(Error::InvalidChoice {
            name: "estimate",
            reason: "no start of the fit ran",
        })
    }

    /// The estimate of a fit: Fz, slip and their standard errors from `(σ²/N)(JᵀJ)⁻¹`, and
    /// Fx, contact length and rim lowering with theirs by the delta method (forward steps
    /// of 10⁻⁵ in ln Fz and slip).
    fn report(&mut self, fit: &Fit, noise: f64, var: f64, flags: u32) -> Result<Estimate> {
        let (lnf, slip) = (fit.lnf, fit.slip);
        self.set_rotation(fit.delta);
        let fz = libm::exp(lnf);
        let d = REPORT_STEP;
        let sf = self.model_coefficients(libm::exp(lnf + d), slip, Target::StepFz)?;
        let ss = self.model_coefficients(fz, slip + d, Target::StepSlip)?;
        // Last, so that the model holds the solution.
        let s0 = self.model_coefficients(fz, slip, Target::Model)?;
        self.solved = Some(SolvedFrame {
            summary: s0,
            phi0_rad: 0.0,
            dphi_rad: 0.0,
        });
        let mut cov = covariance(fit.jtj);
        let dfx_ds = (ss.fx_n - s0.fx_n) / d;
        let phi_r = interp(&self.ln_fz, &self.phi_r, lnf);
        let c0 = 2.0 * self.params.k_x * self.params.radius * phi_r * phi_r;
        let slip_se = sqrt((var * cov[1][1]).max(0.0));
        // Full sliding gives Fx = μ_d Fz for every slip beyond the sliding limit, so an Fx
        // that close to it does not tell the slip either, whatever the local slope.
        let full = self.params.mu_d * fz;
        let sliding = dfx_ds.abs() < SLIDING_SLOPE * c0
            || s0.fx_n.abs() >= (1.0 - SLIDING_FORCE) * full
            || !slip_se.is_finite();
        let flags = if sliding {
            // The slip is then no unknown of the errors: the derived quantities' errors
            // come through Fz alone.
            cov[1] = [0.0; 3];
            for row in &mut cov {
                row[1] = 0.0;
            }
            flags | flags::SLIDING
        } else {
            flags
        };
        let se = |gf: f64, gs: f64| {
            let v = gf * gf * cov[0][0] + 2.0 * gf * gs * cov[0][1] + gs * gs * cov[1][1];
            sqrt((var * v).max(0.0))
        };
        let e = Estimate {
            fz_n: fz,
            fz_se_n: fz * sqrt((var * cov[0][0]).max(0.0)),
            slip: (!sliding).then_some(slip),
            slip_se: (!sliding).then_some(slip_se),
            fx_n: s0.fx_n,
            fx_se_n: se((sf.fx_n - s0.fx_n) / d, dfx_ds),
            contact_length_m: s0.contact_length_m,
            contact_length_se_m: se((sf.contact_length_m - s0.contact_length_m) / d, 0.0),
            rim_lowering_m: s0.rim_lowering_m,
            rim_lowering_se_m: se(
                (sf.rim_lowering_m - s0.rim_lowering_m) / d,
                (ss.rim_lowering_m - s0.rim_lowering_m) / d,
            ),
            // Parseval: the cost is the mean squared misfit of the band ≤ M over the revolution.
            rms: sqrt(fit.cost),
            noise,
            offset_rad: fit.delta,
            speed_kmh: crate::mps_to_kmh(self.speed),
            p0_pa: self.params.p0,
            iterations: fit.iterations,
            stop_reason: fit.stop,
            flags,
        };
        // No non-finite number leaves with success (a degenerate fit, an overflowing signal).
        let values = [
            e.fz_n,
            e.fz_se_n,
            e.fx_n,
            e.fx_se_n,
            e.contact_length_m,
            e.contact_length_se_m,
            e.rim_lowering_m,
            e.rim_lowering_se_m,
            e.rms,
            e.noise,
            e.offset_rad,
        ];
        if let Some(bad) = values
            .iter()
            .chain(e.slip.iter())
            .chain(e.slip_se.iter())
            .find(|v| !v.is_finite())
        {
            return Err(Error::InvalidInput {
                name: "signal",
                value: *bad,
                reason: "the estimate is not finite (a degenerate fit, or a signal out of range)",
            });
        }
        Ok(e)
    }
}
