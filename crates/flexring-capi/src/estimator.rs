//! The one-revolution estimator: the load, slip and force of one revolution of a signal.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::modes::resolve_modes;
use crate::params::FlexringParams;
use crate::sensor::sensor_kind;
use flexring::Params;
use std::ffi::{CStr, c_char};

/// A real-time estimator (see `flexring::inverse::estimate`).
pub struct FlexringEstimator {
    est: flexring::inverse::estimate::Estimator,
}

/// One revolution's estimate; standard errors are one sigma. The C layout of the core's
/// `Estimate`, field for field (the JSON keys), with the flags as bits.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringEstimate {
    /// Vertical load \[N\] and its standard error.
    pub fz_n: f64,
    /// Standard error of Fz \[N\].
    pub fz_se_n: f64,
    /// Slip ratio (SAE sign); NaN when the tire slides (the `sliding` flag): the slip is
    /// then not identifiable.
    pub slip: f64,
    /// Standard error of the slip; NaN when sliding.
    pub slip_se: f64,
    /// Longitudinal force \[N\], positive forward.
    pub fx_n: f64,
    /// Standard error of Fx \[N\].
    pub fx_se_n: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Standard error of the contact length \[m\].
    pub contact_length_se_m: f64,
    /// Rim lowering \[m\].
    pub rim_lowering_m: f64,
    /// Standard error of the rim lowering \[m\].
    pub rim_lowering_se_m: f64,
    /// RMS misfit, in the signal's unit.
    pub rms: f64,
    /// Sample noise estimated from the signal, in its unit.
    pub noise: f64,
    /// Angle between the signal's peak and the model's patch centre \[rad\].
    pub offset_rad: f64,
    /// Rolling speed used \[km/h\].
    pub speed_kmh: f64,
    /// Inflation pressure modelled \[Pa\].
    pub p0_pa: f64,
    /// Solver iterations.
    pub iterations: u32,
    /// Bit set of flags; `flexring_flag_name` gives each bit's name, the one that JSON files
    /// and Python list: 1 clipped, 2 no_patch, 4 misfit, 8 not_converged, 16 out_of_range,
    /// 32 sliding; in streams 64 speed_change, 128 glitch, 256 dropout, 512 standstill,
    /// 1024 parse_error.
    pub flags: u32,
    /// Why the solver stopped: `flexring_stop_reason_name` gives each code's name, the one
    /// that JSON files and Python write (`stop_reason`): 1 cost_change, 2 step_size,
    /// 3 gradient, 4 exact_fit, 5 no_descent, 6 iteration_limit; 0 when no solve ran (a
    /// revolution given up before its solve).
    pub stop_reason: i32,
}

impl FlexringEstimate {
    /// No estimate: every number NaN, no flags, no solve (what an error leaves in `out`).
    pub(crate) fn none() -> Self {
        FlexringEstimate {
            fz_n: f64::NAN,
            fz_se_n: f64::NAN,
            slip: f64::NAN,
            slip_se: f64::NAN,
            fx_n: f64::NAN,
            fx_se_n: f64::NAN,
            contact_length_m: f64::NAN,
            contact_length_se_m: f64::NAN,
            rim_lowering_m: f64::NAN,
            rim_lowering_se_m: f64::NAN,
            rms: f64::NAN,
            noise: f64::NAN,
            offset_rad: f64::NAN,
            speed_kmh: f64::NAN,
            p0_pa: f64::NAN,
            iterations: 0,
            flags: 0,
            stop_reason: 0,
        }
    }
}

pub(crate) fn c_estimate(r: &flexring::inverse::estimate::Estimate) -> FlexringEstimate {
    FlexringEstimate {
        fz_n: r.fz_n,
        fz_se_n: r.fz_se_n,
        slip: r.slip.unwrap_or(f64::NAN),
        slip_se: r.slip_se.unwrap_or(f64::NAN),
        fx_n: r.fx_n,
        fx_se_n: r.fx_se_n,
        contact_length_m: r.contact_length_m,
        contact_length_se_m: r.contact_length_se_m,
        rim_lowering_m: r.rim_lowering_m,
        rim_lowering_se_m: r.rim_lowering_se_m,
        rms: r.rms,
        noise: r.noise,
        offset_rad: r.offset_rad,
        speed_kmh: r.speed_kmh,
        p0_pa: r.p0_pa,
        iterations: r.iterations as u32,
        flags: r.flags,
        stop_reason: r.stop_reason.code(),
    }
}

