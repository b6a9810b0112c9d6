//! Self-calibration in the stream (#26): while each revolution's loads are estimated, a few
//! tire parameters are tracked ([`crate::inverse::track`]) from the same revolution.
//!
//! ## One revolution
//! 1. The revolution's measured harmonics `C` and the model's `m0` at its estimate (Fz,
//!    slip, offset) on the estimator built for the tracked tire at `θ_b` (the last build).
//! 2. The Jacobian against the keys: the same load on one estimator per key, built at
//!    `θ_b + h e_k` (h = [`TRACK_STEP`]), `J_k = (m_k − m0)/h`; and against the loads, as the
//!    estimate's report left them on the main estimator (forward steps in ln Fz and slip,
//!    the offset's analytic): one model solve per key and revolution, no more.
//! 3. The residual at the current θ, linearised: `r = C − m0 − J (θ − θ_b)`.
//! 4. `r` and `J` projected off the loads' three columns (what the revolution's own Fz,
//!    slip and offset explain tells nothing of the tire), with σ = the raw samples' noise
//!    over √N; then one filter update.
//! 5. When θ has moved more than [`TRACK_RELINEARISE`] from `θ_b`, the estimators are rebuilt
//!    at θ (a set-up, milliseconds, not a revolution's microseconds): the loads of the next
//!    revolutions use the tracked tire.
//!
//! Revolutions that slide (no slip), misfit, did not converge or carry a stream fault do not
//! update the tracker; each reports the current values all the same.

use super::StreamEstimator;
use crate::inverse::estimate::{Estimate, Estimator, EstimatorConfig, flags};
use crate::inverse::track::{MAX_TRACK_KEYS, TrackConfig, TrackState, Tracker};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// The step in `ln p` of the keys' Jacobian.
pub const TRACK_STEP: f64 = 0.02;
/// The tracker observes every this many usable revolutions (the slow layer needs no more:
/// consecutive revolutions carry nearly the same information), so that its cost, one model
/// solve per key, is shared by them; its memory is counted in revolutions all the same.
pub const TRACK_EVERY: usize = 2;
/// How far θ moves from the last build before the estimators are rebuilt at it.
pub const TRACK_RELINEARISE: f64 = 0.01;
/// The keys that can be tracked: the belt's bending stiffness, the foundation's radial and
/// tangential stiffnesses, the tread's shear stiffness, the pressure, and the tread (a
/// Winkler `k_t`, or the layer's modulus `e_t` and thickness `t_t`: the rubber's
/// temperature, the wear).
pub const TRACKABLE: [&str; 8] = ["ei", "k_w", "k_v", "k_x", "p0", "k_t", "e_t", "t_t"];

/// The keys of a comma-separated list (`p0,k_w`; spaces around a key dropped): each one of
/// [`TRACKABLE`], once, at most six. The one reading of the CLI's `--track`,
/// Python's `track=`, C's `flexring_stream_track` and the estimator FMU's `track`.
pub fn track_keys(list: &str) -> Result<Vec<&'static str>> {
    checked_keys(list.split(',').map(str::trim))
}

/// Each key one of [`TRACKABLE`], once, at most six of them.
fn checked_keys<'a>(list: impl IntoIterator<Item = &'a str>) -> Result<Vec<&'static str>> {
    let mut keys: Vec<&'static str> = Vec::new();
    for k in list {
        let key = TRACKABLE
            .iter()
            .find(|t| **t == k)
            .ok_or_else(|| Error::UnknownKey {
                key: alloc::string::ToString::to_string(k),
                known: &TRACKABLE,
            })?;
        if keys.contains(key) {
            return Err(Error::DuplicateKey {
                name: "track",
                key: alloc::string::ToString::to_string(k),
            });
        }
        keys.push(key);
    }
    if keys.len() > MAX_TRACK_KEYS {
        return Err(Error::InvalidInput {
            name: "track",
            value: keys.len() as f64,
            reason: "a tracker follows at most 6 keys",
        });
    }
    Ok(keys)
}

/// What to track: the keys (from [`TRACKABLE`]), the filter's settings and a saved state to
/// start from.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackSpec {
    /// The keys.
    pub keys: Vec<&'static str>,
    /// The filter's settings.
    pub config: TrackConfig,
    /// A saved state (its keys' values and the filter's) to start from; None: the tire.
    pub state: Option<SavedTrack>,
}

