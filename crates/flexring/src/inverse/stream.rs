//! Streaming estimation: a continuous sensor stream cut into revolutions at the patch
//! passages, each revolution mapped to the angle domain with its own speed, and estimated
//! ([`super::estimate`]).
//!
//! The one implementation behind `flexring estimate`, Python's `StreamEstimator` and C's
//! `flexring_stream_*`: the same samples give the same estimates in every interface,
//! whatever the sizes of the chunks they are pushed in (the stream works on fixed blocks of
//! [`BLOCK`] samples counted from the first).
//!
//! ## Method
//! 1. **Passages.** The signal oriented so that the patch is a peak
//!    ([`crate::sensor::SensorKind::patch_sign`]); a detection level halfway between the median and the
//!    highest sample, fixed once two passages of similar height (or two revolutions at a
//!    known speed, or two seconds) have arrived; each run above the level is a passage,
//!    located at its **centroid** `c = Σ j (s_j − level) / Σ (s_j − level)` over the run (the
//!    noise averages out there, not at the highest sample). Passages missing from a run of
//!    regular ones (a lost patch) are filled in evenly between their neighbours.
//! 2. **Angle map.** The wheel turns 2π between passages. Revolution k, centred on `c_k`,
//!    takes its angle `θ(j)` (sample index j) from the quadratic through `(c_{k−1}, −2π)`,
//!    `(c_k, 0)` and `(c_{k+1}, 2π)`: constant angular acceleration over the revolution,
//!    exact for a linear speed ramp. So a revolution is estimated once the passage after it
//!    is in. The stream's **first** revolution does not wait: with two passages only, one gap
//!    cannot tell the acceleration (taking it as the period errs by `αT/2ω`, 4 % of the
//!    speed and 5 % of Fz on a 40→100 km/h ramp in 3 s), but the passages' widths can: a
//!    passage lasts the less the faster the wheel turns, so the ratio `r` of the widths
//!    (the standard deviation of the sample index weighted by `s − level` over the run)
//!    is the ratio of the angular speeds at the two passages, and the map is the quadratic
//!    through both passages with those speeds (`AngleMap::backward` from the passage
//!    before, or `forward` to the passage after when the first passage's own revolution is
//!    in the stream). A ratio outside 0.8-1.25, or a fit on the early map that misfits (a
//!    load that changed between the passages), waits for the next passage. The first
//!    estimate is then out within two revolutions and the end of the passage that completes
//!    them (at most 2.07 revolutions over eleven start phases, on a ramp and at constant
//!    speed; `tests/stream.rs`). (Should the load change between the two passages, their
//!    widths change with the patch too; from the next revolution on the map no longer uses
//!    them.) At a known constant speed
//!    V, `θ = (j − c_k) V/(R f_s)`; with a wheel angle per sample
//!    ([`StreamEstimator::push_with`]), θ is that angle less the passage's. Either way every
//!    passage with a whole revolution around it makes one, and the first estimate is out
//!    within two revolutions.
//! 3. **Resampling.** `N = round(2π/θ'(c_k))` samples uniform in angle over
//!    `θ ∈ [−π, π)` (θ' the angular step per sample at the passage), each by cubic
//!    (Catmull–Rom) interpolation of the raw samples at `j = θ⁻¹(θ_i)`. The estimator then
//!    sees a revolution at the constant speed `V = θ'(c_k) R f_s`, of exactly 2π, and the
//!    sample noise of the raw samples ([`super::estimate::sample_noise`]; interpolation
//!    smooths it); the `clipped` flag is also read on the raw samples (interpolation
//!    overshoots a clipped plateau).
//! 4. **Speed check.** From the two gaps `T₁ = c_k − c_{k−1}`, `T₂ = c_{k+1} − c_k`
//!    \[samples\], the mean angular acceleration `α = (2π/T₂ − 2π/T₁) f_s² / ((T₁+T₂)/2)`
//!    \[rad/s²\]; a revolution with `|α| R` above [`StreamConfig::max_acceleration_mps2`]
//!    is flagged [`flags::SPEED_CHANGE`] (a speed step, or a missed or false passage).
//!
//! ## Memory
//! Every buffer is sized in [`StreamEstimator::new`] for the longest revolution, at
//! [`StreamConfig::min_speed_kmh`]: pushing samples and estimating revolutions does not
//! allocate (checked by the counting-allocator test), and the stream keeps at most a few
//! such revolutions of samples, whatever the input (samples that cannot belong to a
//! revolution any more are dropped).

use super::estimate::{Estimate, Estimator, EstimatorConfig, clipped, flags, sample_noise};
use crate::math::{catmull_rom, sqrt};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

/// The stream works on blocks of this many samples, counted from the first: a block is
/// processed when it is complete, so the estimates do not depend on how the samples were
/// chunked when pushed.
pub const BLOCK: usize = 64;

/// Stream set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamConfig {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The rolling speed when it is known and constant \[km/h\]; None: every revolution's
    /// own, from its passages.
    pub speed_kmh: Option<f64>,
    /// The lowest speed the stream follows \[km/h\]: it sizes the buffers (the longest
    /// revolution is `2πR/V_min`).
    pub min_speed_kmh: f64,
    /// The largest longitudinal acceleration of the wheel centre, braking or driving
    /// \[m/s²\]: a revolution whose length implies more is flagged `speed_change`.
    pub max_acceleration_mps2: f64,
}

impl StreamConfig {
    /// Defaults ([`crate::config`]): unknown speed, down to 10 km/h, up to 15 m/s² (1.5 g).
    pub fn new(sample_rate_hz: f64) -> StreamConfig {
        StreamConfig {
            sample_rate_hz,
            speed_kmh: None,
            min_speed_kmh: crate::config::MIN_SPEED_KMH,
            max_acceleration_mps2: crate::config::MAX_ACCELERATION_MPS2,
        }
    }
}

