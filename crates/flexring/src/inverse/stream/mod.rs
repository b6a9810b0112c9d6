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
//! 5. **Gaps and standstills.** Passages missing from a run of regular ones (1.5 to 3.5
//!    typical gaps, or any gap over missing samples) are filled in evenly, so a dropout
//!    costs one revolution per lost one; the typical gap is the median, or the last
//!    steady revolution's when shorter. A neighbour over two typical gaps away flags a
//!    revolution [`flags::STANDSTILL`]; a passage left without a next one for longer than
//!    the stream buffers is one row without an estimate, flagged `standstill`. Runs of one
//!    repeated value longer than half the longest revolution (a sensor at rest) stay out of
//!    the detection level. A wheel angle given with the samples is unwrapped; where it is
//!    missing, constant or decreasing a revolution takes its angle from the passages
//!    ([`StreamEstimator::angle_fallbacks`]).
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

mod angle;
mod detect;
mod lateral;
mod revolutions;
mod signal;
mod tracking;

pub use lateral::REVOLUTION_LATERAL_KEYS;
use tracking::Tracking;
pub use tracking::{
    SavedTrack, TRACK_EVERY, TRACK_RELINEARISE, TRACK_STEP, TRACKABLE, TrackSpec, TrackValues,
    track_keys,
};

use angle::AngleMap;
use signal::{centroid, cubic, despike, passages, spread};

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
    /// The tracked tire parameters after this revolution, when the stream tracks
    /// ([`StreamEstimator::with_tracking`]).
    pub track: Option<TrackValues>,
    /// The lateral estimate of this revolution, or why there is none, when the stream has
    /// a lateral channel ([`StreamEstimator::with_lateral`]) and the in-plane estimate
    /// succeeded.
    pub lateral: Option<Result<crate::inverse::lateral::LateralEstimate>>,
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
            // An error row's flags (its faults) under the key every row has, `flags`.
            #[serde(
                rename = "flags",
                serialize_with = "error_flags",
                skip_serializing_if = "Option::is_none"
            )]
            faults: Option<u32>,
            #[serde(skip_serializing_if = "Option::is_none")]
            error: Option<String>,
            #[serde(flatten, skip_serializing_if = "Option::is_none")]
            track: Option<&'a TrackValues>,
            #[serde(flatten, skip_serializing_if = "Option::is_none")]
            lateral: Option<lateral::LateralRepr>,
        }
        Repr {
            rev: self.rev,
            t_s: self.t_s,
            first_sample: self.first_sample,
            samples: self.samples,
            estimate: self.estimate.as_ref().ok(),
            // With an estimate its flags hold the faults.
            faults: self.estimate.is_err().then_some(self.faults),
            error: self.estimate.as_ref().err().map(ToString::to_string),
            track: self.track.as_ref(),
            lateral: self.lateral.as_ref().map(lateral::LateralRepr::of),
        }
        .serialize(s)
    }
}

#[cfg(feature = "serde")]
fn error_flags<S: serde::Serializer>(
    bits: &Option<u32>,
    s: S,
) -> core::result::Result<S::Ok, S::Error> {
    flags::serialize(&bits.unwrap_or(0), s)
}

/// The wheel angle integrated from a speed signal by the trapezoidal rule, for
/// [`StreamEstimator::push_with`] when a record gives the speed rather than the angle (a
/// vehicle-bus speed column, an FMU's speed input).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelAngle {
    radius_m: f64,
    /// The angle \[rad\] and the speed \[m/s\] at the last sample with a speed.
    last: Option<(f64, f64)>,
    /// The time since that sample over samples without a speed \[s\].
    skipped_s: f64,
}

impl WheelAngle {
    /// An integrator for a wheel of rolling radius `radius_m` \[m\]; its first sample with a
    /// speed is at angle 0.
    pub fn new(radius_m: f64) -> WheelAngle {
        WheelAngle {
            radius_m,
            last: None,
            skipped_s: 0.0,
        }
    }

