//! The tracking filter of self-calibration (#26, step 1): the slow second layer that updates
//! a few tire parameters from one revolution after another, while the estimator solves each
//! revolution's loads.
//!
//! ## The filter
//! The unknowns are `θ_k = ln(p_k / p_k,start)` for the K tracked keys (K ≤
//! [`MAX_TRACK_KEYS`]), so every key is relative and positive. Each revolution gives a
//! linearised observation: the residuals `r` \[m values\] of the revolution against the model
//! at the current θ, and their Jacobian `J = ∂(model)/∂θ` \[m × K\], both already projected off
//! what the revolution's own loads explain (the caller's part), with the noise σ of one
//! residual. One recursive Gauss–Newton step with exponential forgetting follows:
//!
//! - information `I ← λ I + JᵀJ/σ²`, with `λ = 1 − 1/memory_revs` (a memory of about
//!   `memory_revs` revolutions: what was learned that long ago weighs `1/e`);
//! - step `θ ← θ + I⁻¹ Jᵀ r / σ²`, each `θ_k` then held within `±max_log_change` (the bounds);
//! - standard errors `σ_θ = √diag(I⁻¹)`, and of `p_k` the delta method, `p_k σ_θk`.
//!
//! **Identifiability.** Over the memory, the revolutions' information `W ← λ W + JᵀJ/σ²`
//! must fix every direction of θ: each key seen (`1/√W_kk` at most [`IDENTIFIED_SHARE`] of
//! the prior's standard error), and the Cholesky pivots of W scaled to a unit diagonal all
//! above [`TrackConfig::min_pivot`] (no two keys' effects alike). A load that does not vary gives the same rows again and
//! again, and a direction they do not see stays unfixed: the tracker then says so
//! ([`Update::identifiable`] false, the stream's flag `track_unidentifiable`) and holds: θ and
//! I do not change, so nothing drifts and nothing is forgotten.
//!
//! [`Tracker::update`] allocates nothing (its matrices are fixed arrays).

use crate::linalg::cholesky_solve;
use crate::math::sqrt;
use crate::{Error, Result};

/// The most keys a tracker follows.
pub const MAX_TRACK_KEYS: usize = 6;

/// A key counts as seen by the revolutions in memory when they alone give its `θ_k` a
/// standard error `1/√W_kk` of at most this share of the prior's
/// ([`TrackConfig::prior_log_se`]): 15 % of the value with the default prior of 30 %.
pub const IDENTIFIED_SHARE: f64 = 0.5;

/// The tracker's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackConfig {
    /// The memory \[revolutions\] of the forgetting factor `λ = 1 − 1/memory_revs`
    /// (`estimate --track-memory-revs`).
    pub memory_revs: f64,
    /// The bound of each `|θ_k| = |ln(p_k/p_start)|` (ln 2: within half and twice the start).
    pub max_log_change: f64,
    /// The smallest Cholesky pivot of the unit-diagonal information over the memory for the
    /// parameters to count as identifiable.
    pub min_pivot: f64,
    /// The standard error of each θ_k before any revolution (the prior: 0.3 is 30 %).
    pub prior_log_se: f64,
}

impl Default for TrackConfig {
    fn default() -> Self {
        TrackConfig {
            memory_revs: 50.0,
            max_log_change: core::f64::consts::LN_2,
            min_pivot: 1e-3,
            prior_log_se: 0.3,
        }
    }
}

/// What one update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    /// Whether the revolutions in memory fix every tracked direction (else the tracker held).
    pub identifiable: bool,
    /// Whether a key is on its bound.
    pub on_bound: bool,
}