/// What a tracker learned, to keep between trips: the keys, their start values and the
/// filter's state.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SavedTrack {
    /// The keys, in order.
    pub keys: Vec<alloc::string::String>,
    /// Their start values (θ = 0).
    pub start: Vec<f64>,
    /// The filter's state.
    pub filter: TrackState,
}

/// The tracked values after a revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackValues {
    /// How many keys (the first `n` entries count).
    pub n: usize,
    /// Their names.
    pub keys: [&'static str; MAX_TRACK_KEYS],
    /// Their values now, in their units.
    pub values: [f64; MAX_TRACK_KEYS],
    /// Their standard errors.
    pub std_errors: [f64; MAX_TRACK_KEYS],
    /// Whether the revolutions in memory fix every key (else the tracker holds).
    pub identifiable: bool,
}

/// The tracking layer of a stream.
#[derive(Debug, Clone)]
pub(super) struct Tracking {
    keys: Vec<&'static str>,
    start: Params,
    built: [f64; MAX_TRACK_KEYS],
    perturbed: Vec<Estimator>,
    tracker: Tracker,
    meas: Vec<f64>,
    m0: Vec<f64>,
    mk: Vec<f64>,
    jac: Vec<f64>,
    ju: Vec<f64>,
    res: Vec<f64>,
    speed_kmh: f64,
    ecfg: EstimatorConfig,
    last: TrackValues,
    /// Usable revolutions seen (every [`TRACK_EVERY`]th is observed).
    usable: usize,
}

/// The filter's settings per update: the memory in revolutions over [`TRACK_EVERY`].
fn per_update(mut c: TrackConfig) -> TrackConfig {
    c.memory_revs /= TRACK_EVERY as f64;
    c
}