/// One revolution of the stream.
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    /// Its number: 1 for the first estimated.
    pub rev: usize,
    /// Time of its patch passage (the centroid) from the stream's first sample \[s\].
    pub t_s: f64,
    /// Index of its first raw sample from the stream's first.
    pub first_sample: usize,
    /// Raw samples it spans.
    pub samples: usize,
    /// The stream's faults in it ([`flags::GLITCH`], [`flags::DROPOUT`],
    /// [`flags::STANDSTILL`], [`flags::SPEED_CHANGE`]; also in the estimate's flags when
    /// there is one).
    pub faults: u32,
    /// The estimate, or why there is none (e.g. a dropout).
    pub estimate: Result<Estimate>,
}

/// The one serialised form of a revolution (with the `serde` feature): `rev`, `t_s`,
/// `first_sample`, `samples`, then the [`Estimate`]'s keys, or `error` (its message) when
/// there is no estimate. The JSON lines of `flexring estimate` and Python's dicts.
#[cfg(feature = "serde")]
impl serde::Serialize for Revolution {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        use alloc::string::{String, ToString};
        #[derive(serde::Serialize)]
        struct Repr<'a> {
            rev: usize,
            t_s: f64,
            first_sample: usize,
            samples: usize,
            #[serde(flatten)]
            estimate: Option<&'a Estimate>,
            #[serde(serialize_with = "flags::serialize", skip_serializing_if = "no_faults")]
            faults: u32,
            #[serde(skip_serializing_if = "Option::is_none")]
            error: Option<String>,
        }
        Repr {
            rev: self.rev,
            t_s: self.t_s,
            first_sample: self.first_sample,
            samples: self.samples,
            estimate: self.estimate.as_ref().ok(),
            // With an estimate its flags hold the faults.
            faults: if self.estimate.is_ok() {
                0
            } else {
                self.faults
            },
            error: self.estimate.as_ref().err().map(ToString::to_string),
        }
        .serialize(s)
    }
}

#[cfg(feature = "serde")]
fn no_faults(f: &u32) -> bool {
    *f == 0
}

/// The wheel angle integrated from a speed signal by the trapezoidal rule, for
/// [`StreamEstimator::push_with`] when a record gives the speed rather than the angle (a
/// vehicle-bus speed column, an FMU's speed input).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelAngle {
    radius_m: f64,
    /// The angle \[rad\] and the speed \[m/s\] at the last sample with a speed.
    last: Option<(f64, f64)>,
}

impl WheelAngle {
    /// An integrator for a wheel of rolling radius `radius_m` \[m\]; its first sample with a
    /// speed is at angle 0.
    pub fn new(radius_m: f64) -> WheelAngle {
        WheelAngle {
            radius_m,
            last: None,
        }
    }

    /// The angle \[rad\] at a sample `dt_s` \[s\] after the previous one, at `speed_mps`
    /// \[m/s\]: `θ + (v₀ + v) dt / 2R`. A non-finite speed (not known there) gives None and
    /// leaves the integration at its last sample with a speed.
    pub fn advance(&mut self, speed_mps: f64, dt_s: f64) -> Option<f64> {
        if !speed_mps.is_finite() {
            return None;
        }
        let a = match self.last {
            Some((a, v0)) => a + 0.5 * (v0 + speed_mps) / self.radius_m * dt_s,
            None => 0.0,
        };
        self.last = Some((a, speed_mps));
        Some(a)
    }
}

/// A streaming estimator: push samples, get one [`Revolution`] per revolution.
#[derive(Debug, Clone)]
pub struct StreamEstimator {
    est: Estimator,
    cfg: StreamConfig,
    sign: f64,
    radius: f64,
    /// The known constant period \[samples\].
    known_period: Option<f64>,
    /// The longest revolution \[samples\].
    max_period: usize,
    /// Raw samples not yet dropped (NaN for a non-finite one); capacity `cap`.
    buf: Vec<f64>,
    /// The inflation pressure at each sample of `buf` \[Pa\] (NaN: not given).
    pbuf: Vec<f64>,
    /// The wheel angle at each sample of `buf` \[rad\] (NaN: not given).
    abuf: Vec<f64>,
    cap: usize,
    /// The oriented signal of `buf`, and a copy for the median.
    s: Vec<f64>,
    sorted: Vec<f64>,
    /// Passages of the current pass: the highest sample's index, whether its run is complete.
    found: Vec<(usize, bool)>,
    /// Their centroids (buffer indices), with the missing ones filled in.
    cents: Vec<f64>,
    /// The revolution resampled to uniform angle.
    window: Vec<f64>,
    /// Stream index of `buf[0]`.
    offset: usize,
    /// Samples pushed.
    total: usize,
    level: Option<f64>,
    /// Stream index of the centroid of the last passage handled (estimated or skipped),
    /// while the samples after it are continuous.
    last_centroid: Option<f64>,
    /// Stream index below which every passage has been handled.
    done_until: f64,
    /// Samples pushed when the last revolution was estimated (or the level set).
    last_estimated: usize,
    /// The usual gap between passages \[samples\] (the median of the last pass).
    typical: f64,
    rev: usize,
    /// The passage (absolute centroid) whose early map (from two passages and their widths)
    /// misfit: it waits for the passage after it instead.
    early_failed: f64,
}

/// The angle map of one revolution: `θ(j) = a x + b x²`, `x = j − c` \[rad, samples\]; or,
/// when the stream gives the wheel angle (`column`: its value at the passage), that angle
/// less the passage's (`a` then its slope at the passage).
#[derive(Debug, Clone, Copy)]
struct AngleMap {
    c: f64,
    a: f64,
    b: f64,
    column: Option<f64>,
}