    /// The angle \[rad\] at a sample `dt_s` \[s\] after the previous one, at `speed_mps`
    /// \[m/s\]: `θ + (v₀ + v) Δt / 2R`, Δt from the last sample with a speed. A non-finite
    /// speed (not known there) gives None, and its time is bridged by the next speed (a
    /// lone NaN in a speed column cost its interval: the angle drifted 7 mrad a NaN).
    pub fn advance(&mut self, speed_mps: f64, dt_s: f64) -> Option<f64> {
        if !speed_mps.is_finite() {
            if dt_s.is_finite() {
                self.skipped_s += dt_s;
            }
            return None;
        }
        let dt = dt_s + core::mem::replace(&mut self.skipped_s, 0.0);
        let a = match self.last {
            Some((a, v0)) => a + 0.5 * (v0 + speed_mps) / self.radius_m * dt,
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
    /// The most passages `found` holds (and half of what `cents` holds): fixed at
    /// construction, not read from the vectors' capacities, which a clone (an FMU state
    /// copy) does not keep (a copied stream found no passage any more, #24 item 17).
    passages_cap: usize,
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
    /// The length of the last revolution estimated at a steady speed \[samples\] (no
    /// `speed_change` or `standstill`; infinite before the first and after a re-arm).
    last_clean_period: f64,
    /// The wheel angle's unwrapping: the last finite angle given and the multiple of 2π
    /// added to it (a column wrapped to ±π, or to [0, 2π), is unwrapped as it comes).
    angle_last: f64,
    angle_turns: f64,
    /// Revolutions whose wheel angle could not be used (missing, constant or decreasing
    /// around the passage) and that took their angle from the passages instead.
    angle_fallbacks: usize,
    rev: usize,
    /// The passage (absolute centroid) whose early map (from two passages and their widths)
    /// misfit: it waits for the passage after it instead.
    early_failed: f64,
    /// The tracking layer, when the stream tracks tire parameters.
    track: Option<alloc::boxed::Box<Tracking>>,
    /// The lateral layer, when the stream has a lateral channel.
    lateral: Option<alloc::boxed::Box<lateral::StreamLateral>>,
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
            // The lowest speed is what sets the longest revolution (a 0.001 km/h one blamed
            // the sample rate, #24 item 21).
            return Err(Error::InvalidInput {
                name: "min_speed_kmh",
                value: stream.min_speed_kmh,
                reason: "at this lowest speed a revolution would exceed 4 million samples at the \
                         sample rate: raise min_speed_kmh (or lower sample_rate_hz)",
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
            passages_cap,
            cents: Vec::with_capacity(2 * passages_cap),
            window: vec![0.0; max_period + 8],
            offset: 0,
            total: 0,
            level: None,
            last_centroid: None,
            done_until: f64::NEG_INFINITY,
            last_estimated: 0,
            typical: f64::NAN,
            last_clean_period: f64::INFINITY,
            angle_last: f64::NAN,
            angle_turns: 0.0,
            angle_fallbacks: 0,
            rev: 0,
            early_failed: f64::NAN,
            track: None,
            lateral: None,
        })
    }

    /// [`Self::new`] with self-calibration: while each revolution's loads are estimated the
    /// keys of `spec` are tracked ([`TrackSpec`], `tracking` below), and every
    /// [`Revolution::track`] reports their values. The estimator is made for the tracked
    /// tire (from the saved state when `spec` has one) and rebuilt as it moves (a set-up of
    /// milliseconds that allocates, when a value moved more than [`TRACK_RELINEARISE`]).
    pub fn with_tracking(
        params: &Params,
        cfg: EstimatorConfig,
        stream: StreamConfig,
        spec: &TrackSpec,
    ) -> Result<Self> {
        let mut s = Self::new(params, cfg, stream)?;
        let ecfg = *s.est.config();
        let (t, now) = Tracking::new(params, spec, stream.speed_kmh.unwrap_or(0.0), ecfg)?;
        if now != *params {
            s.est = Estimator::new(&now, stream.speed_kmh.unwrap_or(0.0), ecfg)?;
        }
        s.track = Some(alloc::boxed::Box::new(t));
        Ok(s)
    }

    /// What the tracker has learned (to start the next trip from), when the stream tracks.
    pub fn track_state(&self) -> Option<SavedTrack> {
        self.track.as_ref().map(|t| t.saved())
    }

    /// The tracked values now, when the stream tracks.
    pub fn track_values(&self) -> Option<TrackValues> {
        self.track.as_ref().map(|t| t.values())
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
        self.push_inner(samples, None, None, None, out);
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
        self.push_channels(samples, None, p0_pa, wheel_angle_rad, out)
    }

    /// [`Self::push_with`] and, with a lateral layer, its samples (None: missing).
    fn push_channels(
        &mut self,
        samples: &[f64],
        lateral: Option<&[f64]>,
        p0_pa: Option<&[f64]>,
        wheel_angle_rad: Option<&[f64]>,
        out: &mut dyn FnMut(Revolution),
    ) -> Result<()> {
        for (name, v) in [
            ("p0_pa", p0_pa),
            ("wheel_angle_rad", wheel_angle_rad),
            ("lateral", lateral),
        ] {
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
        self.push_inner(samples, lateral, p0_pa, wheel_angle_rad, out);
        Ok(())
    }

    fn push_inner(
        &mut self,
        samples: &[f64],
        lateral: Option<&[f64]>,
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
            match p0_pa {
                Some(p) => self.pbuf.extend(p[at..at + take].iter().map(finite)),
                None => self.pbuf.extend((0..take).map(|_| f64::NAN)),
            }
            if let Some(l) = self.lateral.as_mut() {
                match lateral {
                    Some(v) => l.buf.extend(v[at..at + take].iter().map(finite)),
                    None => l.buf.extend((0..take).map(|_| f64::NAN)),
                }
            }
            match wheel_angle_rad {
                Some(a) => {
                    for &raw in &a[at..at + take] {
                        let unwrapped = self.unwrap_angle(raw);
                        self.abuf.push(unwrapped);
                    }
                }
                None => self.abuf.extend((0..take).map(|_| f64::NAN)),
            }
            self.total += take;
            at += take;
            if self.total.is_multiple_of(BLOCK) {
                self.process(false, out);
            }
        }
    }

    /// The wheel angle `raw` \[rad\] unwrapped: a step back of more than π from the last
    /// finite angle is a wrap (2π added from there on), a step forward of more than π one
    /// the other way. NaN (not known) stays NaN.
    fn unwrap_angle(&mut self, raw: f64) -> f64 {
        if !raw.is_finite() {
            return f64::NAN;
        }
        if self.angle_last.is_finite() {
            let step = raw - self.angle_last;
            if step < -PI {
                self.angle_turns += 2.0 * PI * libm::round(-step / (2.0 * PI)).max(1.0);
            } else if step > PI {
                self.angle_turns -= 2.0 * PI * libm::round(step / (2.0 * PI)).max(1.0);
            }
        }
        self.angle_last = raw;
        raw + self.angle_turns
    }

    /// How many revolutions so far could not use the wheel angle given with the samples
    /// (missing, constant or decreasing around their passage) and took their angle from the
    /// passages instead (what `flexring estimate` says at the end).
    pub fn angle_fallbacks(&self) -> usize {
        self.angle_fallbacks
    }

    /// Ends the stream: estimates what the last samples complete. Allocation-free.
    pub fn finish(&mut self, out: &mut dyn FnMut(Revolution)) {
        self.process(true, out);
    }

    /// Drops the oldest samples so that `keep` remain, forgetting the last passage (the
    /// next revolution cannot use it). Returns the passage forgotten (its absolute sample),
    /// if there was one.
    fn trim(&mut self, keep: usize) -> Option<f64> {
        if self.buf.len() > keep {
            let drop = self.buf.len() - keep;
            self.buf.drain(..drop);
            self.pbuf.drain(..drop);
            self.abuf.drain(..drop);
            if let Some(l) = self.lateral.as_mut() {
                l.buf.drain(..drop);
            }
            self.offset += drop;
            return self.last_centroid.take();
        }
        None
    }

    /// Cuts the buffered samples into revolutions and estimates each complete one; `last`
    /// at the end of the stream.
    fn process(&mut self, last: bool, out: &mut dyn FnMut(Revolution)) {
        self.find_passages(last);
        self.estimate_revolutions(out);
        // Bounded memory: what is left when the buffer is nearly full cannot become a
        // revolution (no passage in it has a complete revolution around it).
        if self.buf.len() + BLOCK > self.cap
            && let Some(passage) = self.trim(2 * self.max_period)
        {
            // A passage and no other for longer than the longest revolution the stream
            // follows: the wheel stands still (or turns slower than min_speed_kmh). One row
            // says so, from that passage, so that the gap is visible in the revolutions
            // (the revolutions around it cannot be estimated: #24 item 12).
            let fs = self.cfg.sample_rate_hz;
            self.last_clean_period = f64::INFINITY;
            self.rev += 1;
            out(Revolution {
                rev: self.rev,
                t_s: passage / fs,
                first_sample: libm::round(passage).max(0.0) as usize,
                samples: self
                    .total
                    .saturating_sub(libm::round(passage).max(0.0) as usize),
                faults: flags::STANDSTILL,
                estimate: Err(Error::InvalidChoice {
                    name: "revolution",
                    reason: "standstill: no patch passage for longer than a revolution at the \
                             lowest speed followed (min_speed_kmh)",
                }),
                track: self.track_values(),
                lateral: None,
            });
        }
    }
}
