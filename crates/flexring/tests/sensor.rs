//! Virtual sensors: signals against the response, the accelerometer identities, the
//! finite-difference check of the kinematics, noise, bad input, and features.

mod common;

use approx::assert_relative_eq;
use common::*;
use flexring::response::ModalResponse;
use flexring::sensor::{
    STANDARD_GRAVITY, Sampling, SensorKind, SensorPlan, add_noise, extract_features, quantize,
};
use flexring::{Error, LoadCase, LoadModel, Model, ModelConfig, Params, Preset};
use std::f64::consts::PI;

const KMH60: f64 = 60.0; // km/h
/// 60 km/h in m/s, for the tests' own kinematics.
const MPS60: f64 = 60.0 / 3.6;

fn setup(
    p: &Params,
    speed: f64,
    modes: usize,
    kind: SensorKind,
    s: &Sampling,
) -> (Model, SensorPlan) {
    let m = model(p, speed, modes, 100);
    let plan = SensorPlan::new(p, speed, modes, kind, s).unwrap();
    (m, plan)
}

fn record(m: &mut Model, plan: &mut SensorPlan, fz: f64) -> (Vec<f64>, Vec<f64>) {
    let mut a = vec![0.0; plan.len()];
    let mut b = vec![0.0; plan.len()];
    plan.signal(
        m,
        &LoadCase {
            fz_n: fz,
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
        &mut a,
        &mut b,
    )
    .unwrap();
    (a, b)
}

#[test]
fn one_revolution_of_strain_equals_the_simulated_strain_at_the_same_angles() {
    let p = Preset::Int1.params();
    let s = Sampling::new(&p, 10_000.0);
    let (mut m, mut plan) = setup(&p, 30.0, 30, SensorKind::Strain, &s);
    let (sig, _) = record(&mut m, &mut plan, 1000.0);
    let scale = max_abs(&sig);
    for j in (0..plan.len()).step_by(7) {
        let want = m.response().at(plan.angle(j), s.sensor_offset_m).strain;
        assert!(
            (sig[j] - want).abs() < 1e-10 * scale,
            "j = {j}: {} vs {want}",
            sig[j]
        );
    }
}

#[test]
fn laser_reads_the_radial_displacement() {
    let p = Preset::Int2.params();
    let s = Sampling::new(&p, 5_000.0);
    let (mut m, mut plan) = setup(&p, 40.0, 30, SensorKind::Laser, &s);
    let (sig, _) = record(&mut m, &mut plan, 3000.0);
    let scale = max_abs(&sig);
    for j in (0..plan.len()).step_by(5) {
        let want = m.response().at(plan.angle(j), 0.0).w;
        assert!((sig[j] - want).abs() < 1e-10 * scale);
    }
}

#[test]
fn period_and_time_base() {
    let p = table2();
    for (speed_kmh, fs) in [(60.0, 10_000.0), (20.0, 2_000.0), (100.0, 48_000.0)] {
        let v = speed_kmh / 3.6;
        let mut s = Sampling::new(&p, fs);
        let plan = SensorPlan::new(&p, speed_kmh, 30, SensorKind::Strain, &s).unwrap();
        let period = 2.0 * PI * p.radius / v;
        assert_relative_eq!(plan.period_s(), period, max_relative = 1e-12);
        assert_eq!(plan.len(), (fs * period).ceil() as usize);
        assert_relative_eq!(plan.time(1) - plan.time(0), 1.0 / fs, max_relative = 1e-12);
        // The sensor starts at the mount angle and advances by Ω/fs per sample.
        assert_relative_eq!(plan.angle(0), -PI);
        let step = flexring::sensor::wrap_angle(plan.angle(1) - plan.angle(0));
        assert_relative_eq!(step, v / p.radius / fs, max_relative = 1e-9);
        s.revolutions = 3.0;
        let three = SensorPlan::new(&p, speed_kmh, 30, SensorKind::Strain, &s).unwrap();
        assert_eq!(three.len(), (3.0 * fs * period).ceil() as usize);
    }
    // About 1130 samples per revolution at 10 kHz and 60 km/h on Table 2.
    let plan = SensorPlan::new(&p, KMH60, 30, SensorKind::Strain, &Sampling::new(&p, 1e4)).unwrap();
    assert_eq!(plan.len(), 1131);
}

#[test]
fn the_signal_repeats_every_revolution() {
    let p = table2();
    let mut s = Sampling::new(&p, 10_000.0);
    s.revolutions = 2.0;
    let (mut m, mut plan) = setup(&p, KMH60, 30, SensorKind::Accelerometer, &s);
    let (ar, _) = record(&mut m, &mut plan, 3000.0);
    // Sample j + N_rev lands Ω·frac later than j; compare with the response there.
    let per = plan.samples_per_revolution();
    let j = 100;
    let k = j + per.floor() as usize;
    let r = &mut SensorPlan::new(
        &p,
        KMH60,
        30,
        SensorKind::Accelerometer,
        &Sampling {
            mount_angle_rad: plan.angle(k),
            revolutions: 0.01,
            ..s
        },
    )
    .unwrap();
    let mut a = vec![0.0; r.len()];
    let mut b = vec![0.0; r.len()];
    r.sample(m.response(), &mut a, &mut b).unwrap();
    assert_relative_eq!(ar[k], a[0], max_relative = 1e-9);
    assert!(k < ar.len());
}

#[test]
fn unloaded_accelerometer_reads_the_centripetal_level() {
    let p = table2();
    let mut s = Sampling::new(&p, 10_000.0);
    let basis = flexring::modes::ModalBasis::new(&p, KMH60, 30).unwrap();
    let unloaded = ModalResponse::new(&basis, 100); // all modal coefficients zero
    for y in [-p.h / 2.0, 0.0, p.h / 2.0] {
        s.sensor_offset_m = y;
        let mut plan = SensorPlan::new(&p, KMH60, 30, SensorKind::Accelerometer, &s).unwrap();
        let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
        plan.sample(&unloaded, &mut ar, &mut at).unwrap();
        let om = MPS60 / p.radius;
        for j in 0..plan.len() {
            assert_relative_eq!(ar[j], om * om * (p.radius + y), max_relative = 1e-12);
            assert!(at[j].abs() < 1e-9, "tangential {}", at[j]);
        }
    }
}

#[test]
fn loaded_accelerometer_reads_close_to_the_centripetal_level_far_from_the_patch() {
    // (preset, load, the most the patch-centre reading may keep of the free level): the belt
    // flattens in the patch and the radial reading drops (measured: to 40 % of the free level
    // on Table 2 at 3000 N, 56 % on INT1 at 1000 N; the prescribed parabolic pressure does not
    // flatten the belt completely).
    for (preset, fz, keep) in [(Preset::Table2, 3000.0, 0.5), (Preset::Int1, 1000.0, 0.6)] {
        let p = preset.params();
        let s = Sampling::new(&p, 10_000.0);
        let (mut m, mut plan) = setup(&p, KMH60, 120, SensorKind::Accelerometer, &s);
        let (ar, at) = record(&mut m, &mut plan, fz);
        let om = MPS60 / p.radius;
        let level = om * om * (p.radius + s.sensor_offset_m);
        let mut in_patch = f64::INFINITY;
        for j in 0..plan.len() {
            let phi = plan.angle(j);
            if phi.abs() > 2.5 {
                assert!(
                    (ar[j] - level).abs() < 0.05 * level,
                    "a_r {} at {phi}",
                    ar[j]
                );
                assert!(at[j].abs() < 0.05 * level, "a_t {} at {phi}", at[j]);
            }
            if phi.abs() < 0.02 {
                in_patch = in_patch.min(ar[j]);
            }
        }
        assert!(
            in_patch < keep * level,
            "{preset:?}: a_r in the patch {in_patch} vs {level}"
        );
    }
}

/// The exact trajectory of the sensor point, `P_y = (R + y + w) e_r + (v + yβ) e_φ`, in x/z.
fn trajectory(r: &ModalResponse, radius: f64, y: f64, phi: f64) -> (f64, f64, f64) {
    let d = r.derivatives_at(phi);
    let beta = (d.v - d.dw) / radius;
    let (s, c) = phi.sin_cos();
    let (er, ep) = ((-s, -c), (-c, s));
    let (rr, t) = (radius + y + d.w, d.v + y * beta);
    (rr * er.0 + t * ep.0, rr * er.1 + t * ep.1, beta)
}

/// The largest differences, radial and tangential, between the accelerometer readings and a
/// finite-difference second derivative of the exact sensor trajectory projected on the turned
/// sensor axes, and the range of each reading.
fn fd_check(preset: Preset, speed: f64, gravity: bool) -> [(f64, f64); 2] {
    let p = preset.params();
    let mut s = Sampling::new(&p, 20_000.0);
    s.gravity = gravity;
    let (mut m, mut plan) = setup(&p, speed, 60, SensorKind::Accelerometer, &s);
    let case = LoadCase {
        fz_n: 3000.0,
        slip: -0.05,
        load: LoadModel::Distributed,
        ..LoadCase::default()
    };
    let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    plan.signal(&mut m, &case, &mut ar, &mut at).unwrap();
    let om = flexring::kmh_to_mps(speed) / p.radius;
    let y = s.sensor_offset_m;
    // A step of 1/4000 rad of rotation: truncation ~ (n Ω h)²/12 ≈ 2·10⁻⁵ at n = 60.
    let h = 2.5e-4 / om;
    let g = if gravity { STANDARD_GRAVITY } else { 0.0 };
    let mut worst = [0.0f64; 2];
    let mut range = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    for j in (0..plan.len()).step_by(3) {
        let t = plan.time(j);
        let pos = |tt: f64| trajectory(m.response(), p.radius, y, -PI + om * tt);
        let (xm, zm, _) = pos(t - h);
        let (x0, z0, beta) = pos(t);
        let (xp, zp, _) = pos(t + h);
        let (ax, az) = (
            (xp - 2.0 * x0 + xm) / (h * h),
            (zp - 2.0 * z0 + zm) / (h * h),
        );
        // Specific force f = a − g with g = (0, −g).
        let (fx, fz_) = (ax, az + g);
        let phi = -PI + om * t;
        let (sn, cs) = phi.sin_cos();
        let (er, ep) = ((-sn, -cs), (-cs, sn));
        let (cb, sb) = (beta.cos(), beta.sin());
        let n = (cb * er.0 + sb * ep.0, cb * er.1 + sb * ep.1);
        let tt = (-sb * er.0 + cb * ep.0, -sb * er.1 + cb * ep.1);
        let fd = [-(fx * n.0 + fz_ * n.1), fx * tt.0 + fz_ * tt.1];
        for (c, (read, want)) in [(ar[j], fd[0]), (at[j], fd[1])].into_iter().enumerate() {
            worst[c] = worst[c].max((read - want).abs());
            range[c] = (range[c].0.min(want), range[c].1.max(want));
        }
    }
    [
        (worst[0], range[0].1 - range[0].0),
        (worst[1], range[1].1 - range[1].0),
    ]
}

/// The accelerometer's readings are those of the exact kinematics of its point: each channel
/// within 1 % of its own range of a finite-difference second derivative of the trajectory
/// `P_y = (R + y + w) e_r + (v + yβ) e_φ`, projected on the axes turned by β, on every preset
/// at 60 and 120 km/h, braking, with and without gravity.
#[test]
fn accelerometer_matches_a_finite_difference_of_the_trajectory() {
    for preset in Preset::ALL {
        for speed in [60.0, 120.0] {
            for gravity in [false, true] {
                let [(er, rr), (et, rt)] = fd_check(preset, speed, gravity);
                assert!(
                    er < 0.01 * rr,
                    "{preset:?} {speed} km/h: a_r off by {er} of {rr}"
                );
                assert!(
                    et < 0.01 * rt,
                    "{preset:?} {speed} km/h: a_t off by {et} of {rt}"
                );
            }
        }
    }
}

/// The first-order tangential reading misses a term of its own size: the product of the
/// section rotation β with the first-order part of a·e_r (a_t's first-order part carries the
/// factor y/R). The exact reading differs from the first-order one by much more than 1 % of
/// its range, while a_r's first order is good to 1 %.
#[test]
fn the_first_order_tangential_reading_is_not_enough() {
    use flexring::sensor::Placement;
    let p = Preset::Int1.params();
    let s = Sampling::new(&p, 10_000.0);
    let (mut m, mut plan) = setup(&p, 60.0, 60, SensorKind::Accelerometer, &s);
    let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    plan.signal(
        &mut m,
        &LoadCase {
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
        &mut ar,
        &mut at,
    )
    .unwrap();
    let at_place = Placement {
        radius_m: p.radius,
        sensor_offset_m: s.sensor_offset_m,
        omega_rad_per_s: flexring::kmh_to_mps(60.0) / p.radius,
    };
    let phi: Vec<f64> = (0..plan.len())
        .map(|j| -PI + plan.omega() / 10_000.0 * j as f64)
        .collect();
    let kind = SensorKind::Accelerometer;
    let linear = |c: usize| {
        let mut out = vec![0.0; phi.len()];
        m.response()
            .evaluate_series(
                &phi,
                |n| kind.weights(c, n, &at_place),
                kind.constant(c, &at_place),
                &mut out,
            )
            .unwrap();
        out
    };
    let range = |x: &[f64]| {
        x.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b))
            - x.iter().fold(f64::INFINITY, |a, b| a.min(*b))
    };
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    let (lr, lt) = (linear(0), linear(1));
    assert!(
        diff(&ar, &lr) < 0.01 * range(&ar),
        "a_r: {} of {}",
        diff(&ar, &lr),
        range(&ar)
    );
    assert!(
        diff(&at, &lt) > 0.3 * range(&at),
        "a_t: {} of {}",
        diff(&at, &lt),
        range(&at)
    );
}

