//! #27 through the C ABI: `flexring_lateral` on the last solve gives what `simulate
//! --slip-angle-rad` gives (the core's `LateralContact::of_solved`), u and θ at the caller's
//! angles, and refuses a model not solved, a concentrated load and a bad slip angle.

use flexring::{LoadCase, Model, ModelConfig, Params, Preset};
use flexring_capi::*;
use std::ptr;

#[test]
fn the_lateral_brush_through_the_abi() {
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let mut m = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_model_new(&p, 0.0, 0, 0, &mut m) },
        FlexringStatus::Ok
    );
    let mut out = FlexringLateral::default();
    // Not solved yet.
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    let case = FlexringLoadCase {
        fz_n: 2500.0,
        slip: 0.01,
        load: 0,
        patch_half_angle_rad: 0.0,
    };
    assert_eq!(
        unsafe { flexring_solve(m, &case, ptr::null_mut()) },
        FlexringStatus::Ok
    );
    let phi = [-0.2, 0.0, 0.1];
    let (mut u, mut t) = ([0.0; 3], [0.0; 3]);
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                phi.as_ptr(),
                3,
                u.as_mut_ptr(),
                t.as_mut_ptr(),
                &mut out,
            )
        },
        FlexringStatus::Ok
    );
    // The core's, on the same case.
    let tire = Params::preset(Preset::Int1);
    let mut model = Model::new(&tire, ModelConfig::converged(&tire, 0.0)).unwrap();
    let s = model
        .solve(&LoadCase {
            fz_n: 2500.0,
            slip: 0.01,
            ..LoadCase::default()
        })
        .unwrap();
    let (mut brush, l) = flexring::lateral::LateralContact::of_solved(&model, &s, 0.03).unwrap();
    assert_eq!(out.fy_n, l.fy_n);
    assert_eq!(out.mz_nm, l.mz_nm);
    assert_eq!(
        out.cornering_stiffness_n_per_rad,
        l.cornering_stiffness_n_per_rad
    );
    assert!(out.fy_n < 0.0 && out.mz_nm > 0.0);
    let (mut u2, mut t2) = ([0.0; 3], [0.0; 3]);
    brush.respond(&phi, &mut u2, &mut t2).unwrap();
    assert_eq!(u, u2);
    assert_eq!(t, t2);
    // A bad slip angle, a null buffer.
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                2.0,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    assert_ne!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                3,
                u.as_mut_ptr(),
                t.as_mut_ptr(),
                &mut out,
            )
        },
        FlexringStatus::Ok
    );
    unsafe { flexring_model_free(m) };
}

#[test]
fn a_concentrated_load_has_no_lateral_brush() {
    let p = FlexringParams::from(Params::preset(Preset::Table2));
    let mut m = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_model_new(&p, 0.0, 30, 100, &mut m) },
        FlexringStatus::Ok
    );
    let case = FlexringLoadCase {
        fz_n: 3000.0,
        slip: 0.0,
        load: flexring::LoadModel::Concentrated.code(),
        patch_half_angle_rad: 0.0,
    };
    assert_eq!(
        unsafe { flexring_solve(m, &case, ptr::null_mut()) },
        FlexringStatus::Ok
    );
    let mut out = FlexringLateral::default();
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    unsafe { flexring_model_free(m) };
}

/// A record `signal --slip-angle-rad 0.02` would make (int1, 3000 N, 60 km/h, 10 kHz, five
/// revolutions): the in-plane channel (the pair's mean for a strain) and the lateral one.
fn lateral_record(
    kind: flexring::sensor::SensorKind,
    y_lat: f64,
    noise: f64,
) -> (Vec<f64>, Vec<f64>) {
    use flexring::sensor::record::{Degradation, make_lateral_signal};
    let p = Params::preset(Preset::Int1);
    let mut model = Model::new(&p, ModelConfig::converged(&p, 60.0)).unwrap();
    let sampling = flexring::sensor::Sampling {
        sample_rate_hz: 10_000.0,
        revolutions: 5.0,
        mount_angle_rad: -std::f64::consts::PI,
        gravity: false,
        sensor_offset_m: p.inner_liner_offset(),
    };
    let case = LoadCase {
        fz_n: 3000.0,
        ..LoadCase::default()
    };
    let degradation = Degradation {
        noise: Some(noise),
        seed: 4,
        quantize: None,
    };
    let (made, l) = make_lateral_signal(
        &mut model,
        kind,
        &sampling,
        &case,
        degradation,
        Some(0.02),
        y_lat,
    )
    .unwrap();
    (made.ch1, l.unwrap().channel.unwrap().1)
}