impl AngleMap {
    /// The quadratic through `(p, −2π)`, `(c, 0)`, `(n, 2π)`.
    fn through(p: f64, c: f64, n: f64) -> AngleMap {
        let (x1, x2) = (p - c, n - c);
        // a x1 + b x1² = −2π, a x2 + b x2² = 2π.
        let det = x1 * x2 * x2 - x2 * x1 * x1;
        let a = (-2.0 * PI * x2 * x2 - 2.0 * PI * x1 * x1) / det;
        let b = (2.0 * PI * x1 + 2.0 * PI * x2) / det;
        AngleMap {
            c,
            a,
            b,
            column: None,
        }
    }

    /// The quadratic through `(p, −2π)` and `(c, 0)` whose angular speeds at `p` and `c` are
    /// in the ratio `1 : r`: constant angular acceleration from one passage to the next,
    /// with the ratio of the speeds read from the passages' widths (`r = σ_p/σ_c`, a passage
    /// lasts the less the faster the wheel turns). `θ(x) = a x + b x²`, x = j − c, with
    /// `a = 4πr/((1+r)T)`, `b = 2π(r−1)/((1+r)T²)`, `T = c − p`.
    fn backward(p: f64, c: f64, r: f64) -> AngleMap {
        let t = c - p;
        AngleMap {
            c,
            a: 4.0 * PI * r / ((1.0 + r) * t),
            b: 2.0 * PI * (r - 1.0) / ((1.0 + r) * t * t),
            column: None,
        }
    }

    /// The quadratic through `(c, 0)` and `(n, 2π)` whose angular speeds at `c` and `n` are
    /// in the ratio `1 : r` (`r = σ_c/σ_n`, as [`AngleMap::backward`]):
    /// `a = 4π/((1+r)T)`, `b = 2π(r−1)/((1+r)T²)`, `T = n − c`.
    fn forward(c: f64, n: f64, r: f64) -> AngleMap {
        let t = n - c;
        AngleMap {
            c,
            a: 4.0 * PI / ((1.0 + r) * t),
            b: 2.0 * PI * (r - 1.0) / ((1.0 + r) * t * t),
            column: None,
        }
    }

    /// The constant-speed map with `period` samples per revolution.
    fn linear(c: f64, period: f64) -> AngleMap {
        AngleMap {
            c,
            a: 2.0 * PI / period,
            b: 0.0,
            column: None,
        }
    }

    /// The map of a wheel-angle column `angle` at the passage `c`, if the column is
    /// finite and increasing around it.
    fn of_column(c: f64, angle: &[f64]) -> Option<AngleMap> {
        let i = libm::floor(c) as usize;
        if i == 0 || i + 2 >= angle.len() {
            return None;
        }
        let (a0, a1, a2) = (angle[i - 1], angle[i], angle[i + 1]);
        let theta_c = a1 + (c - i as f64) * (a2 - a1);
        let slope = 0.5 * (a2 - a0);
        (theta_c.is_finite() && slope > 0.0).then_some(AngleMap {
            c,
            a: slope,
            b: 0.0,
            column: Some(theta_c),
        })
    }

    /// The sample index at angle θ from the passage: the root of `b x² + a x − θ` nearest
    /// 0, or the column's fractional index; None where the map is not monotonic.
    fn index(&self, theta: f64, angle: &[f64]) -> Option<f64> {
        if let Some(tc) = self.column {
            let target = tc + theta;
            // The last sample at or below the target (the column increases).
            let last = angle.len().checked_sub(1)?;
            if !(angle[0] <= target && angle[last] > target) {
                return None;
            }
            let hi = angle.partition_point(|a| *a <= target);
            let lo = hi - 1;
            let d = angle[hi] - angle[lo];
            return (d > 0.0).then(|| lo as f64 + (target - angle[lo]) / d);
        }
        let disc = self.a * self.a + 4.0 * self.b * theta;
        if disc < 0.0 || self.a <= 0.0 {
            return None;
        }
        // x = 2θ / (a + √disc): the stable form of (−a + √disc) / (2b), also for b = 0.
        Some(self.c + 2.0 * theta / (self.a + sqrt(disc)))
    }
}

/// Catmull–Rom cubic interpolation of `y` at the fractional index `x` (1 ≤ x ≤ len − 3).
fn cubic(y: &[f64], x: f64) -> f64 {
    let i = libm::floor(x) as usize;
    let t = x - i as f64;
    catmull_rom(y[i - 1], y[i], y[i + 1], y[i + 2], t)
}