fn with_theta(start: &Params, keys: &[&'static str], theta: &[f64]) -> Result<Params> {
    let mut p = *start;
    for (k, t) in keys.iter().zip(theta) {
        p.set(k, start.get(k)? * libm::exp(*t))?;
    }
    p.validate()?;
    Ok(p)
}

impl Tracking {
    /// The layer for `spec` on the tire `params` (the start, or the saved state's), with the
    /// main estimator's set-up; returns it and the tire the main estimator must have.
    pub(super) fn new(
        params: &Params,
        spec: &TrackSpec,
        speed_kmh: f64,
        ecfg: EstimatorConfig,
    ) -> Result<(Tracking, Params)> {
        let keys = checked_keys(spec.keys.iter().map(|k| k.as_ref()))?;
        for key in &keys {
            let v = params.get(key)?;
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    name: key,
                    value: v,
                    reason: "a tracked key moves by ratios from a finite positive start (k_t = 0 is \
                             the tread of the layer: track e_t or t_t)",
                });
            }
        }
        let memory = spec.config.memory_revs;
        if !(memory.is_finite() && memory > TRACK_EVERY as f64) {
            return Err(Error::InvalidInput {
                name: "track_memory_revs",
                value: memory,
                reason: "the memory is more than two revolutions (the tracker observes every \
                         second usable one)",
            });
        }
        let (start, tracker) = match &spec.state {
            None => (*params, Tracker::new(keys.len(), per_update(spec.config))?),
            Some(saved) => {
                if saved.keys.len() != keys.len()
                    || saved.keys.iter().zip(&keys).any(|(a, b)| a != b)
                    || saved.start.len() != keys.len()
                {
                    return Err(Error::InvalidChoice {
                        name: "track_state",
                        reason: "the saved state tracks other keys: track the same keys, or \
                                 start without it",
                    });
                }
                let mut p = *params;
                for (k, v) in keys.iter().zip(&saved.start) {
                    p.set(k, *v)?;
                }
                p.validate()?;
                (p, Tracker::restore(&saved.filter, per_update(spec.config))?)
            }
        };
        let theta = tracker.log_ratios().to_vec();
        let now = with_theta(&start, &keys, &theta)?;
        let probe = Estimator::new(&now, speed_kmh, ecfg)?;
        let m = probe.harmonics_len();
        let n = keys.len();
        let mut t = Tracking {
            keys,
            start,
            built: [0.0; MAX_TRACK_KEYS],
            perturbed: vec![],
            tracker,
            meas: vec![0.0; m],
            m0: vec![0.0; m],
            mk: vec![0.0; m],
            jac: vec![0.0; m * n],
            ju: vec![0.0; m * 3],
            res: vec![0.0; m],
            speed_kmh,
            ecfg,
            usable: 0,
            last: TrackValues {
                n,
                keys: [""; MAX_TRACK_KEYS],
                values: [f64::NAN; MAX_TRACK_KEYS],
                std_errors: [f64::NAN; MAX_TRACK_KEYS],
                identifiable: false,
            },
        };
        for (i, k) in t.keys.iter().enumerate() {
            t.last.keys[i] = k;
        }
        t.build(&theta)?;
        t.report();
        Ok((t, now))
    }

    /// Builds the perturbed estimators at `theta`.
    fn build(&mut self, theta: &[f64]) -> Result<()> {
        self.perturbed.clear();
        for k in 0..self.keys.len() {
            let mut t = theta.to_vec();
            t[k] += TRACK_STEP;
            let p = with_theta(&self.start, &self.keys, &t)?;
            self.perturbed
                .push(Estimator::new(&p, self.speed_kmh, self.ecfg)?);
        }
        self.built[..theta.len()].copy_from_slice(theta);
        Ok(())
    }

    fn report(&mut self) {
        let n = self.keys.len();
        let mut se = [0.0; MAX_TRACK_KEYS];
        self.tracker.log_std_errors(&mut se[..n]);
        for (k, se) in se.iter().enumerate().take(n) {
            let p0 = self.start.get(self.keys[k]).unwrap_or(f64::NAN);
            let v = p0 * libm::exp(self.tracker.log_ratios()[k]);
            self.last.values[k] = v;
            self.last.std_errors[k] = v * se;
        }
    }

    /// The values now.
    pub(super) fn values(&self) -> TrackValues {
        self.last
    }

    /// What to save.
    pub(super) fn saved(&self) -> SavedTrack {
        SavedTrack {
            keys: self
                .keys
                .iter()
                .map(alloc::string::ToString::to_string)
                .collect(),
            start: self
                .keys
                .iter()
                .map(|k| self.start.get(k).unwrap_or(f64::NAN))
                .collect(),
            filter: self.tracker.state(),
        }
    }

    /// One revolution's update (see the module docs) on the main estimator `est`, which has
    /// just estimated `e` from `samples` samples of noise `noise` at `speed_mps`. Returns
    /// the tire to rebuild the main estimator with, when θ moved far enough.
    pub(super) fn observe(
        &mut self,
        est: &mut Estimator,
        e: &Estimate,
        samples: usize,
        noise: f64,
        speed_mps: f64,
    ) -> Result<Option<Params>> {
        // A misfit is what a wrong tire gives: it is kept (it is what the tracker learns
        // from); what makes the revolution itself unreliable is not.
        let bad = flags::NOT_CONVERGED
            | flags::SLIDING
            | flags::CLIPPED
            | flags::NO_PATCH
            | flags::OUT_OF_RANGE
            | flags::SPEED_CHANGE
            | flags::GLITCH
            | flags::DROPOUT
            | flags::STANDSTILL
            | flags::PARSE_ERROR;
        let Some(slip) = e.slip else {
            return Ok(None);
        };
        if e.flags & bad != 0 || noise.is_nan() || noise <= 0.0 || samples == 0 {
            return Ok(None);
        }
        self.usable += 1;
        if !(self.usable - 1).is_multiple_of(TRACK_EVERY) {
            return Ok(None);
        }
        let (n, m) = (self.keys.len(), self.m0.len());
        let (fz, off) = (e.fz_n, e.offset_rad);
        est.measured_harmonics(&mut self.meas)?;
        // The model at the estimate and its load columns, as the estimate left them.
        est.solution_harmonics(&mut self.m0, &mut self.ju)?;
        for (k, pe) in self.perturbed.iter_mut().enumerate() {
            pe.model_harmonics(fz, slip, off, speed_mps, &mut self.mk)?;
            for i in 0..m {
                self.jac[i * n + k] = (self.mk[i] - self.m0[i]) / TRACK_STEP;
            }
        }
        let theta = self.tracker.log_ratios();
        for i in 0..m {
            let lin: f64 = (0..n)
                .map(|k| self.jac[i * n + k] * (theta[k] - self.built[k]))
                .sum();
            self.res[i] = self.meas[i] - self.m0[i] - lin;
        }
        project_off(&mut self.ju, &mut self.jac, &mut self.res, m, n);
        let sigma = noise / libm::sqrt(samples as f64);
        let u = self.tracker.update(&self.jac, &self.res, sigma)?;
        self.last.identifiable = u.identifiable;
        self.report();
        let mut theta = [0.0; MAX_TRACK_KEYS];
        theta[..n].copy_from_slice(self.tracker.log_ratios());
        let moved = theta[..n]
            .iter()
            .zip(&self.built)
            .any(|(t, b)| (t - b).abs() > TRACK_RELINEARISE);
        if u.identifiable && moved {
            // The rebuild is a set-up (it allocates); a revolution without one does not.
            self.build(&theta[..n])?;
            return Ok(Some(with_theta(&self.start, &self.keys, &theta[..n])?));
        }
        Ok(None)
    }
}