/// The revolutions of a C stream with a lateral channel, pushed in chunks of `chunk`.
fn c_stream(
    kind: i32,
    offset: f64,
    y: &[f64],
    lat: &[f64],
    chunk: usize,
) -> Vec<FlexringRevolution> {
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let mut s = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_stream_new(&p, kind, 10_000.0, 0.0, 0, 0, 0, 0.0, 0.0, &mut s) },
        FlexringStatus::Ok
    );
    assert_eq!(
        unsafe { flexring_stream_lateral(s, offset) },
        FlexringStatus::Ok
    );
    let mut revs = vec![];
    let mut out = [FlexringRevolution::default(); 8];
    let mut written = 0;
    for (a, b) in y.chunks(chunk).zip(lat.chunks(chunk)) {
        let status = unsafe {
            flexring_stream_push_lateral(
                s,
                a.as_ptr(),
                b.as_ptr(),
                ptr::null(),
                ptr::null(),
                a.len(),
                out.as_mut_ptr(),
                out.len(),
                &mut written,
            )
        };
        assert_eq!(status, FlexringStatus::Ok);
        revs.extend_from_slice(&out[..written]);
    }
    loop {
        assert_eq!(
            unsafe { flexring_stream_finish(s, out.as_mut_ptr(), out.len(), &mut written) },
            FlexringStatus::Ok
        );
        revs.extend_from_slice(&out[..written]);
        if written < out.len() {
            break;
        }
    }
    unsafe { flexring_stream_free(s) };
    revs
}

/// The C stream's lateral estimates are the core stream's (to the bit, in any chunks), within
/// 0.5 mrad and 2 % of the truth, for a gauge pair and an accelerometer.
#[test]
fn a_lateral_stream_through_the_abi_is_the_core_stream() {
    use flexring::inverse::lateral::LateralChannel;
    use flexring::sensor::SensorKind;
    let p = Params::preset(Preset::Int1);
    let fy = {
        let mut model = Model::new(&p, ModelConfig::converged(&p, 60.0)).unwrap();
        let s = model
            .solve(&LoadCase {
                fz_n: 3000.0,
                ..LoadCase::default()
            })
            .unwrap();
        flexring::lateral::LateralContact::of_solved(&model, &s, 0.02)
            .unwrap()
            .1
            .fy_n
    };
    for (kind, offset, noise) in [
        (SensorKind::Strain, 0.04, 5e-6),
        (SensorKind::Accelerometer, 0.0, 0.5),
    ] {
        let (y, lat) = lateral_record(kind, offset, noise);
        let whole = c_stream(kind.code(), offset, &y, &lat, y.len());
        assert!(whole.len() >= 3, "{kind:?}");
        assert_eq!(c_stream(kind.code(), offset, &y, &lat, 777), whole);
        // The core's stream on the pair's mean.
        let channel = LateralChannel::beside(kind, &p, (offset != 0.0).then_some(offset)).unwrap();
        let mut core = flexring::inverse::stream::StreamEstimator::new(
            &p,
            flexring::inverse::estimate::EstimatorConfig::new(kind),
            flexring::inverse::stream::StreamConfig::new(10_000.0),
        )
        .unwrap()
        .with_lateral(channel)
        .unwrap();
        let mut want = vec![];
        core.push_with_lateral(&y, &lat, None, None, &mut |r| want.push(r))
            .unwrap();
        core.finish(&mut |r| want.push(r));
        assert_eq!(want.len(), whole.len());
        for (w, g) in want.iter().zip(&whole) {
            let e = *w.lateral.as_ref().unwrap().as_ref().unwrap();
            assert_eq!(g.lateral.present, 1);
            assert_eq!(g.lateral.status, FlexringStatus::Ok);
            assert_eq!(
                (g.lateral.slip_angle_rad, g.lateral.fy_n, g.lateral.mz_nm),
                (e.slip_angle_rad.unwrap(), e.fy_n, e.mz_nm)
            );
            assert!(
                (e.slip_angle_rad.unwrap() - 0.02).abs() < 5e-4,
                "{kind:?} {e:?}"
            );
            assert!((e.fy_n - fy).abs() < 0.02 * fy.abs(), "{kind:?} {e:?}");
        }
    }
}

