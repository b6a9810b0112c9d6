//! The streaming estimator: push samples in chunks of any size, take the revolutions they
//! complete.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::estimator::{FlexringEstimate, c_estimate};
use crate::modes::resolve_modes;
use crate::params::FlexringParams;
use crate::sensor::sensor_kind;
use flexring::Params;

/// A streaming estimator (see `flexring::inverse::stream`): the one behind `flexring
/// estimate` and Python's `StreamEstimator`, with the same numbers on the same samples.
pub struct FlexringStream {
    pub(crate) stream: flexring::inverse::stream::StreamEstimator,
    /// Revolutions completed but not yet taken by the caller.
    pub(crate) queue: std::collections::VecDeque<FlexringRevolution>,
    /// What it was made with (`flexring_stream_track` makes it again, tracking).
    pub(crate) made: (
        Params,
        flexring::inverse::estimate::EstimatorConfig,
        flexring::inverse::stream::StreamConfig,
    ),
    /// The tracked keys' names, NUL-terminated (`flexring_stream_track_key`).
    pub(crate) track_keys: Vec<std::ffi::CString>,
    /// The lateral channel (`flexring_stream_lateral`), kept for a stream made again.
    pub(crate) lateral: Option<flexring::inverse::lateral::LateralChannel>,
}

/// One revolution of a stream.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexringRevolution {
    /// Its number: 1 for the first.
    pub rev: u64,
    /// Time of its patch passage from the stream's first sample \[s\].
    pub t_s: f64,
    /// Index of its first raw sample from the stream's first.
    pub first_sample: u64,
    /// Raw samples it spans.
    pub samples: u64,
    /// `FLEXRING_STATUS_OK` with an estimate, or why there is none (then `estimate` is all
    /// NaN but its `flags`, the revolution's faults such as `dropout` or `standstill`;
    /// `flexring_last_error_message` does not hold the reason: a later call may have
    /// replaced it).
    pub status: FlexringStatus,
    /// The estimate.
    pub estimate: FlexringEstimate,
    /// The tracked tire keys after it, when the stream tracks (`flexring_stream_track`).
    pub track: FlexringTrack,
    /// Its lateral estimate, when the stream has a lateral channel
    /// (`flexring_stream_lateral`).
    pub lateral: FlexringLateralEstimate,
}

impl Default for FlexringRevolution {
    /// A blank slot for a caller's output array: zeros, `FLEXRING_STATUS_OK`, no estimate.
    fn default() -> Self {
        FlexringRevolution {
            rev: 0,
            t_s: 0.0,
            first_sample: 0,
            samples: 0,
            status: FlexringStatus::Ok,
            estimate: FlexringEstimate::default(),
            track: FlexringTrack::default(),
            lateral: FlexringLateralEstimate::default(),
        }
    }
}

/// A revolution's lateral estimate (issue #27; ISO 8855 signs): `present` 1 when the stream
/// has a lateral channel and the revolution an in-plane estimate, then `status`
/// `FLEXRING_STATUS_OK` with the values, or why there is none (the values NaN); `present`
/// 0: all NaN.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexringLateralEstimate {
    /// 1 when there is a lateral result (an estimate or its error), else 0.
    pub present: i32,
    /// `FLEXRING_STATUS_OK` with an estimate, or why there is none.
    pub status: FlexringStatus,
    /// The slip angle \[rad\]; NaN with `status` OK when the patch slides whole (the
    /// slip angle is then not identified; Fy is the friction limit).
    pub slip_angle_rad: f64,
    /// Its standard error \[rad\] (NaN with it).
    pub slip_angle_se_rad: f64,
    /// The lateral force \[N\].
    pub fy_n: f64,
    /// Its standard error \[N\].
    pub fy_se_n: f64,
    /// The self-aligning moment \[N m\].
    pub mz_nm: f64,
    /// The fit's residual, in the lateral channel's unit.
    pub rms: f64,
}

impl Default for FlexringLateralEstimate {
    /// No lateral result: `present` 0, the values NaN.
    fn default() -> Self {
        Self::none()
    }
}