/// Projects the columns of `jac` (m×n) and the vector `res` off the span of the three
/// columns of `ju` (m×3, orthonormalised here by Gram–Schmidt, a column that vanishes
/// dropped).
fn project_off(ju: &mut [f64], jac: &mut [f64], res: &mut [f64], m: usize, n: usize) {
    let mut kept = [false; 3];
    for c in 0..3 {
        for p in 0..c {
            if !kept[p] {
                continue;
            }
            let d: f64 = (0..m).map(|i| ju[i * 3 + c] * ju[i * 3 + p]).sum();
            for i in 0..m {
                ju[i * 3 + c] -= d * ju[i * 3 + p];
            }
        }
        let norm = libm::sqrt((0..m).map(|i| ju[i * 3 + c] * ju[i * 3 + c]).sum::<f64>());
        if norm > 1e-300 {
            kept[c] = true;
            for i in 0..m {
                ju[i * 3 + c] /= norm;
            }
        }
    }
    for (c, keep) in kept.iter().enumerate() {
        if !keep {
            continue;
        }
        let d: f64 = (0..m).map(|i| res[i] * ju[i * 3 + c]).sum();
        for i in 0..m {
            res[i] -= d * ju[i * 3 + c];
        }
        for k in 0..n {
            let d: f64 = (0..m).map(|i| jac[i * n + k] * ju[i * 3 + c]).sum();
            for i in 0..m {
                jac[i * n + k] -= d * ju[i * 3 + c];
            }
        }
    }
}

impl StreamEstimator {
    /// The tracking layer's part of a revolution: the update from its `estimate` (made from
    /// `samples` raw samples of noise `noise` at `speed_mps`), the estimator rebuilt at the
    /// tracked tire when it moved, and the values to report (None when the stream does not
    /// track). An estimate is flagged [`flags::TRACK_UNIDENTIFIABLE`] while the tracker
    /// holds. An update that fails (a tire the model refuses) is not made: the tracker holds.
    pub(super) fn track_revolution(
        &mut self,
        estimate: &mut Result<Estimate>,
        samples: usize,
        noise: f64,
        speed_mps: f64,
    ) -> Option<TrackValues> {
        let t = self.track.as_mut()?;
        if let Ok(e) = estimate.as_mut() {
            if let Ok(Some(p)) = t.observe(&mut self.est, e, samples, noise, speed_mps)
                && let Ok(rebuilt) = Estimator::new(&p, self.cfg.speed_kmh.unwrap_or(0.0), t.ecfg)
            {
                self.est = rebuilt;
                // The lateral ring at the tracked tire too (its tension, its derived keys).
                if let Some(l) = self.lateral.as_mut() {
                    l.set_tire(&p);
                }
            }
            if !t.values().identifiable {
                e.flags |= flags::TRACK_UNIDENTIFIABLE;
            }
        }
        Some(t.values())
    }
}

/// The tracked values' serialised form: `track_<key>` and `track_<key>_se` for each key
/// (in the key's unit), in the revolution's JSON line and Python dict.
#[cfg(feature = "serde")]
impl serde::Serialize for TrackValues {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(2 * self.n))?;
        for k in 0..self.n {
            let mut name = alloc::string::String::from("track_");
            name.push_str(self.keys[k]);
            m.serialize_entry(&name, &self.values[k])?;
            name.push_str("_se");
            m.serialize_entry(&name, &self.std_errors[k])?;
        }
        m.end()
    }
}