/// Replaces spikes in `y`; returns whether any was replaced. `work` holds at least `y.len()`
/// values. Allocation-free.
///
/// A sample's residual against the cubic through its four neighbours is
/// `r_j = y_j − p_j`, `p_j = (−y_{j−2} + 4y_{j−1} + 4y_{j+1} − y_{j+2})/6`: zero on any
/// cubic, small on a smooth signal. A candidate has `|r_j|` above 10 noise deviations (the
/// sample noise of `y`) and the largest of its own and its two neighbours'. It is a spike
///
/// - if, with `y_j` put at `p_j`, its neighbours' residuals fall within the tolerance (the
///   neighbours of a lone spike see −2/3 of it, and nothing once it is gone): it takes `p_j`;
/// - or if `|r_j|` exceeds a fifth of the range of `y` (a gross outlier, maybe of several
///   samples): it takes the median of itself and its four neighbours.
///
/// A kink of a smooth signal (the edge of a sharply sampled patch) has a large residual
/// too, but its neighbours keep theirs: it is left alone. (A test on the median alone
/// "repaired" the sharp patch of a noiseless signal, whose noise is nearly zero, into a
/// flat top that then read as `clipped`.)
fn despike(y: &mut [f64], work: &mut [f64]) -> bool {
    let n = y.len();
    if n < 8 {
        return false;
    }
    let noise = sample_noise(y, work);
    let tol = 10.0 * noise;
    if tol.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
        return false;
    }
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let gross = 0.2 * (hi - lo);
    let predicted =
        |y: &[f64], j: usize| (-y[j - 2] + 4.0 * y[j - 1] + 4.0 * y[j + 1] - y[j + 2]) / 6.0;
    let residual = |y: &[f64], j: usize| -> f64 {
        if j < 2 || j + 2 >= y.len() {
            0.0
        } else {
            y[j] - predicted(y, j)
        }
    };
    let mut any = false;
    for j in 2..n - 2 {
        let r = residual(y, j).abs();
        if !(r > tol && r >= residual(y, j - 1).abs() && r >= residual(y, j + 1).abs()) {
            continue;
        }
        let (old, p) = (y[j], predicted(y, j));
        y[j] = p;
        if residual(y, j - 1).abs() <= tol && residual(y, j + 1).abs() <= tol {
            any = true;
        } else if r > gross {
            let mut w = [y[j - 2], y[j - 1], old, y[j + 1], y[j + 2]];
            w.sort_unstable_by(f64::total_cmp);
            y[j] = w[2];
            any = true;
        } else {
            y[j] = old;
        }
    }
    any
}

/// The passages in `s`: the highest sample of every run above `level` (runs closer than
/// `min_gap` samples merge), and whether the run is complete (ends `min_gap` samples before
/// the end of `s`, or `last`). Within the capacity of `out`.
fn passages(s: &[f64], level: f64, min_gap: usize, last: bool, out: &mut Vec<(usize, bool)>) {
    out.clear();
    let mut i = 0;
    while i < s.len() && out.len() < out.capacity() {
        if s[i] >= level {
            let mut best = i;
            let mut j = i;
            let mut last_above = i;
            while j < s.len() && j <= last_above + min_gap {
                if s[j] >= level {
                    last_above = j;
                    if s[j] > s[best] {
                        best = j;
                    }
                }
                j += 1;
            }
            // A run of fewer than three samples above the level is a glitch, not a patch.
            let wide = (i..=last_above).filter(|&k| s[k] >= level).count() >= 3;
            if wide {
                out.push((best, last || j < s.len()));
            }
            i = j;
        } else {
            i += 1;
        }
    }
}

/// The run of samples at or above `level` connected to `p` in the `len` samples `s(i)`:
/// its first and last indices.
fn run_around(s: impl Fn(usize) -> f64, len: usize, p: usize, level: f64) -> (usize, usize) {
    let (mut lo, mut hi) = (p, p);
    while lo > 0 && s(lo - 1) >= level {
        lo -= 1;
    }
    while hi + 1 < len && s(hi + 1) >= level {
        hi += 1;
    }
    (lo, hi)
}

/// The centroid of the passage around `p`: the mean sample index weighted by `s − level`
/// over the samples at or above `level` connected to `p` \[samples\].
fn centroid(s: &[f64], p: usize, level: f64) -> f64 {
    let (lo, hi) = run_around(|i| s[i], s.len(), p, level);
    let (mut w, mut wi) = (0.0, 0.0);
    for (i, v) in s.iter().enumerate().take(hi + 1).skip(lo) {
        w += v - level;
        wi += (v - level) * i as f64;
    }
    if w > 0.0 { wi / w } else { p as f64 }
}

/// The width of the passage around `c`: the standard deviation of the sample index weighted
/// by `s − level` over the samples at or above `level` connected to `c` \[samples\], with
/// `s = sign · y`. None when the run is empty or not inside `y`.
fn spread(y: &[f64], sign: f64, c: f64, level: f64) -> Option<f64> {
    let p = libm::round(c);
    if !(p >= 1.0 && p + 1.0 < y.len() as f64) {
        return None;
    }
    let p = p as usize;
    let s = |i: usize| sign * y[i];
    if s(p).is_nan() || s(p) < level || level.is_nan() {
        return None;
    }
    let (lo, hi) = run_around(s, y.len(), p, level);
    if lo == 0 || hi + 1 == y.len() {
        return None; // the run may go on beyond the buffer
    }
    let (mut w, mut m2) = (0.0, 0.0);
    for i in lo..=hi {
        let d = i as f64 - c;
        w += s(i) - level;
        m2 += (s(i) - level) * d * d;
    }
    let sd = sqrt(m2 / w);
    (w > 0.0 && sd.is_finite() && sd > 0.0).then_some(sd)
}

