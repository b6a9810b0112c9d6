//! The estimator FMU's unit: the stream estimator on the sample stream, its outputs held from
//! revolution to revolution, its inputs kept for a serialised state.

use super::Setup;
use crate::error::{FmuError, Result};
use crate::variables::Value;
use crate::version::{FmiFunction, FmiVersion};
use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::stream::{
    Revolution, StreamConfig, StreamEstimator, TRACKABLE, TrackSpec, WheelAngle,
};
use flexring::sensor::SensorKind;

/// The flags after which an estimate is not to be trusted (`valid` is false): everything
/// but `sliding` (the slip alone is unknown, and is NaN) and `glitch` (a spike was repaired).
pub const INVALID_FLAGS: u32 = flags::CLIPPED
    | flags::NO_PATCH
    | flags::MISFIT
    | flags::NOT_CONVERGED
    | flags::OUT_OF_RANGE
    | flags::SPEED_CHANGE
    | flags::DROPOUT
    | flags::STANDSTILL
    | flags::PARSE_ERROR;

/// The most steps whose inputs the estimator keeps for a serialised state (32 MB; 105 s at
/// 10 kHz). Past them `fmi2SerializeFMUstate` fails with a message, while the in-memory
/// `fmi2GetFMUstate`/`fmi2SetFMUstate` go on working.
pub const MAX_HISTORY_STEPS: usize = 1 << 20;

/// The estimator on the sample stream: made at the first step (the sample rate is
/// 1/step), fed one sample a step, its outputs held from revolution to revolution.
#[derive(Debug, Clone)]
pub struct EstimatorUnit {
    setup: Setup,
    kind: SensorKind,
    /// The value reference of the input its samples come in (`strain`, `dz_m` or
    /// `a_r_mps2`).
    pub(super) sample_input: usize,
    stream: Option<StreamEstimator>,
    pub(super) step_s: f64,
    /// The time of the first sample \[s\]: the stream's times count from it.
    t_first_s: f64,
    /// The wheel angle integrated from the known speed.
    angle: WheelAngle,
    /// Every input so far (time, sample, speed, p0): what a serialised state replays
    /// (32 bytes a step), up to [`MAX_HISTORY_STEPS`].
    pub(super) history: Vec<[f64; 4]>,
    /// More steps than [`MAX_HISTORY_STEPS`] were taken: the history stopped growing.
    pub(super) history_full: bool,
    /// [`MAX_HISTORY_STEPS`], lower in tests.
    pub(super) history_limit: usize,
    last: Option<Revolution>,
    revolutions: usize,
    /// The tire keys tracked (the parameter `track`), if any.
    track: Option<TrackSpec>,
}

impl EstimatorUnit {
    pub(super) fn new(
        setup: Setup,
        kind: SensorKind,
        sample_input: usize,
        track: Option<TrackSpec>,
    ) -> EstimatorUnit {
        EstimatorUnit {
            angle: WheelAngle::new(setup.params.radius),
            setup,
            kind,
            sample_input,
            stream: None,
            step_s: f64::NAN,
            t_first_s: 0.0,
            history: Vec::new(),
            history_full: false,
            history_limit: MAX_HISTORY_STEPS,
            last: None,
            revolutions: 0,
            track,
        }
    }

    fn make_stream(&self, step_s: f64) -> Result<StreamEstimator> {
        let params = self.setup.params;
        let mut cfg = EstimatorConfig::new(self.kind);
        cfg.load = self.setup.load;
        cfg.gravity = self.setup.gravity && self.kind == SensorKind::Accelerometer;
        cfg.sensor_offset_m = Some(self.setup.sensor_offset_m);
        cfg.p0_range_pa = Some(flexring::config::pressure_range_pa(params.p0));
        let stream = StreamConfig::new(1.0 / step_s);
        Ok(match &self.track {
            Some(spec) => StreamEstimator::with_tracking(&params, cfg, stream, spec)?,
            None => StreamEstimator::new(&params, cfg, stream)?,
        })
    }