impl FlexringLateralEstimate {
    fn none() -> Self {
        FlexringLateralEstimate {
            present: 0,
            status: FlexringStatus::Ok,
            slip_angle_rad: f64::NAN,
            slip_angle_se_rad: f64::NAN,
            fy_n: f64::NAN,
            fy_se_n: f64::NAN,
            mz_nm: f64::NAN,
            rms: f64::NAN,
        }
    }

    fn of(r: &Option<flexring::Result<flexring::inverse::lateral::LateralEstimate>>) -> Self {
        match r {
            None => Self::none(),
            Some(Ok(e)) => FlexringLateralEstimate {
                present: 1,
                status: FlexringStatus::Ok,
                slip_angle_rad: e.slip_angle_rad.unwrap_or(f64::NAN),
                slip_angle_se_rad: e.slip_angle_se_rad.unwrap_or(f64::NAN),
                fy_n: e.fy_n,
                fy_se_n: e.fy_se_n,
                mz_nm: e.mz_nm,
                rms: e.rms,
            },
            Some(Err(e)) => FlexringLateralEstimate {
                present: 1,
                status: invalid(e.clone()).0,
                ..Self::none()
            },
        }
    }
}

/// The tracked tire keys after a revolution (self-calibration): `n` keys (0 when the stream
/// does not track; their names: `flexring_stream_track_key`), their values and standard
/// errors in the keys' units, and whether the revolutions in memory fix them all (0: the
/// revolution is flagged `track_unidentifiable` and the values hold).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringTrack {
    /// How many keys (the first `n` entries count).
    pub n: u32,
    /// Their values.
    pub values: [f64; 6],
    /// Their standard errors.
    pub std_errors: [f64; 6],
    /// 1 when the revolutions in memory fix every key, else 0.
    pub identifiable: i32,
}

pub(crate) fn c_revolution(r: flexring::inverse::stream::Revolution) -> FlexringRevolution {
    let (status, estimate) = match &r.estimate {
        Ok(e) => (FlexringStatus::Ok, c_estimate(e)),
        // No estimate: its faults still say why (a standstill row, a dropout).
        Err(e) => (
            invalid(e.clone()).0,
            FlexringEstimate {
                flags: r.faults,
                ..FlexringEstimate::none()
            },
        ),
    };
    let lateral = FlexringLateralEstimate::of(&r.lateral);
    FlexringRevolution {
        lateral,
        rev: r.rev as u64,
        t_s: r.t_s,
        first_sample: r.first_sample as u64,
        samples: r.samples as u64,
        status,
        estimate,
        track: r
            .track
            .map_or_else(FlexringTrack::default, |t| FlexringTrack {
                n: t.n as u32,
                values: core::array::from_fn(|k| t.values[k]),
                std_errors: core::array::from_fn(|k| t.std_errors[k]),
                identifiable: i32::from(t.identifiable),
            }),
    }
}

/// Creates a stream for `kind` (a `FlexringSensorKind` value) on a tire, at
/// `sample_rate_hz`: `speed_kmh` > 0 is the known constant speed, ≤ 0 takes each
/// revolution's own from its passages; `modes` harmonics compared (0: 30), a patch table
/// of `patch_modes` modes (0: the converged rule); `gravity` non-zero for an accelerometer
/// record with gravity; `p0_min_pa` < `p0_max_pa` (both > 0) the pressures that
/// `flexring_stream_push_with` may give (patch tables are made over them at set-up; 0 and 0:
/// the tire's pressure only). The lowest speed followed is 10 km/h, the largest acceleration
/// 15 m/s^2 (as the CLI's defaults). Free it with `flexring_stream_free`.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_stream_new(
    params: *const FlexringParams,
    kind: i32,
    sample_rate_hz: f64,
    speed_kmh: f64,
    modes: u32,
    patch_modes: u32,
    gravity: i32,
    p0_min_pa: f64,
    p0_max_pa: f64,
    out: *mut *mut FlexringStream,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        let kind = sensor_kind(kind)?;
        if speed_kmh.is_nan() {
            return Err((
                FlexringStatus::InvalidArgument,
                "invalid input `speed_kmh` = NaN: give a speed > 0, or <= 0 for each revolution's own".into(),
            ));
        }
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
        if modes > 0 {
            cfg.modes = modes as usize;
        }
        cfg.patch_modes = resolve_modes(&p, patch_modes);
        cfg.gravity = gravity != 0;
        if p0_min_pa != 0.0 || p0_max_pa != 0.0 {
            cfg.p0_range_pa = Some([p0_min_pa, p0_max_pa]);
        }
        let mut sc = flexring::inverse::stream::StreamConfig::new(sample_rate_hz);
        sc.speed_kmh = (speed_kmh > 0.0).then_some(speed_kmh);
        let stream =
            flexring::inverse::stream::StreamEstimator::new(&p, cfg, sc).map_err(invalid)?;
        let s = FlexringStream {
            stream,
            queue: std::collections::VecDeque::with_capacity(64),
            made: (p, cfg, sc),
            track_keys: vec![],
            lateral: None,
        };
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(s)) };
        Ok(())
    })
}