#[test]
fn a_lateral_stream_refuses_what_does_not_fit() {
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let new = |kind: i32| {
        let mut s = ptr::null_mut();
        assert_eq!(
            unsafe { flexring_stream_new(&p, kind, 10_000.0, 0.0, 0, 0, 0, 0.0, 0.0, &mut s) },
            FlexringStatus::Ok
        );
        s
    };
    let strain = new(0);
    // A pair needs its positive offset; a laser has no lateral channel; an accelerometer no
    // offset.
    for offset in [0.0, -0.04, f64::NAN, 1.0] {
        assert_eq!(
            unsafe { flexring_stream_lateral(strain, offset) },
            FlexringStatus::InvalidArgument,
            "{offset}"
        );
    }
    let laser = new(1);
    assert_eq!(
        unsafe { flexring_stream_lateral(laser, 0.0) },
        FlexringStatus::InvalidArgument
    );
    let accel = new(2);
    assert_eq!(
        unsafe { flexring_stream_lateral(accel, 0.04) },
        FlexringStatus::InvalidArgument
    );
    // Pushing lateral samples needs the channel.
    let y = [0.0; 4];
    let mut written = 0;
    assert_eq!(
        unsafe {
            flexring_stream_push_lateral(
                strain,
                y.as_ptr(),
                y.as_ptr(),
                ptr::null(),
                ptr::null(),
                4,
                ptr::null_mut(),
                0,
                &mut written,
            )
        },
        FlexringStatus::InvalidArgument
    );
    // After a push, too late; a null lateral pointer is refused.
    assert_eq!(
        unsafe { flexring_stream_lateral(strain, 0.04) },
        FlexringStatus::Ok
    );
    // Once; and the sensor's samples alone are refused (every lateral sample would be
    // missing).
    assert_eq!(
        unsafe { flexring_stream_lateral(strain, 0.05) },
        FlexringStatus::InvalidArgument
    );
    assert_eq!(
        unsafe { flexring_stream_push(strain, y.as_ptr(), 4, ptr::null_mut(), 0, &mut written) },
        FlexringStatus::InvalidArgument
    );
    assert_eq!(
        unsafe {
            flexring_stream_push_lateral(
                strain,
                y.as_ptr(),
                ptr::null(),
                ptr::null(),
                ptr::null(),
                4,
                ptr::null_mut(),
                0,
                &mut written,
            )
        },
        FlexringStatus::NullPointer
    );
    assert_eq!(
        unsafe {
            flexring_stream_push_lateral(
                strain,
                y.as_ptr(),
                y.as_ptr(),
                ptr::null(),
                ptr::null(),
                4,
                ptr::null_mut(),
                0,
                &mut written,
            )
        },
        FlexringStatus::Ok
    );
    assert_eq!(
        unsafe { flexring_stream_lateral(strain, 0.04) },
        FlexringStatus::InvalidArgument
    );
    for s in [strain, laser, accel] {
        unsafe { flexring_stream_free(s) };
    }
}

/// `flexring_stream_track` makes the stream again: a lateral channel given before stays.
#[test]
fn a_tracking_stream_keeps_its_lateral_channel() {
    let (y, lat) = lateral_record(flexring::sensor::SensorKind::Strain, 0.04, 5e-6);
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let mut s = ptr::null_mut();
    let blank = FlexringRevolution::default();
    let mut out = [blank; 16];
    let mut written = 0;
    unsafe {
        assert_eq!(
            flexring_stream_new(&p, 0, 10_000.0, 0.0, 0, 0, 0, 0.0, 0.0, &mut s),
            FlexringStatus::Ok
        );
        assert_eq!(flexring_stream_lateral(s, 0.04), FlexringStatus::Ok);
        assert_eq!(
            flexring_stream_track(s, c"k_w".as_ptr(), 0.0, ptr::null()),
            FlexringStatus::Ok
        );
        assert_eq!(
            flexring_stream_push_lateral(
                s,
                y.as_ptr(),
                lat.as_ptr(),
                ptr::null(),
                ptr::null(),
                y.len(),
                out.as_mut_ptr(),
                16,
                &mut written,
            ),
            FlexringStatus::Ok
        );
        flexring_stream_free(s);
    }
    assert!(written >= 3);
    for r in &out[..written] {
        assert_eq!(r.track.n, 1);
        assert_eq!(
            (r.lateral.present, r.lateral.status),
            (1, FlexringStatus::Ok)
        );
        assert!((r.lateral.slip_angle_rad - 0.02).abs() < 5e-4, "{r:?}");
    }
}