    /// A step of the stream; an error names the step function of FMI `version`.
    pub(super) fn step(
        &mut self,
        version: FmiVersion,
        t_s: f64,
        step_s: f64,
        sample: f64,
        speed_kmh: f64,
        p0_pa: f64,
    ) -> Result<()> {
        if self.stream.is_none() {
            self.stream = Some(self.make_stream(step_s)?);
            self.step_s = step_s;
            self.t_first_s = t_s;
        } else if (step_s - self.step_s).abs() > 1e-9 * self.step_s {
            return Err(FmuError::Step {
                function: FmiFunction::DoStep.name(version),
                t_s,
                step_s,
                reason: format!(
                    "the estimator samples at one rate: keep the communication step at {} s",
                    self.step_s
                ),
            });
        }
        if self.history.len() < self.history_limit {
            self.history.push([t_s, sample, speed_kmh, p0_pa]);
        } else {
            self.history_full = true;
        }
        // A speed of 0 is "not known": no angle for this sample.
        let v = if speed_kmh > 0.0 {
            flexring::kmh_to_mps(speed_kmh)
        } else {
            f64::NAN
        };
        let theta = self.angle.advance(v, step_s).unwrap_or(f64::NAN);
        // A tracked pressure is the tracker's: the input at the tire's own value (not set)
        // does not reset it every revolution.
        let tracks_p0 = self.track.as_ref().is_some_and(|t| t.keys.contains(&"p0"));
        let p0_pa = if tracks_p0 && p0_pa == self.setup.params.p0 {
            f64::NAN
        } else {
            p0_pa
        };
        let (mut last, mut count) = (None, 0);
        let stream = self.stream.as_mut().ok_or(FmuError::NotSettable {
            name: "stream",
            reason: "not made",
        })?;
        stream.push_with(
            &[sample],
            Some(&[p0_pa]),
            theta.is_finite().then_some(&[theta][..]),
            &mut |r| {
                last = Some(r);
                count += 1;
            },
        )?;
        if last.is_some() {
            self.last = last;
            self.revolutions += count;
        }
        Ok(())
    }

    /// The outputs, in the table's order: the estimate's, then each trackable key's value and
    /// standard error (NaN when not tracked). Allocation-free.
    pub(super) fn outputs(&self) -> [(&'static str, Value); 10 + 2 * TRACKABLE.len()] {
        let nan = f64::NAN;
        let (fz, fz_se, fx, slip, len, low, t, valid, fl) = match &self.last {
            Some(Revolution {
                estimate: Ok(e),
                t_s,
                ..
            }) => (
                e.fz_n,
                e.fz_se_n,
                e.fx_n,
                e.slip.unwrap_or(nan),
                e.contact_length_m,
                e.rim_lowering_m,
                self.t_first_s + *t_s,
                e.flags & INVALID_FLAGS == 0,
                e.flags,
            ),
            Some(r) => (
                nan,
                nan,
                nan,
                nan,
                nan,
                nan,
                self.t_first_s + r.t_s,
                false,
                r.faults,
            ),
            // Before the first revolution: no estimate (NaN), not valid.
            None => (nan, nan, nan, nan, nan, nan, nan, false, 0),
        };
        let head = [
            ("fz_n", Value::Real(fz)),
            ("fz_se_n", Value::Real(fz_se)),
            ("fx_n", Value::Real(fx)),
            ("slip", Value::Real(slip)),
            ("contact_length_m", Value::Real(len)),
            ("rim_lowering_m", Value::Real(low)),
            ("revolution_t_s", Value::Real(t)),
            ("valid", Value::Boolean(valid)),
            ("flags", Value::Integer(fl as i32)),
            ("revolutions", Value::Integer(self.revolutions as i32)),
        ];
        let track = self.last.as_ref().and_then(|r| r.track.as_ref());
        core::array::from_fn(|i| {
            if i < head.len() {
                return head[i].clone();
            }
            let (k, se) = ((i - head.len()) / 2, (i - head.len()) % 2 == 1);
            let key = TRACKABLE[k];
            let v = track
                .and_then(|t| {
                    (0..t.n)
                        .find(|j| t.keys[*j] == key)
                        .map(|j| if se { t.std_errors[j] } else { t.values[j] })
                })
                .unwrap_or(f64::NAN);
            (crate::variables::track_output(key, se), Value::Real(v))
        })
    }

    /// The steps of `history` taken again (for a state read back in FMI `version`).
    pub(super) fn replay(
        &mut self,
        version: FmiVersion,
        step_s: f64,
        history: &[[f64; 4]],
    ) -> Result<()> {
        for [t, x, v, p] in history {
            self.step(version, *t, step_s, *x, *v, *p)?;
        }
        Ok(())
    }
}
