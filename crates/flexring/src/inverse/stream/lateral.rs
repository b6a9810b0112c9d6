//! The lateral channel of a stream (issue #27): a second channel beside the in-plane one,
//! resampled on the same angle map, estimated on the in-plane estimate of the same
//! revolution ([`crate::inverse::lateral`]).
//!
//! Each revolution whose in-plane estimate succeeded: the lateral samples are resampled
//! to the same uniform angles; the in-plane estimator's model holds the contact pressure
//! at its estimate, and its frame ([`crate::inverse::estimate::SolvedFrame`]) places the
//! samples in the model's angle; the lateral brush on that patch is fitted to the
//! channel's harmonics (its slip angle, Fy and Mz with standard errors). A revolution
//! without an in-plane estimate has no lateral one either.

use super::*;
use crate::inverse::lateral::{LateralChannel, LateralEstimate, LateralEstimator};

/// The stream's lateral layer: the channel, its estimator, its raw samples (parallel to
/// the in-plane ones) and the resampled revolution.
#[derive(Debug, Clone)]
pub(super) struct StreamLateral {
    pub(super) channel: LateralChannel,
    est: LateralEstimator,
    /// Raw lateral samples, aligned with the stream's `buf` (NaN: missing).
    pub(super) buf: Vec<f64>,
    window: Vec<f64>,
}

impl StreamEstimator {
    /// The stream with a lateral channel `channel` (`strain_diff` of a gauge pair, or the
    /// accelerometer's `a_y`), pushed beside the in-plane samples with
    /// [`StreamEstimator::push_with_lateral`]; every [`Revolution::lateral`] then holds that
    /// revolution's slip angle, Fy and Mz. The lateral brush is planned for the largest
    /// patch of the estimator's load range, comparing as many harmonics as the in-plane fit.
    /// Allocates.
    pub fn with_lateral(mut self, channel: LateralChannel) -> Result<Self> {
        self.set_lateral(channel)?;
        Ok(self)
    }

    /// [`StreamEstimator::with_lateral`] on a stream in place (the C ABI's
    /// `flexring_stream_lateral`). Allocates.
    pub fn set_lateral(&mut self, channel: LateralChannel) -> Result<()> {
        let ecfg = *self.est.config();
        // The top load's patch, with room for the slip's shift of it.
        let top = self.est.patch_points_at(ecfg.fz_max_n)?;
        let capacity = (top + top / 10 + 4).min(crate::config::LATERAL_MAX_POINTS);
        let harmonics = ecfg.modes.min(crate::config::LATERAL_MODES);
        let est = LateralEstimator::new(
            self.est.params(),
            self.cfg.speed_kmh.unwrap_or(0.0),
            capacity,
            harmonics,
        )?;
        let mut buf = Vec::with_capacity(self.cap);
        buf.extend((0..self.buf.len()).map(|_| f64::NAN));
        self.lateral = Some(alloc::boxed::Box::new(StreamLateral {
            channel,
            est,
            buf,
            window: vec![0.0; self.window.len()],
        }));
        Ok(())
    }

    /// Whether the stream has a lateral channel ([`StreamEstimator::with_lateral`]).
    pub fn has_lateral(&self) -> bool {
        self.lateral.is_some()
    }

    /// [`StreamEstimator::push_with`] with the lateral channel's samples `lateral` (the
    /// length of `samples`; a non-finite one is missing: its revolution's lateral estimate
    /// is an error). An error without [`StreamEstimator::with_lateral`]. Allocation-free.
    pub fn push_with_lateral(
        &mut self,
        samples: &[f64],
        lateral: &[f64],
        p0_pa: Option<&[f64]>,
        wheel_angle_rad: Option<&[f64]>,
        out: &mut dyn FnMut(Revolution),
    ) -> Result<()> {
        if self.lateral.is_none() {
            return Err(Error::InvalidChoice {
                name: "lateral",
                reason: "the stream has no lateral channel: make it with with_lateral",
            });
        }
        self.push_channels(samples, Some(lateral), p0_pa, wheel_angle_rad, out)
    }
}

impl StreamLateral {
    /// The lateral estimator at the tracked tire `params` (a tracking stream's rebuild); a
    /// tire it refuses leaves it at the last one.
    pub(super) fn set_tire(&mut self, params: &Params) {
        let _ = self.est.set_tire(params);
    }

    /// The revolution `n_out` samples long on `map` (the in-plane window's angles) of the
    /// lateral channel, estimated on the in-plane estimator's last case `est` at
    /// `speed_kmh`; None when the in-plane revolution has no estimate.
    pub(super) fn revolution(
        &mut self,
        est: &Estimator,
        abuf: &[f64],
        map: &AngleMap,
        n_out: usize,
        speed_kmh: f64,
    ) -> Option<Result<LateralEstimate>> {
        let (loads, frame) = est.solved()?;
        for i in 0..n_out {
            let theta = (i as f64 - (n_out / 2) as f64) * 2.0 * PI / n_out as f64;
            self.window[i] = match map.index(theta, abuf) {
                Some(x) if x >= 1.0 && x + 2.0 < self.buf.len() as f64 => cubic(&self.buf, x),
                _ => f64::NAN,
            };
        }
        Some(self.est.set_speed(speed_kmh).and_then(|()| {
            self.est
                .estimate_solved(loads, &frame, self.channel, &self.window[..n_out])
        }))
    }
}

/// The keys a revolution of a stream with a lateral channel adds to its serialised form, in
/// their order (the columns of Python's `Rows.to_arrow`): what [`Revolution::lateral`]
/// serialises to.
pub const REVOLUTION_LATERAL_KEYS: [&str; 7] = [
    "slip_angle_rad",
    "slip_angle_se_rad",
    "fy_n",
    "fy_se_n",
    "mz_nm",
    "lateral_rms",
    "lateral_error",
];

/// A revolution's lateral keys in its serialised form: `slip_angle_rad`,
/// `slip_angle_se_rad`, `fy_n`, `fy_se_n`, `mz_nm` and `lateral_rms` (in the lateral
/// channel's unit), or `lateral_error` (its message): [`REVOLUTION_LATERAL_KEYS`].
#[cfg(feature = "serde")]
#[derive(serde::Serialize)]
pub(super) struct LateralRepr {
    #[serde(skip_serializing_if = "Option::is_none")]
    slip_angle_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    slip_angle_se_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fy_n: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fy_se_n: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mz_nm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lateral_rms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lateral_error: Option<alloc::string::String>,
}

#[cfg(feature = "serde")]
impl LateralRepr {
    pub(super) fn of(r: &Result<LateralEstimate>) -> LateralRepr {
        use alloc::string::ToString;
        let e = r.as_ref().ok();
        LateralRepr {
            slip_angle_rad: e.and_then(|e| e.slip_angle_rad),
            slip_angle_se_rad: e.and_then(|e| e.slip_angle_se_rad),
            fy_n: e.map(|e| e.fy_n),
            fy_se_n: e.map(|e| e.fy_se_n),
            mz_nm: e.map(|e| e.mz_nm),
            lateral_rms: e.map(|e| e.rms),
            lateral_error: r.as_ref().err().map(ToString::to_string),
        }
    }
}