/// Moves up to `capacity` queued revolutions into `out`, their count into `*written`.
fn drain(
    s: &mut FlexringStream,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: &mut usize,
) {
    *written = 0;
    while *written < capacity {
        let Some(r) = s.queue.pop_front() else { break };
        // SAFETY: the caller guarantees `capacity` elements at `out` (checked non-null).
        unsafe { *out.add(*written) = r };
        *written += 1;
    }
}

/// Pushes `n` samples and writes the revolutions completed so far (up to `capacity`) into
/// `out`, their number into `*written`. Revolutions beyond `capacity` stay queued for the
/// next call (`n` may be 0 to take them): none is lost. `out` may be NULL when `capacity`
/// is 0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_push(
    stream: *mut FlexringStream,
    samples: *const f64,
    n: usize,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on; no pressure, no wheel angle.
    unsafe {
        flexring_stream_push_with(
            stream,
            samples,
            std::ptr::null(),
            std::ptr::null(),
            n,
            out,
            capacity,
            written,
        )
    }
}

/// `flexring_stream_push` with, optionally, the inflation pressure \[Pa\] and the wheel
/// angle \[rad\] at each of the `n` samples (each NULL when not known): each revolution is
/// then estimated at its passage's pressure (within the stream's `p0_min_pa..p0_max_pa`;
/// outside, that revolution gets an error status) and takes its angle from the wheel angle.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_stream_push_with(
    stream: *mut FlexringStream,
    samples: *const f64,
    p0_pa: *const f64,
    wheel_angle_rad: *const f64,
    n: usize,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on; no lateral samples.
    unsafe {
        push_chunk(
            stream,
            samples,
            None,
            p0_pa,
            wheel_angle_rad,
            n,
            (out, capacity, written),
        )
    }
}

/// The one body of `flexring_stream_push_with` (`lateral` None) and
/// `flexring_stream_push_lateral` (`lateral` the lateral samples): each refuses the other's
/// stream.
///
/// # Safety
/// As theirs: `n` values behind `samples` and every non-NULL pointer, `capacity` behind
/// `out`.
unsafe fn push_chunk(
    stream: *mut FlexringStream,
    samples: *const f64,
    lateral: Option<*const f64>,
    p0_pa: *const f64,
    wheel_angle_rad: *const f64,
    n: usize,
    (out, capacity, written): (*mut FlexringRevolution, usize, *mut usize),
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(written, "written")?;
        if n > 0 {
            non_null(samples, "samples")?;
            if let Some(l) = lateral {
                non_null(l, "lateral")?;
            }
        }
        if capacity > 0 {
            non_null(out, "out")?;
        }
        // SAFETY: checked non-null; the caller guarantees n values behind each non-NULL.
        let s = unsafe { &mut *stream };
        match (s.lateral.is_some(), lateral.is_some()) {
            (true, false) if n > 0 => {
                return Err((
                    FlexringStatus::InvalidArgument,
                    "the stream has a lateral channel: push its samples beside the sensor's \
                     with flexring_stream_push_lateral"
                        .into(),
                ));
            }
            (false, true) => {
                return Err((
                    FlexringStatus::InvalidArgument,
                    "the stream has no lateral channel: call flexring_stream_lateral first".into(),
                ));
            }
            _ => {}
        }
        let slice = |p: *const f64| {
            (!p.is_null() && n > 0).then(|| unsafe { std::slice::from_raw_parts(p, n) })
        };
        if n > 0 {
            let y = unsafe { std::slice::from_raw_parts(samples, n) };
            let queue = &mut s.queue;
            let mut take = |r| queue.push_back(c_revolution(r));
            match lateral {
                None => s
                    .stream
                    .push_with(y, slice(p0_pa), slice(wheel_angle_rad), &mut take),
                Some(l) => s.stream.push_with_lateral(
                    y,
                    // SAFETY: checked non-null; n values.
                    unsafe { std::slice::from_raw_parts(l, n) },
                    slice(p0_pa),
                    slice(wheel_angle_rad),
                    &mut take,
                ),
            }
            .map_err(invalid)?;
        }
        // SAFETY: checked non-null.
        drain(s, out, capacity, unsafe { &mut *written });
        Ok(())
    })
}

