//! The C ABI's hot calls do not allocate once their objects exist, as the header promises:
//! `flexring_solve`, `flexring_evaluate`, `flexring_sensor_sample` and `flexring_estimate`
//! (cold and warm), counted by a per-thread global allocator.

use flexring_capi::*;
use flexring_testkit::{Counting, allocations};
use std::ptr;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_calls_do_not_allocate() {
    unsafe {
        let mut p = FlexringParams::default();
        assert_eq!(
            flexring_params_preset(c"int1".as_ptr(), &mut p),
            FlexringStatus::Ok
        );
        let (mut model, mut sensor, mut est) = (ptr::null_mut(), ptr::null_mut(), ptr::null_mut());
        assert_eq!(
            flexring_model_new(&p, 60.0, 120, 100, &mut model),
            FlexringStatus::Ok
        );
        assert_eq!(
            flexring_sensor_new(
                FlexringSensorKind::Strain as i32,
                &p,
                60.0,
                120,
                10_000.0,
                1.0,
                -std::f64::consts::PI,
                -p.h / 2.0,
                0,
                &mut sensor
            ),
            FlexringStatus::Ok
        );
        assert_eq!(
            flexring_estimator_new(&p, FlexringSensorKind::Strain as i32, 30, 120, &mut est),
            FlexringStatus::Ok
        );
        let n = flexring_sensor_len(sensor);
        let mut signal = vec![0.0; n];
        let phi = [0.0, 0.1, 0.2];
        let (mut w, mut v, mut e) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        let case = FlexringLoadCase {
            fz_n: 1500.0,
            slip: -0.05,
            // The default: the unilateral contact (as the estimator's).
            load: FlexringLoadModel::Unilateral as i32,
            patch_half_angle_rad: 0.0,
        };
        let mut summary = FlexringSummary::default();
        let mut out = FlexringEstimate::default();
        let count = allocations(|| {
            assert_eq!(
                flexring_solve(model, &case, &mut summary),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_evaluate(
                    model,
                    phi.as_ptr(),
                    3,
                    -p.h / 2.0,
                    w.as_mut_ptr(),
                    v.as_mut_ptr(),
                    e.as_mut_ptr()
                ),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_sensor_sample(
                    sensor,
                    model,
                    &case,
                    signal.as_mut_ptr(),
                    ptr::null_mut(),
                    n,
                    &mut summary
                ),
                FlexringStatus::Ok
            );
            // Cold, then warm.
            for _ in 0..2 {
                assert_eq!(
                    flexring_estimate(est, signal.as_ptr(), n, 10_000.0, 60.0, &mut out),
                    FlexringStatus::Ok
                );
            }
        });
        assert_eq!(count, 0);
        assert!((out.fz_n - 1500.0).abs() < 15.0, "{out:?}");
        flexring_estimator_free(est);
        flexring_sensor_free(sensor);
        flexring_model_free(model);
    }
}

/// The stream's pushes, once warm (its buffers grown to a revolution; the queue, made with
/// room for 64 revolutions, drained by a caller with room for them) do not allocate.
#[test]
fn warm_stream_pushes_allocation_count() {
    unsafe {
        let mut p = FlexringParams::default();
        flexring_params_preset(c"int1".as_ptr(), &mut p);
        let (mut model, mut sensor, mut stream) =
            (ptr::null_mut(), ptr::null_mut(), ptr::null_mut());
        flexring_model_new(&p, 60.0, 120, 100, &mut model);
        flexring_sensor_new(
            FlexringSensorKind::Strain as i32,
            &p,
            60.0,
            120,
            10_000.0,
            1.0,
            -std::f64::consts::PI,
            -p.h / 2.0,
            0,
            &mut sensor,
        );
        let n = flexring_sensor_len(sensor);
        let mut rev = vec![0.0; n];
        let case = FlexringLoadCase {
            fz_n: 1500.0,
            slip: -0.05,
            load: FlexringLoadModel::Unilateral as i32,
            patch_half_angle_rad: 0.0,
        };
        let mut summary = FlexringSummary::default();
        flexring_sensor_sample(
            sensor,
            model,
            &case,
            rev.as_mut_ptr(),
            ptr::null_mut(),
            n,
            &mut summary,
        );
        assert_eq!(
            flexring_stream_new(
                &p,
                FlexringSensorKind::Strain as i32,
                10_000.0,
                0.0,
                30,
                120,
                0,
                0.0,
                0.0,
                &mut stream
            ),
            FlexringStatus::Ok
        );
        // SAFETY: all numbers, and status 0 is FLEXRING_STATUS_OK.
        let mut out = vec![std::mem::zeroed::<FlexringRevolution>(); 8];
        let (mut written, mut revolutions) = (0, 0);
        let mut push = |k: usize| {
            for _ in 0..k {
                let s = flexring_stream_push(
                    stream,
                    rev.as_ptr(),
                    n,
                    out.as_mut_ptr(),
                    out.len(),
                    &mut written,
                );
                assert_eq!(s, FlexringStatus::Ok);
                revolutions += written;
            }
        };
        push(6);
        let count = allocations(|| push(10));
        assert_eq!(count, 0, "a warm stream push allocated {count} times");
        assert!(revolutions >= 14, "{revolutions} revolutions");
        assert_eq!(out[0].status, FlexringStatus::Ok);
        assert!((out[0].estimate.fz_n - 1500.0).abs() < 15.0, "{:?}", out[0]);
        flexring_stream_free(stream);
        flexring_sensor_free(sensor);
        flexring_model_free(model);
    }
}