impl StreamEstimator {
    /// A stream on a tire: the estimator is made with `cfg` (its model rolling at the
    /// stream's known speed, or at rest) and every buffer sized for the longest revolution.
    /// Allocates.
    pub fn new(params: &Params, cfg: EstimatorConfig, stream: StreamConfig) -> Result<Self> {
        let fs = crate::rules::SAMPLE_RATE_HZ.check(stream.sample_rate_hz)?;
        crate::rules::MIN_SPEED_KMH.check(stream.min_speed_kmh)?;
        crate::rules::MAX_ACCELERATION_MPS2.check(stream.max_acceleration_mps2)?;
        if let Some(v) = stream.speed_kmh
            && !(v.is_finite() && v >= stream.min_speed_kmh)
        {
            return Err(Error::InvalidInput {
                name: "speed_kmh",
                value: v,
                reason: "the known speed must be finite and at least the stream's lowest speed",
            });
        }
        params.validate()?;
        let r = params.radius;
        let period = |kmh: f64| 2.0 * PI * r * fs / crate::kmh_to_mps(kmh);
        let max_period = libm::ceil(period(stream.min_speed_kmh)) as usize;
        if max_period > 4_000_000 {
            return Err(Error::InvalidInput {
                name: "sample_rate_hz",
                value: fs,
                reason: "a revolution at the lowest speed would exceed 4 million samples",
            });
        }
        if max_period < 64 {
            return Err(Error::InvalidInput {
                name: "sample_rate_hz",
                value: fs,
                reason: "a revolution needs at least 64 samples at the lowest speed",
            });
        }
        let mut ecfg = cfg;
        ecfg.max_samples = ecfg.max_samples.max(max_period + 8);
        let est = Estimator::new(params, stream.speed_kmh.unwrap_or(0.0), ecfg)?;
        // Four longest revolutions and a block: room for the detection (two revolutions, or
        // two seconds, whichever the level needs) and a revolution waiting for its next
        // passage.
        let cap = (4 * max_period).max(libm::ceil(2.0 * fs) as usize + 2 * max_period) + BLOCK;
        let passages_cap = cap / 16 + 4;
        Ok(StreamEstimator {
            est,
            cfg: stream,
            sign: cfg.kind.patch_sign(),
            radius: r,
            known_period: stream.speed_kmh.map(period),
            max_period,
            buf: Vec::with_capacity(cap),
            pbuf: Vec::with_capacity(cap),
            abuf: Vec::with_capacity(cap),
            cap,
            s: vec![0.0; cap],
            // Twice the buffer: the finite samples, and the noise's scratch after them.
            sorted: vec![0.0; 2 * cap],
            found: Vec::with_capacity(passages_cap),
            cents: Vec::with_capacity(2 * passages_cap),
            window: vec![0.0; max_period + 8],
            offset: 0,
            total: 0,
            level: None,
            last_centroid: None,
            done_until: f64::NEG_INFINITY,
            last_estimated: 0,
            typical: f64::NAN,
            rev: 0,
            early_failed: f64::NAN,
        })
    }

    /// The stream's configuration.
    pub fn config(&self) -> &StreamConfig {
        &self.cfg
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.total
    }

    /// Revolutions reported so far.
    pub fn revolutions(&self) -> usize {
        self.rev
    }

    /// Pushes samples (a non-finite one is kept as NaN: the revolution that holds it gets an
    /// error) and calls `out` for every revolution completed. Allocation-free.
    pub fn push(&mut self, samples: &[f64], out: &mut dyn FnMut(Revolution)) {
        self.push_inner(samples, None, None, out);
    }

    /// [`Self::push`] with the inflation pressure at each sample \[Pa\] (a TPMS reading; a
    /// non-finite one: not known there): each revolution is estimated at the pressure of its
    /// patch passage ([`Estimator::set_pressure`], within the estimator's
    /// [`EstimatorConfig::p0_range_pa`]; outside it the revolution gets an error).
    /// `p0_pa` has the length of `samples`. Allocation-free.
    pub fn push_with_pressure(
        &mut self,
        samples: &[f64],
        p0_pa: &[f64],
        out: &mut dyn FnMut(Revolution),
    ) -> Result<()> {
        self.push_with(samples, Some(p0_pa), None, out)
    }

    /// [`Self::push`] with, optionally, the pressure at each sample (as
    /// [`Self::push_with_pressure`]) and the wheel angle at each sample \[rad\] (an encoder,
    /// or the speed integrated; increasing). With the angle, a revolution is the samples
    /// within ±π of its passage's angle and is resampled on that angle: it needs no
    /// neighbouring passage (the first estimate is out within two revolutions), and a
    /// passage whose angle is not 2π ± π/4 from the one before is flagged `speed_change`
    /// (a false or missed passage). Each slice has the length of `samples`.
    /// Allocation-free.
    pub fn push_with(
        &mut self,
        samples: &[f64],
        p0_pa: Option<&[f64]>,
        wheel_angle_rad: Option<&[f64]>,
        out: &mut dyn FnMut(Revolution),
    ) -> Result<()> {
        for (name, v) in [("p0_pa", p0_pa), ("wheel_angle_rad", wheel_angle_rad)] {
            if let Some(v) = v
                && v.len() != samples.len()
            {
                return Err(Error::BufferLength {
                    name,
                    expected: samples.len(),
                    got: v.len(),
                });
            }
        }
        self.push_inner(samples, p0_pa, wheel_angle_rad, out);
        Ok(())
    }

    fn push_inner(
        &mut self,
        samples: &[f64],
        p0_pa: Option<&[f64]>,
        wheel_angle_rad: Option<&[f64]>,
        out: &mut dyn FnMut(Revolution),
    ) {
        let finite = |v: &f64| if v.is_finite() { *v } else { f64::NAN };
        let mut at = 0;
        while at < samples.len() {
            let room = BLOCK - self.total % BLOCK;
            let take = room.min(samples.len() - at);
            self.buf.extend(samples[at..at + take].iter().map(finite));
            for (buf, given) in [(&mut self.pbuf, p0_pa), (&mut self.abuf, wheel_angle_rad)] {
                match given {
                    Some(p) => buf.extend(p[at..at + take].iter().map(finite)),
                    None => buf.extend((0..take).map(|_| f64::NAN)),
                }
            }
            self.total += take;
            at += take;
            if self.total.is_multiple_of(BLOCK) {
                self.process(false, out);
            }
        }
    }

    /// Ends the stream: estimates what the last samples complete. Allocation-free.
    pub fn finish(&mut self, out: &mut dyn FnMut(Revolution)) {
        self.process(true, out);
    }

    /// Drops the oldest samples so that `keep` remain, forgetting the last passage (the
    /// next revolution cannot use it).
    fn trim(&mut self, keep: usize) {
        if self.buf.len() > keep {
            let drop = self.buf.len() - keep;
            self.buf.drain(..drop);
            self.pbuf.drain(..drop);
            self.abuf.drain(..drop);
            self.offset += drop;
            self.last_centroid = None;
        }
    }