/// Gives the stream a lateral channel beside its sensor's (before any sample is pushed): a
/// strain stream's gauge pair at ±`sensor_offset_lat_m` \[m\] (> 0, on the belt; the
/// `strain_diff` column), an accelerometer stream's lateral axis `a_y` (`sensor_offset_lat_m`
/// 0). Push with `flexring_stream_push_lateral` (`flexring_stream_push` and `_push_with` are
/// then refused: the sensor's samples alone would leave the lateral ones missing); every
/// revolution then carries its `lateral`. Once per stream. As Python's `StreamEstimator(lateral=...)` and `flexring estimate` on a record
/// with a lateral column (the same numbers). Allocates.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_lateral(
    stream: *mut FlexringStream,
    sensor_offset_lat_m: f64,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        // SAFETY: checked non-null.
        let s = unsafe { &mut *stream };
        if s.stream.samples() > 0 {
            return Err((
                FlexringStatus::InvalidArgument,
                "flexring_stream_lateral: call it before the first push".into(),
            ));
        }
        if s.lateral.is_some() {
            return Err((
                FlexringStatus::InvalidArgument,
                "flexring_stream_lateral: the stream has its lateral channel already".into(),
            ));
        }
        let (p, cfg, _) = s.made;
        let offset = (sensor_offset_lat_m != 0.0).then_some(sensor_offset_lat_m);
        let channel = flexring::inverse::lateral::LateralChannel::beside(cfg.kind, &p, offset)
            .map_err(invalid)?;
        s.stream.set_lateral(channel).map_err(invalid)?;
        s.lateral = Some(channel);
        Ok(())
    })
}

/// `flexring_stream_push_with` on a stream with a lateral channel (`flexring_stream_lateral`),
/// with its `n` samples `lateral` (a non-finite one is missing: it costs its revolution's
/// lateral estimate only). Beside a gauge pair's difference, `samples` is the pair's mean,
/// the in-plane strain (as `flexring signal` writes `strain`). `p0_pa` and
/// `wheel_angle_rad` may be NULL.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_stream_push_lateral(
    stream: *mut FlexringStream,
    samples: *const f64,
    lateral: *const f64,
    p0_pa: *const f64,
    wheel_angle_rad: *const f64,
    n: usize,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on.
    unsafe {
        push_chunk(
            stream,
            samples,
            Some(lateral),
            p0_pa,
            wheel_angle_rad,
            n,
            (out, capacity, written),
        )
    }
}

/// Ends the stream (the revolutions its last samples complete) and writes the queued
/// revolutions as `flexring_stream_push` does; call it again while `*written ==
/// capacity` to take the rest.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_finish(
    stream: *mut FlexringStream,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(written, "written")?;
        if capacity > 0 {
            non_null(out, "out")?;
        }
        // SAFETY: checked non-null.
        let s = unsafe { &mut *stream };
        let queue = &mut s.queue;
        s.stream.finish(&mut |r| queue.push_back(c_revolution(r)));
        // SAFETY: checked non-null.
        drain(s, out, capacity, unsafe { &mut *written });
        Ok(())
    })
}