/// Creates an estimator for `kind` (a `FlexringSensorKind` value) on a tire, comparing
/// `modes` harmonics, with a geometric patch table of `patch_modes` modes (as the model of
/// the signal; 0: the converged rule).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_new(
    params: *const FlexringParams,
    kind: i32,
    modes: u32,
    patch_modes: u32,
    out: *mut *mut FlexringEstimator,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on; no gravity, the tire's pressure only.
    unsafe { flexring_estimator_new_with(params, kind, modes, patch_modes, 0, 0.0, 0.0, out) }
}

/// `flexring_estimator_new` with the options of the CLI's `estimate`: `gravity` non-zero
/// for an accelerometer record with gravity, and `p0_min_pa` < `p0_max_pa` (both > 0) the
/// pressures `flexring_estimator_set_pressure` may set (0 and 0: the tire's only).
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_estimator_new_with(
    params: *const FlexringParams,
    kind: i32,
    modes: u32,
    patch_modes: u32,
    gravity: i32,
    p0_min_pa: f64,
    p0_max_pa: f64,
    out: *mut *mut FlexringEstimator,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        let kind = sensor_kind(kind)?;
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
        cfg.modes = modes as usize;
        cfg.patch_modes = resolve_modes(&p, patch_modes);
        cfg.gravity = gravity != 0;
        if p0_min_pa != 0.0 || p0_max_pa != 0.0 {
            cfg.p0_range_pa = Some([p0_min_pa, p0_max_pa]);
        }
        let est = flexring::inverse::estimate::Estimator::new(&p, 0.0, cfg).map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(FlexringEstimator { est })) };
        Ok(())
    })
}

/// Sets the inflation pressure \[Pa\] of the revolutions estimated next (within the range
/// given to `flexring_estimator_new_with`). Allocation-free.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_set_pressure(
    estimator: *mut FlexringEstimator,
    p0_pa: f64,
) -> FlexringStatus {
    guard(|| {
        non_null(estimator, "estimator")?;
        // SAFETY: checked non-null.
        unsafe { &mut (*estimator).est }
            .set_pressure(p0_pa)
            .map_err(invalid)
    })
}

/// Estimates one revolution of `n` samples at `sample_rate_hz`; `speed_kmh` ≤ 0 takes the
/// speed from the revolution's length (NaN is refused, as in Python). Warm-starts from the
/// previous call. Allocation-free. On an error `out` (when not NULL) is all NaN, never the
/// previous revolution's estimate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimate(
    estimator: *mut FlexringEstimator,
    signal: *const f64,
    n: usize,
    sample_rate_hz: f64,
    speed_kmh: f64,
    out: *mut FlexringEstimate,
) -> FlexringStatus {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: checked non-null.
        unsafe { *out = FlexringEstimate::none() };
        non_null(estimator, "estimator")?;
        non_null(signal, "signal")?;
        if speed_kmh.is_nan() {
            return Err(invalid(flexring::Error::InvalidInput {
                name: "speed_kmh",
                value: speed_kmh,
                reason: "must be a number (0 or less: not known)",
            }));
        }
        // SAFETY: checked non-null; the caller guarantees n samples.
        let (e, y) = unsafe { (&mut (*estimator).est, std::slice::from_raw_parts(signal, n)) };
        let speed = (speed_kmh > 0.0).then_some(speed_kmh);
        let r = e.estimate(y, sample_rate_hz, speed).map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = c_estimate(&r) };
        Ok(())
    })
}

/// The name of one estimator flag bit (`"clipped"`, `"no_patch"`, `"misfit"`,
/// `"not_converged"`, `"out_of_range"`, `"sliding"`, `"speed_change"`, `"glitch"`, `"dropout"`,
/// `"standstill"`, `"parse_error"`: the names of JSON files and Python), or NULL for a
/// value that is not a single known flag. The string is static.
#[unsafe(no_mangle)]
pub extern "C" fn flexring_flag_name(bit: u32) -> *const c_char {
    flexring::inverse::estimate::flags::c_name(bit).map_or(std::ptr::null(), CStr::as_ptr)
}