    /// Cuts the buffered samples into revolutions and estimates each complete one; `last`
    /// at the end of the stream.
    fn process(&mut self, last: bool, out: &mut dyn FnMut(Revolution)) {
        self.find_passages(last);
        self.estimate_revolutions(out);
        // Bounded memory: what is left when the buffer is nearly full cannot become a
        // revolution (no passage in it has a complete revolution around it).
        if self.buf.len() + BLOCK > self.cap {
            self.trim(2 * self.max_period);
        }
    }

    /// The detection level once enough has arrived, then the passages' centroids (complete
    /// runs only) into `self.cents`, with the missing ones filled in.
    fn find_passages(&mut self, last: bool) {
        self.cents.clear();
        let n = self.buf.len();
        if n < 64 {
            return;
        }
        for (o, v) in self.s[..n].iter_mut().zip(&self.buf) {
            *o = self.sign * v;
        }
        let fs = self.cfg.sample_rate_hz;
        let min_gap = self.min_gap() as usize;
        // Without an estimate for four of the longest revolutions (a standstill, a change of
        // load that the level misses), detect afresh.
        if self.level.is_some() && self.total > self.last_estimated + 4 * self.max_period {
            self.level = None;
            self.last_estimated = self.total;
        }
        if self.level.is_none() {
            // The level's statistics over the buffer, every 256 samples (each an O(n)
            // selection over up to the whole buffer), every 2048 once the buffer holds two
            // of the longest revolutions (a flat or noisy signal), or at the end.
            let every = if n > 2 * self.max_period { 2048 } else { 256 };
            if !(last || self.total.is_multiple_of(every)) {
                return;
            }
            let Some(level) = self.detection_level(n) else {
                return;
            };
            let (level, med, high) = level;
            // Enough: a revolution and a quarter at a known speed (a whole passage is in);
            // else two complete passages of similar height a revolution apart, or after two
            // seconds two of any height.
            let enough = last
                || match self.known_period {
                    Some(p) => n as f64 >= 1.25 * p,
                    None => {
                        self.two_passages(level, med, high, true)
                            || (n as f64 >= 2.0 * fs && self.two_passages(level, med, high, false))
                    }
                };
            if !enough {
                return;
            }
            self.level = Some(level);
            self.last_estimated = self.total;
        }
        let Some(level) = self.level else { return };
        let s = &self.s[..n];
        passages(s, level, min_gap, last, &mut self.found);
        for &(p, complete) in &self.found {
            if !complete {
                break;
            }
            self.cents.push(centroid(s, p, level));
        }
        self.fill_missing();
    }

    /// The detection level of the first `n` samples of `self.s`, with the median and the
    /// robust high: the median `med`, the `k`-th highest sample `high` (k = max(8, n/500):
    /// a few glitch samples cannot move it, the tops of the passages do), and the level
    /// halfway between. None when the passages do not stand out of the noise (`high − med`
    /// under 8 noise deviations: a standstill, a flat or a pure-noise signal).
    fn detection_level(&mut self, n: usize) -> Option<(f64, f64, f64)> {
        let mut m = 0;
        for v in self.s[..n].iter().filter(|v| v.is_finite()) {
            self.sorted[m] = *v;
            m += 1;
        }
        if m < 64 {
            return None;
        }
        // The noise of the finite samples in order, before the selections reorder them (its
        // scratch: the second half of `sorted`).
        let noise = {
            let (head, tail) = self.sorted.split_at_mut(m);
            sample_noise(head, tail)
        };
        let sorted = &mut self.sorted[..m];
        let med = *sorted.select_nth_unstable_by(m / 2, f64::total_cmp).1;
        let k = (m / 500).max(8).min(m - 1);
        let high = *sorted.select_nth_unstable_by(m - 1 - k, f64::total_cmp).1;
        if high.partial_cmp(&(med + 8.0 * noise)) != Some(core::cmp::Ordering::Greater) {
            return None;
        }
        Some((med + 0.5 * (high - med), med, high))
    }

    /// Whether the buffer holds two consecutive complete passages above `level`, a
    /// plausible revolution apart (the speed between the stream's lowest and 400 km/h):
    /// with `strict`, both peaks reaching 80 % of the way from the median to the high (the
    /// level can then be fixed after two revolutions); else of any height (after two
    /// seconds). A standstill, a drift or noise has no such pair.
    fn two_passages(&mut self, level: f64, med: f64, high: f64, strict: bool) -> bool {
        const GAP: usize = 32;
        let s = &self.s[..self.buf.len()];
        passages(s, level, GAP, false, &mut self.found);
        let fs = self.cfg.sample_rate_hz;
        let shortest = 2.0 * PI * self.radius * fs / crate::kmh_to_mps(400.0);
        let longest = self.max_period as f64;
        let mut prev: Option<usize> = None;
        for &(p, done) in &self.found {
            let good = done
                && p >= GAP
                && p + GAP < s.len()
                && (!strict || s[p] >= med + 0.8 * (high - med));
            if !good {
                prev = None;
                continue;
            }
            if let Some(q) = prev {
                let gap = (p - q) as f64;
                if gap >= shortest && gap <= longest {
                    return true;
                }
            }
            prev = Some(p);
        }
        false
    }

    /// Fills in passages missing from `self.cents` (a gap over 1.5 times the typical one),
    /// evenly between their neighbours. The typical gap is the known period, or the median
    /// gap.
    fn fill_missing(&mut self) {
        // The last passage handled, before this pass's first, so that a passage missing
        // right after it is filled in too.
        let before = self
            .last_centroid
            .map(|l| l - self.offset as f64)
            .filter(|l| self.cents.first().is_some_and(|c| c > l))
            .filter(|_| self.cents.len() < self.cents.capacity());
        if let Some(l) = before {
            self.cents.insert(0, l);
        }
        self.fill_gaps();
        if before.is_some() {
            self.cents.remove(0);
        }
    }