/// Frees a stream (NULL is ignored). Freeing it twice, or using it after, is undefined
/// behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_free(stream: *mut FlexringStream) {
    if !stream.is_null() {
        // SAFETY: made by Box::into_raw in flexring_stream_new.
        drop(unsafe { Box::from_raw(stream) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ptr;

    #[test]
    fn a_stream_refuses_bad_inputs_and_keeps_what_does_not_fit() {
        let mut p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
        let mut st: *mut FlexringStream = ptr::null_mut();
        unsafe {
            for (fs, v) in [(f64::NAN, 0.0), (0.0, 0.0), (10_000.0, f64::NAN)] {
                let s = flexring_stream_new(&p, 0, fs, v, 30, 0, 0, 0.0, 0.0, &mut st);
                assert_eq!(s, FlexringStatus::InvalidArgument, "{fs} {v}");
                assert!(st.is_null());
            }
            assert_eq!(
                flexring_stream_new(&p, 9, 10_000.0, 0.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::InvalidArgument
            );
            p.ei = -1.0;
            assert_eq!(
                flexring_stream_new(&p, 0, 10_000.0, 0.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::InvalidArgument
            );
            p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
            assert_eq!(
                flexring_stream_new(&p, 0, 10_000.0, 60.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::Ok
            );
            // A strain-like signal: a patch bump once per revolution (867 samples).
            let y: Vec<f64> = (0..867 * 8)
                .map(|j| {
                    let phi = (j % 867) as f64 / 867.0 * 2.0 * std::f64::consts::PI - 3.0;
                    2e-3 * (-phi * phi / 0.02).exp()
                })
                .collect();
            let mut written = 0usize;
            // Capacity 0: everything stays queued.
            assert_eq!(
                flexring_stream_push(st, y.as_ptr(), y.len(), ptr::null_mut(), 0, &mut written),
                FlexringStatus::Ok
            );
            assert_eq!(written, 0);
            let mut out = [FlexringRevolution::default(); 2];
            let mut got = vec![];
            loop {
                assert_eq!(
                    flexring_stream_finish(st, out.as_mut_ptr(), 2, &mut written),
                    FlexringStatus::Ok
                );
                got.extend_from_slice(&out[..written]);
                if written < 2 {
                    break;
                }
            }
            assert!(got.len() >= 5, "{}", got.len());
            for (k, r) in got.iter().enumerate() {
                assert_eq!(r.rev, k as u64 + 1);
            }
            assert_eq!(
                flexring_stream_push(st, ptr::null(), 3, ptr::null_mut(), 0, &mut written),
                FlexringStatus::NullPointer
            );
            flexring_stream_free(st);
            flexring_stream_free(ptr::null_mut());
        }
    }

    /// A revolution without an estimate keeps its faults in `estimate.flags` (a dropout
    /// here), as JSON and Python have them.
    #[test]
    fn a_revolution_without_an_estimate_says_why_in_its_flags() {
        let p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
        let mut st: *mut FlexringStream = ptr::null_mut();
        let mut y: Vec<f64> = (0..867 * 8)
            .map(|j| {
                let phi = (j % 867) as f64 / 867.0 * 2.0 * std::f64::consts::PI - 3.0;
                2e-3 * (-phi * phi / 0.02).exp()
            })
            .collect();
        for v in &mut y[867 * 4 + 300..867 * 4 + 400] {
            *v = f64::NAN;
        }
        let blank = FlexringRevolution::default();
        let mut out = [blank; 16];
        let mut written = 0usize;
        unsafe {
            assert_eq!(
                flexring_stream_new(&p, 0, 10_000.0, 60.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::Ok
            );
            flexring_stream_push(st, y.as_ptr(), y.len(), out.as_mut_ptr(), 16, &mut written);
            let mut n = written;
            flexring_stream_finish(st, out[n..].as_mut_ptr(), 16 - n, &mut written);
            n += written;
            flexring_stream_free(st);
            let bad: Vec<_> = out[..n]
                .iter()
                .filter(|r| r.status != FlexringStatus::Ok)
                .collect();
            assert!(!bad.is_empty(), "{:?}", &out[..n]);
            for r in bad {
                assert!(r.estimate.fz_n.is_nan());
                assert_ne!(
                    r.estimate.flags & flexring::inverse::estimate::flags::DROPOUT,
                    0
                );
            }
        }
    }
}