/// The tracking filter for K keys (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracker {
    n: usize,
    config: TrackConfig,
    lambda: f64,
    theta: [f64; MAX_TRACK_KEYS],
    info: [f64; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
    window: [f64; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
    work: [f64; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
    step: [f64; MAX_TRACK_KEYS],
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidInput {
        name,
        value,
        reason,
    }
}

impl Tracker {
    /// A tracker of `keys` keys at their start values (θ = 0), with the prior information
    /// `1/prior_log_se²` on each.
    pub fn new(keys: usize, config: TrackConfig) -> Result<Tracker> {
        if keys == 0 || keys > MAX_TRACK_KEYS {
            return Err(invalid(
                "track",
                keys as f64,
                "track 1 to 6 keys (MAX_TRACK_KEYS)",
            ));
        }
        if !(config.memory_revs.is_finite() && config.memory_revs > 1.0) {
            return Err(invalid(
                "track_memory_revs",
                config.memory_revs,
                "the memory is more than one revolution",
            ));
        }
        if !(config.max_log_change.is_finite() && config.max_log_change > 0.0) {
            return Err(invalid(
                "max_log_change",
                config.max_log_change,
                "the bound is finite and positive",
            ));
        }
        if !(config.prior_log_se.is_finite() && config.prior_log_se > 0.0) {
            return Err(invalid(
                "prior_log_se",
                config.prior_log_se,
                "the prior's standard error is finite and positive",
            ));
        }
        let mut t = Tracker {
            n: keys,
            config,
            lambda: 1.0 - 1.0 / config.memory_revs,
            theta: [0.0; MAX_TRACK_KEYS],
            info: [0.0; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
            window: [0.0; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
            work: [0.0; MAX_TRACK_KEYS * MAX_TRACK_KEYS],
            step: [0.0; MAX_TRACK_KEYS],
        };
        let prior = 1.0 / (config.prior_log_se * config.prior_log_se);
        for k in 0..keys {
            t.info[k * keys + k] = prior;
        }
        Ok(t)
    }

    /// The keys followed.
    pub fn keys(&self) -> usize {
        self.n
    }

    /// `θ_k = ln(p_k / p_k,start)`.
    pub fn log_ratios(&self) -> &[f64] {
        &self.theta[..self.n]
    }

    /// The standard errors of θ, `√diag(I⁻¹)`, into `out` (K values); NaN where the
    /// information is singular.
    pub fn log_std_errors(&mut self, out: &mut [f64]) {
        let n = self.n;
        for (k, o) in out.iter_mut().enumerate().take(n) {
            self.work[..n * n].copy_from_slice(&self.info[..n * n]);
            self.step[..n].fill(0.0);
            self.step[k] = 1.0;
            *o = if cholesky_solve(&mut self.work[..n * n], &mut self.step[..n], n) {
                sqrt(self.step[k].max(0.0))
            } else {
                f64::NAN
            };
        }
    }

    /// One revolution's observation: `jac` \[m × K, row-major\] the Jacobian of the model's
    /// values against θ, `residuals` \[m\] the measured minus the model's values at the current
    /// θ, `sigma` the noise of one residual (see the module docs).
    pub fn update(&mut self, jac: &[f64], residuals: &[f64], sigma: f64) -> Result<Update> {
        let (n, m) = (self.n, residuals.len());
        if jac.len() != m * n {
            return Err(Error::BufferLength {
                name: "track jacobian",
                expected: m * n,
                got: jac.len(),
            });
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(invalid("sigma", sigma, "the noise is finite and positive"));
        }
        if let Some(bad) = jac.iter().chain(residuals).find(|v| !v.is_finite()) {
            return Err(invalid(
                "track",
                *bad,
                "a residual or derivative is not finite",
            ));
        }
        let w = 1.0 / (sigma * sigma);
        // The revolutions' information over the memory, and its unit-diagonal pivots.
        let mut added = [0.0; MAX_TRACK_KEYS * MAX_TRACK_KEYS];
        for a in 0..n {
            for b in 0..n {
                added[a * n + b] = w * (0..m).map(|i| jac[i * n + a] * jac[i * n + b]).sum::<f64>();
            }
        }
        let mut window = self.window;
        for (x, a) in window[..n * n].iter_mut().zip(&added[..n * n]) {
            *x = self.lambda * *x + a;
        }
        self.window = window;
        if !self.fixes_every_direction() {
            return Ok(Update {
                identifiable: false,
                on_bound: self.on_bound(),
            });
        }
        for (x, a) in self.info[..n * n].iter_mut().zip(&added[..n * n]) {
            *x = self.lambda * *x + a;
        }
        for a in 0..n {
            self.step[a] = w * (0..m).map(|i| jac[i * n + a] * residuals[i]).sum::<f64>();
        }
        self.work[..n * n].copy_from_slice(&self.info[..n * n]);
        if !cholesky_solve(&mut self.work[..n * n], &mut self.step[..n], n) {
            return Ok(Update {
                identifiable: false,
                on_bound: self.on_bound(),
            });
        }
        let bound = self.config.max_log_change;
        for k in 0..n {
            self.theta[k] = (self.theta[k] + self.step[k]).clamp(-bound, bound);
        }
        Ok(Update {
            identifiable: true,
            on_bound: self.on_bound(),
        })
    }

    fn on_bound(&self) -> bool {
        let b = self.config.max_log_change;
        self.theta[..self.n]
            .iter()
            .any(|t| t.abs() >= b * (1.0 - 1e-12))
    }

    /// Whether the unit-diagonal information over the memory has every Cholesky pivot above
    /// [`TrackConfig::min_pivot`].
    fn fixes_every_direction(&mut self) -> bool {
        let n = self.n;
        let d: [f64; MAX_TRACK_KEYS] = core::array::from_fn(|k| {
            if k < n {
                sqrt(self.window[k * n + k])
            } else {
                0.0
            }
        });
        // Each key seen: the memory alone gives it a standard error of at most
        // IDENTIFIED_SHARE of the prior's (a key the revolutions barely touch, as k_x
        // without slip, has a tiny but positive diagonal that the scaling below would hide).
        let seen = 1.0 / (IDENTIFIED_SHARE * self.config.prior_log_se);
        if d[..n].iter().any(|v| v.is_nan() || *v < seen) {
            return false;
        }
        for a in 0..n {
            for b in 0..n {
                self.work[a * n + b] = self.window[a * n + b] / (d[a] * d[b]);
            }
        }
        // Cholesky in place; the pivots are the factor's diagonal squared.
        for j in 0..n {
            let mut p = self.work[j * n + j];
            for k in 0..j {
                p -= self.work[j * n + k] * self.work[j * n + k];
            }
            if p.is_nan() || p <= self.config.min_pivot {
                return false;
            }
            let s = sqrt(p);
            self.work[j * n + j] = s;
            for i in j + 1..n {
                let mut v = self.work[i * n + j];
                for k in 0..j {
                    v -= self.work[i * n + k] * self.work[j * n + k];
                }
                self.work[i * n + j] = v / s;
            }
        }
        true
    }

    /// The state to save (θ, and the information `I` and `W`, row-major K×K each): a car
    /// keeps what it learned between trips ([`Tracker::restore`]).
    pub fn state(&self) -> TrackState {
        let n = self.n;
        TrackState {
            log_ratios: self.theta[..n].to_vec(),
            information: self.info[..n * n].to_vec(),
            window: self.window[..n * n].to_vec(),
        }
    }

    /// A tracker from a saved state of the same number of keys.
    pub fn restore(state: &TrackState, config: TrackConfig) -> Result<Tracker> {
        let n = state.log_ratios.len();
        let mut t = Tracker::new(n, config)?;
        if state.information.len() != n * n || state.window.len() != n * n {
            return Err(Error::BufferLength {
                name: "track state information",
                expected: n * n,
                got: state.information.len().min(state.window.len()),
            });
        }
        if let Some(bad) = state
            .log_ratios
            .iter()
            .chain(&state.information)
            .chain(&state.window)
            .find(|v| !v.is_finite())
        {
            return Err(invalid("track state", *bad, "a saved value is not finite"));
        }
        t.theta[..n].copy_from_slice(&state.log_ratios);
        t.info[..n * n].copy_from_slice(&state.information);
        t.window[..n * n].copy_from_slice(&state.window);
        Ok(t)
    }
}

/// A tracker's saved state ([`Tracker::state`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackState {
    /// θ, one per key.
    pub log_ratios: alloc::vec::Vec<f64>,
    /// The information I, K×K row-major.
    pub information: alloc::vec::Vec<f64>,
    /// The information over the memory W, K×K row-major.
    pub window: alloc::vec::Vec<f64>,
}