/// The name of a `stop_reason` code of `FlexringEstimate` (a static NUL-terminated string),
/// or NULL for 0 or an unknown code.
#[unsafe(no_mangle)]
pub extern "C" fn flexring_stop_reason_name(code: i32) -> *const c_char {
    flexring::inverse::lm::StopReason::c_name_of(code).map_or(std::ptr::null(), CStr::as_ptr)
}

/// Frees an estimator (NULL is ignored). Freeing it twice, or using it after, is undefined
/// behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_free(estimator: *mut FlexringEstimator) {
    if !estimator.is_null() {
        // SAFETY: made by Box::into_raw in flexring_estimator_new.
        drop(unsafe { Box::from_raw(estimator) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::message;
    use crate::model::*;
    use crate::sensor::*;
    use flexring::Preset;
    use std::ptr;

    #[test]
    fn the_estimator_takes_gravity_and_a_pressure_range() {
        let p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
        let mut e: *mut FlexringEstimator = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_estimator_new_with(&p, 0, 30, 30, 1, 0.0, 0.0, &mut e),
                FlexringStatus::InvalidArgument,
                "gravity on a strain gauge"
            );
            assert_eq!(
                flexring_estimator_new_with(&p, 0, 30, 30, 0, 0.8e5, 1.2e5, &mut e),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_estimator_set_pressure(e, 1.1e5),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_estimator_set_pressure(e, 2e5),
                FlexringStatus::InvalidArgument
            );
            assert_eq!(
                flexring_estimator_set_pressure(ptr::null_mut(), 1e5),
                FlexringStatus::NullPointer
            );
            flexring_estimator_free(e);
        }
    }

    #[test]
    fn errors_are_statuses_with_messages() {
        let mut m = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_model_new_preset(c"table9".as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("table9"));
            assert_eq!(
                flexring_model_new_preset(ptr::null(), 0.0, 30, 100, &mut m),
                FlexringStatus::NullPointer
            );
            let mut p = FlexringParams::from(Params::default());
            p.k_w = -1.0;
            assert_eq!(
                flexring_model_new(&p, 0.0, 30, 100, &mut m),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("k_w"), "{}", message());
            assert_eq!(
                flexring_model_new_preset(c"int1".as_ptr(), 36.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let bad = FlexringLoadCase {
                fz_n: -1.0,
                slip: 0.0,
                load: FlexringLoadModel::Distributed as i32,
                patch_half_angle_rad: 0.0,
            };
            assert_eq!(
                flexring_solve(m, &bad, ptr::null_mut()),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("fz_n"));
            // Sensor with a too small buffer.
            let p = FlexringParams::from(Preset::Int1.params());
            let mut sensor = ptr::null_mut();
            assert_eq!(
                flexring_sensor_new(
                    FlexringSensorKind::Strain as i32,
                    &p,
                    36.0,
                    30,
                    5000.0,
                    1.0,
                    -std::f64::consts::PI,
                    -0.001,
                    0,
                    &mut sensor
                ),
                FlexringStatus::Ok
            );
            let n = flexring_sensor_len(sensor);
            let mut buf = vec![0.0; n];
            let good = FlexringLoadCase {
                fz_n: 800.0,
                slip: 0.0,
                load: FlexringLoadModel::Unilateral as i32,
                patch_half_angle_rad: 0.0,
            };
            assert_eq!(
                flexring_sensor_sample(
                    sensor,
                    m,
                    &good,
                    buf.as_mut_ptr(),
                    ptr::null_mut(),
                    n - 1,
                    ptr::null_mut()
                ),
                FlexringStatus::BufferTooSmall
            );
            assert_eq!(
                flexring_sensor_sample(
                    sensor,
                    m,
                    &good,
                    buf.as_mut_ptr(),
                    ptr::null_mut(),
                    n,
                    ptr::null_mut()
                ),
                FlexringStatus::Ok
            );
            assert!(buf.iter().any(|x| *x > 0.0));
            // Estimate the load back from that revolution (30-mode signal, 30-mode table).
            let mut est = ptr::null_mut();
            assert_eq!(
                flexring_estimator_new(&p, FlexringSensorKind::Strain as i32, 30, 30, &mut est),
                FlexringStatus::Ok
            );
            let mut e = FlexringEstimate::default();
            let per_rev = (5000.0 * 2.0 * std::f64::consts::PI * p.radius / 10.0/* m/s: 36 km/h */)
                .round() as usize;
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), per_rev.min(n), 5000.0, 36.0, &mut e),
                FlexringStatus::Ok
            );
            assert!((e.fz_n - 800.0).abs() < 8.0, "{e:?}");
            // The solve's stop reason, as the core's code table has it.
            assert!((1..=6).contains(&e.stop_reason), "{e:?}");
            assert!(!flexring_stop_reason_name(e.stop_reason).is_null());
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), 3, 5000.0, 36.0, &mut e),
                FlexringStatus::InvalidArgument
            );
            // An error leaves no stale estimate; a NaN speed is refused.
            assert!(e.fz_n.is_nan() && e.stop_reason == 0, "{e:?}");
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), per_rev.min(n), 5000.0, 36.0, &mut e),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), per_rev.min(n), 5000.0, f64::NAN, &mut e),
                FlexringStatus::InvalidArgument
            );
            assert!(e.fz_n.is_nan(), "{e:?}");
            flexring_estimator_free(est);
            flexring_sensor_free(sensor);
            let mut none = ptr::null_mut();
            assert_eq!(
                flexring_sensor_new(7, &p, 36.0, 30, 5000.0, 1.0, 0.0, 0.0, 0, &mut none),
                FlexringStatus::InvalidArgument
            );
            flexring_model_free(m);
        }
    }

    #[test]
    fn load_model_is_checked_and_flags_have_the_json_names() {
        let mut m = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_model_new_preset(c"table2".as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let mut case = FlexringLoadCase {
                fz_n: 3000.0,
                slip: 0.0,
                load: 7,
                patch_half_angle_rad: 0.0,
            };
            let mut s = FlexringSummary::default();
            assert_eq!(
                flexring_solve(m, &case, &mut s),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("load 7"), "{}", message());
            case.load = FlexringLoadModel::Concentrated as i32;
            assert_eq!(flexring_solve(m, &case, &mut s), FlexringStatus::Ok);
            assert_eq!(s.load, FlexringLoadModel::Concentrated as i32);
            assert_eq!(s.patch_rule, FlexringPatchRule::Geometric as i32);
            assert_eq!((s.modes, s.load_steps, s.speed_kmh), (30, 1, 0.0));
            // A NaN offset or angle is refused, not evaluated to NaN.
            let (mut w, mut v, mut e) = (0.0, 0.0, 0.0);
            for (phi, y) in [(0.0, f64::NAN), (f64::NAN, -0.005)] {
                assert_eq!(
                    flexring_evaluate(m, &phi, 1, y, &mut w, &mut v, &mut e),
                    FlexringStatus::InvalidArgument
                );
            }
            flexring_model_free(m);
            for (bit, name) in flexring::inverse::estimate::flags::NAMES {
                assert_eq!(CStr::from_ptr(flexring_flag_name(bit)), name);
            }
            assert!(flexring_flag_name(3).is_null());
            assert!(flexring_flag_name(0).is_null());
        }
    }

    #[test]
    fn stop_reasons_have_the_names_of_the_core() {
        use flexring::inverse::lm::{STOP_REASONS, StopReason};
        for (i, (reason, name)) in STOP_REASONS.iter().enumerate() {
            assert_eq!(reason.code(), i as i32 + 1);
            // SAFETY: a static NUL-terminated string.
            assert_eq!(
                unsafe { CStr::from_ptr(flexring_stop_reason_name(reason.code())) },
                *name
            );
            assert_eq!(reason.name(), name.to_str().unwrap());
        }
        for code in [0, -1, 7, i32::MAX, i32::MIN] {
            assert!(flexring_stop_reason_name(code).is_null(), "{code}");
        }
        assert_eq!(StopReason::IterationLimit.name(), "iteration_limit");
    }
}