    fn fill_gaps(&mut self) {
        let k = self.cents.len();
        if k < 2 {
            return;
        }
        let typical = match self.known_period {
            Some(p) => p,
            None => {
                // The median gap, by selection in the scratch buffer.
                let g = &mut self.sorted[..k - 1];
                for (i, w) in self.cents.windows(2).enumerate() {
                    g[i] = w[1] - w[0];
                }
                *g.select_nth_unstable_by((k - 1) / 2, f64::total_cmp).1
            }
        };
        if typical.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return;
        }
        self.typical = typical;
        // From the back, so that inserting does not move what is still to be looked at.
        let mut i = k - 1;
        while i > 0 {
            let gap = self.cents[i] - self.cents[i - 1];
            // Fill a gap of one or two lost passages, or one over missing samples (a
            // dropout); a longer gap without is a standstill, not lost passages.
            let (a, b) = (
                (libm::floor(self.cents[i - 1]).max(0.0) as usize).min(self.buf.len()),
                (libm::ceil(self.cents[i]).max(0.0) as usize).min(self.buf.len()),
            );
            let missing = self.buf[a..b].iter().any(|v| !v.is_finite());
            if gap > 1.5 * typical && (gap < 3.5 * typical || missing) {
                let parts = libm::round(gap / typical).max(2.0) as usize;
                for m in (1..parts).rev() {
                    if self.cents.len() == self.cents.capacity() {
                        return;
                    }
                    let c = self.cents[i - 1] + gap * m as f64 / parts as f64;
                    self.cents.insert(i, c);
                }
            }
            i -= 1;
        }
    }

    /// Estimates every revolution whose samples (and next passage) are in.
    fn estimate_revolutions(&mut self, out: &mut dyn FnMut(Revolution)) {
        let fs = self.cfg.sample_rate_hz;
        let mut drop_to = 0usize;
        let mut k = 0;
        while k < self.cents.len() {
            let c = self.cents[k];
            let abs = c + self.offset as f64;
            if abs < self.done_until {
                k += 1;
                continue; // handled in an earlier pass
            }
            let prev = if k > 0 {
                Some(self.cents[k - 1])
            } else {
                self.last_centroid.map(|l| l - self.offset as f64)
            };
            let next = self.cents.get(k + 1).copied();
            let column = AngleMap::of_column(c, &self.abuf);
            // The stream's first revolution need not wait for a passage on each side: with
            // one neighbour, the ratio of the two passages' widths gives the acceleration
            // (from the passage before; or, for the first passage when its whole revolution
            // is in the stream, to the passage after).
            let early = match (column, self.known_period, prev, next) {
                (None, None, Some(p), None) if self.rev == 0 && !self.early_failed_at(abs) => {
                    self.width_ratio(p, c).map(|r| AngleMap::backward(p, c, r))
                }
                (None, None, None, Some(n)) if self.rev == 0 => {
                    self.width_ratio(c, n).map(|r| AngleMap::forward(c, n, r))
                }
                _ => None,
            };
            let map = match (column, self.known_period, prev, next, early) {
                (Some(m), _, _, _, _) => m,
                (None, Some(p), _, _, _) => AngleMap::linear(c, p),
                (None, None, Some(p), Some(n), _) => AngleMap::through(p, c, n),
                (_, _, _, _, Some(m)) => m,
                // Wait for the passage after it.
                (None, None, Some(_), None, None) => break,
                (None, None, None, _, None) => {
                    // The first passage after a start or a gap: a neighbour only (one gap
                    // cannot tell the acceleration).
                    self.handled(abs);
                    k += 1;
                    continue;
                }
            };
            if let Some(tc) = map.column
                && self.abuf.last().is_some_and(|l| *l <= tc + PI)
            {
                break; // the wheel has not turned half a revolution past it yet
            }
            let (Some(j0), Some(j1)) = (map.index(-PI, &self.abuf), map.index(PI, &self.abuf))
            else {
                // Not monotonic over the revolution: no revolution there.
                self.handled(abs);
                k += 1;
                continue;
            };
            let n_out = libm::round(2.0 * PI / map.a) as usize;
            if j0 < 1.0 || n_out < 32 || n_out > self.window.len() {
                // The stream starts inside this revolution (or it is out of range).
                self.handled(abs);
                k += 1;
                continue;
            }
            if j1 + 3.0 > self.buf.len() as f64 {
                break; // not all of it has arrived
            }
            let speed_change = match (prev, next) {
                // With the wheel angle: the passage is a revolution after the one before.
                (Some(p), _) if map.column.is_some() => AngleMap::of_column(p, &self.abuf)
                    .and_then(|m| m.column)
                    .zip(map.column)
                    .is_some_and(|(a, b)| (b - a - 2.0 * PI).abs() > 0.25 * PI),
                (Some(p), Some(n)) if self.known_period.is_none() => {
                    let (t1, t2) = (c - p, n - c);
                    let alpha = (2.0 * PI / t2 - 2.0 * PI / t1) * fs * fs / (0.5 * (t1 + t2));
                    alpha.abs() * self.radius > self.cfg.max_acceleration_mps2
                }
                // The first revolution, by the widths: θ'' = 2b per sample².
                _ if early.is_some() => {
                    (2.0 * map.b * fs * fs).abs() * self.radius > self.cfg.max_acceleration_mps2
                }
                _ => false,
            };
            let mut faults = if speed_change { flags::SPEED_CHANGE } else { 0 };
            // A neighbour far away with nothing between: the wheel stood still.
            let typical = self.known_period.unwrap_or(self.typical);
            let far = |g: f64| typical.is_finite() && g > 2.0 * typical;
            if prev.is_some_and(|p| far(c - p)) || next.is_some_and(|n| far(n - c)) {
                faults |= flags::STANDSTILL;
            }
            let (first, end) = (
                libm::floor(j0) as usize,
                (libm::ceil(j1) as usize + 1).min(self.buf.len()),
            );
            // Missing samples (with the interpolation's reach): a dropout. Else spikes are
            // replaced (`despike`).
            let reach = (first.saturating_sub(1), (end + 2).min(self.buf.len()));
            if self.buf[reach.0..reach.1].iter().any(|v| !v.is_finite()) {
                faults |= flags::DROPOUT;
            } else if despike(&mut self.buf[first..end], &mut self.s) {
                faults |= flags::GLITCH;
            }
            // A wheel-angle column must be finite and increase over the revolution.
            let mut broken = map.column.is_some() && {
                let hi = (libm::ceil(j1) as usize + 1).min(self.abuf.len());
                !self.abuf[first..hi].windows(2).all(|w| w[1] > w[0])
            };
            for i in 0..n_out {
                let theta = (i as f64 - (n_out / 2) as f64) * 2.0 * PI / n_out as f64;
                self.window[i] = match map.index(theta, &self.abuf) {
                    Some(x) if !broken && x >= 1.0 && x + 2.0 < self.buf.len() as f64 => {
                        cubic(&self.buf, x)
                    }
                    _ => {
                        broken = true;
                        f64::NAN
                    }
                };
            }
            let raw = &self.buf[first..end];
            // The pressure at the passage, when the stream gives one.
            let pressure = self.pbuf[(libm::round(c).max(0.0) as usize).min(self.pbuf.len() - 1)];
            let estimate = if faults & flags::DROPOUT != 0 {
                Err(Error::InvalidChoice {
                    name: "revolution",
                    reason: "dropout: it holds missing samples",
                })
            } else if broken {
                Err(Error::InvalidChoice {
                    name: "revolution",
                    reason: "its angle map leaves the samples (or the wheel angle does not increase)",
                })
            } else {
                // `s` is free now: scratch for the noise.
                let noise = sample_noise(raw, &mut self.s);
                let speed_mps = map.a * fs * self.radius;
                let fs_eq = n_out as f64 * map.a * fs / (2.0 * PI);
                let set = if pressure.is_finite() {
                    self.est.set_pressure(pressure)
                } else {
                    Ok(())
                };
                set.and_then(|()| {
                    self.est
                        .estimate_with_noise(
                            &self.window[..n_out],
                            fs_eq,
                            Some(crate::mps_to_kmh(speed_mps)),
                            Some(noise),
                        )
                        .map(|mut e| {
                            e.flags |= faults;
                            // On the raw samples: interpolation overshoots a clipped plateau.
                            if clipped(raw) {
                                e.flags |= flags::CLIPPED;
                            }
                            e
                        })
                })
            };
            // An early map (the first revolution, from two passages and their widths) that
            // does not fit is not reported: the passage waits for the one after it (or, the
            // first passage, stays a neighbour only), and the fit forgets it.
            if early.is_some()
                && !estimate
                    .as_ref()
                    .is_ok_and(|e| e.flags & (flags::MISFIT | flags::NOT_CONVERGED) == 0)
            {
                self.est.reset();
                self.early_failed = abs;
                if next.is_none() {
                    break;
                }
                self.handled(abs);
                k += 1;
                continue;
            }
            if estimate.as_ref().is_ok_and(|e| e.flags == 0) {
                self.last_estimated = self.total;
            }
            self.rev += 1;
            out(Revolution {
                rev: self.rev,
                t_s: abs / fs,
                first_sample: first + self.offset,
                samples: raw.len(),
                faults,
                estimate,
            });
            self.handled(abs);
            // Keep from a quarter revolution after this passage: the next revolution's
            // samples start about half a revolution after it.
            drop_to = libm::floor(c + 0.25 * 2.0 * PI / map.a).max(0.0) as usize;
            k += 1;
        }
        let drop_to = drop_to.min(self.buf.len());
        if drop_to > 0 {
            self.buf.drain(..drop_to);
            self.pbuf.drain(..drop_to);
            self.abuf.drain(..drop_to);
            self.offset += drop_to;
        }
    }

    /// Marks the passage at stream index `abs` handled.
    /// The ratio `σ_a/σ_b` of the widths of the passages at `a` and `b` ([`spread`]), when
    /// both are real passages in the buffer and the ratio is plausible (0.8 to 1.25: a
    /// speed change of at most a quarter over a revolution).
    fn width_ratio(&self, a: f64, b: f64) -> Option<f64> {
        let level = self.level?;
        let wa = spread(&self.buf, self.sign, a, level)?;
        let wb = spread(&self.buf, self.sign, b, level)?;
        let r = wa / wb;
        (0.8..=1.25).contains(&r).then_some(r)
    }

    /// Whether the early map of the passage at `abs` (absolute samples) misfit before (the
    /// centroid is recomputed each pass: within half a sample).
    fn early_failed_at(&self, abs: f64) -> bool {
        (abs - self.early_failed).abs() < 0.5
    }

    fn handled(&mut self, abs: f64) {
        self.last_centroid = Some(abs);
        self.done_until = abs + 0.5 * self.min_gap();
    }

    /// Runs above the level closer than this merge into one passage \[samples\]: a quarter of
    /// the known period, else 32.
    fn min_gap(&self) -> f64 {
        self.known_period.map_or(32.0, |p| p / 4.0)
    }
}