#[test]
fn noise_is_reproducible_and_has_the_requested_statistics() {
    let mut a = vec![0.0; 200_000];
    let mut b = a.clone();
    add_noise(&mut a, 0.5, 42).unwrap();
    add_noise(&mut b, 0.5, 42).unwrap();
    assert_eq!(a, b);
    let mut c = vec![0.0; 200_000];
    add_noise(&mut c, 0.5, 43).unwrap();
    assert_ne!(a, c);
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let std = (a.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / a.len() as f64).sqrt();
    assert!(mean.abs() < 0.01, "mean {mean}");
    assert_relative_eq!(std, 0.5, max_relative = 0.01);
    let mut q = vec![0.12, -0.37, 1.04];
    quantize(&mut q, 0.25).unwrap();
    assert_eq!(q, vec![0.0, -0.25, 1.0]);
    assert!(add_noise(&mut q, -1.0, 1).is_err());
    assert!(quantize(&mut q, 0.0).is_err());
}

#[test]
fn bad_sampling_input_is_rejected() {
    let p = table2();
    let s = Sampling::new(&p, 10_000.0);
    let err =
        |speed, s: Sampling| SensorPlan::new(&p, speed, 30, SensorKind::Strain, &s).unwrap_err();
    assert!(matches!(
        err(
            KMH60,
            Sampling {
                sample_rate_hz: 0.0,
                ..s
            }
        ),
        Error::InvalidInput {
            name: "sample_rate_hz",
            ..
        }
    ));
    assert!(matches!(
        err(
            KMH60,
            Sampling {
                sample_rate_hz: -5.0,
                ..s
            }
        ),
        Error::InvalidInput {
            name: "sample_rate_hz",
            ..
        }
    ));
    assert!(matches!(
        err(0.0, s),
        Error::InvalidInput {
            name: "speed_kmh",
            ..
        }
    ));
    assert!(matches!(
        err(
            KMH60,
            Sampling {
                revolutions: 0.0,
                ..s
            }
        ),
        Error::InvalidInput {
            name: "revolutions",
            ..
        }
    ));
    assert!(matches!(
        err(
            KMH60,
            Sampling {
                sensor_offset_m: 1.0,
                ..s
            }
        ),
        Error::InvalidInput {
            name: "sensor_offset_m",
            ..
        }
    ));
    // Aliasing: 300 Hz at 60 km/h puts about 2 samples across the 3000 N patch.
    let (mut m, mut plan) = setup(
        &p,
        KMH60,
        30,
        SensorKind::Strain,
        &Sampling {
            sample_rate_hz: 300.0,
            ..s
        },
    );
    let mut a = vec![0.0; plan.len()];
    let e = plan
        .signal(
            &mut m,
            &LoadCase {
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
            &mut a,
            &mut [],
        )
        .unwrap_err();
    match e {
        Error::Aliasing {
            minimum_hz,
            samples_per_patch,
            ..
        } => {
            let om = MPS60 / p.radius;
            assert_relative_eq!(minimum_hz, 8.0 * om / (2.0 * 0.31726), max_relative = 1e-3);
            assert!(samples_per_patch < 8.0);
            assert!(e.to_string().contains("use at least"), "{e}");
        }
        other => panic!("{other}"),
    }
    // A plan for another speed or mode count is refused.
    let mut other = SensorPlan::new(&p, 2.0 * KMH60, 30, SensorKind::Strain, &s).unwrap();
    let mut b = vec![0.0; other.len()];
    assert!(
        other
            .signal(
                &mut m,
                &LoadCase {
                    load: LoadModel::Distributed,
                    ..LoadCase::default()
                },
                &mut b,
                &mut []
            )
            .is_err()
    );
    let mut short = vec![0.0; 3];
    let mut plan = SensorPlan::new(&p, KMH60, 30, SensorKind::Strain, &s).unwrap();
    assert!(matches!(
        plan.signal(
            &mut m,
            &LoadCase {
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
            &mut short,
            &mut []
        ),
        Err(Error::BufferLength { .. })
    ));
}

fn contact_length_error(preset: Preset, kind: SensorKind, fz: f64) -> f64 {
    let p = preset.params();
    let s = Sampling::new(&p, 10_000.0);
    let (mut m, mut plan) = setup(&p, KMH60, 200, kind, &s);
    let mut a = vec![0.0; plan.len()];
    let mut b = vec![0.0; plan.len()];
    let summary = plan
        .signal(
            &mut m,
            &LoadCase {
                fz_n: fz,
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
            &mut a,
            &mut b,
        )
        .unwrap();
    let t: Vec<f64> = (0..plan.len()).map(|j| plan.time(j)).collect();
    let f = extract_features(kind, &t, &a, plan.omega(), p.radius, plan.angle(0)).unwrap();
    assert!(f.entry_angle_rad < 0.0 && f.exit_angle_rad > 0.0, "{f:?}");
    assert!(f.entry_t_s < f.exit_t_s);
    (f.contact_length_m - summary.contact_length_m) / summary.contact_length_m
}

#[test]
fn strain_features_find_the_patch_within_5_percent() {
    for preset in Preset::ALL {
        for fz in [500.0, 1000.0, 2000.0, 3000.0, 5000.0] {
            let e = contact_length_error(preset, SensorKind::Strain, fz);
            assert!(
                e.abs() < 0.05,
                "{preset:?} {fz} N: contact length off by {:.1} %",
                e * 100.0
            );
        }
    }
}

#[test]
fn accelerometer_features_find_the_patch_within_5_percent() {
    for preset in Preset::ALL {
        for fz in [500.0, 1000.0, 3000.0, 5000.0] {
            let e = contact_length_error(preset, SensorKind::Accelerometer, fz);
            assert!(
                e.abs() < 0.05,
                "{preset:?} {fz} N: contact length off by {:.1} %",
                e * 100.0
            );
        }
    }
}

#[test]
fn strain_features_report_the_peaks() {
    let p = Preset::Int1.params();
    let s = Sampling::new(&p, 10_000.0);
    let (mut m, mut plan) = setup(&p, KMH60, 30, SensorKind::Strain, &s);
    let (a, _) = record(&mut m, &mut plan, 1000.0);
    let t: Vec<f64> = (0..plan.len()).map(|j| plan.time(j)).collect();
    let f = extract_features(
        SensorKind::Strain,
        &t,
        &a,
        plan.omega(),
        p.radius,
        plan.angle(0),
    )
    .unwrap();
    let (c1, c2) = (
        f.compressive_peak_entry.unwrap(),
        f.compressive_peak_exit.unwrap(),
    );
    assert!(f.peak_strain.unwrap() > 0.0 && c1 < 0.0 && c2 < 0.0);
    assert_relative_eq!(
        f.peak_strain.unwrap(),
        m.response().at(0.0, s.sensor_offset_m).strain,
        max_relative = 1e-3
    );
    // Bad input.
    assert!(extract_features(SensorKind::Strain, &t[..10], &a[..10], 1.0, 0.3, 0.0).is_err());
    let mut bad = a.clone();
    bad[5] = f64::NAN;
    assert!(extract_features(SensorKind::Strain, &t, &bad, 1.0, 0.3, 0.0).is_err());
    assert!(extract_features(SensorKind::Strain, &t, &vec![0.0; t.len()], 1.0, 0.3, 0.0).is_err());
}

#[test]
fn modes_and_config_of_the_plan_are_checked() {
    let p = table2();
    let m = Model::new(
        &p,
        ModelConfig {
            speed_kmh: KMH60,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    let mut plan =
        SensorPlan::new(&p, KMH60, 40, SensorKind::Strain, &Sampling::new(&p, 1e4)).unwrap();
    let mut a = vec![0.0; plan.len()];
    assert!(matches!(
        plan.sample(m.response(), &mut a, &mut []),
        Err(Error::BufferLength { .. })
    ));
}
