//! The lateral estimator (#27 item 4) on lateral records the sensor model made: the slip
//! angle within 0.5 mrad and Fy within 2 % at 0.5 % noise, on every preset, for a gauge pair
//! and for the lateral accelerometer; its standard error is honest; bad input is an error.

use flexring::inverse::lateral::{LateralChannel, LateralEstimator};
use flexring::lateral::LateralContact;
use flexring::sensor::lateral::lateral_readings;
use flexring::{LoadCase, Model, ModelConfig, Preset};

#[global_allocator]
static ALLOC: flexring_testkit::Counting = flexring_testkit::Counting;

const KMH: f64 = 60.0;

fn record(
    preset: Preset,
    fz: f64,
    alpha: f64,
    channel: LateralChannel,
    noise_share: f64,
    seed: u64,
) -> (Model, flexring::Summary, Vec<f64>, Vec<f64>, f64) {
    let p = preset.params();
    let mut model = Model::new(&p, ModelConfig::converged(&p, KMH)).unwrap();
    let s = model
        .solve(&LoadCase {
            fz_n: fz,
            ..LoadCase::default()
        })
        .unwrap();
    let (mut brush, l) = LateralContact::of_solved(&model, &s, alpha).unwrap();
    let n = 1200;
    let phi: Vec<f64> = (0..n)
        .map(|j| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * j as f64 / n as f64)
        .collect();
    let (y, y_lat) = match channel {
        LateralChannel::StrainDiff { y_lat } => (p.inner_liner_offset(), y_lat),
        LateralChannel::AccelY { y } => (y, 0.0),
    };
    let r = lateral_readings(&mut brush, &p, KMH, y, y_lat, &phi).unwrap();
    let mut x = match channel {
        LateralChannel::StrainDiff { .. } => r.strain_diff,
        LateralChannel::AccelY { .. } => r.a_y_mps2,
    };
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if noise_share > 0.0 {
        flexring::sensor::add_noise(&mut x, noise_share * peak, seed).unwrap();
    }
    (model, s, phi, x, l.fy_n)
}

#[test]
fn lateral_records_are_estimated_back_on_every_preset() {
    let mut table = vec![];
    for preset in Preset::ALL {
        let p = preset.params();
        for channel in [
            LateralChannel::StrainDiff { y_lat: 0.04 },
            LateralChannel::AccelY {
                y: p.inner_liner_offset(),
            },
        ] {
            for (fz, alpha) in [
                (1500.0, 0.01),
                (3000.0, 0.02),
                (4500.0, 0.005),
                (3000.0, -0.015),
            ] {
                let (model, s, phi, x, fy) = record(preset, fz, alpha, channel, 0.005, 7);
                let in_contact = model.loads().points_in_contact();
                let mut e = LateralEstimator::new(&p, KMH, in_contact, 30).unwrap();
                let r = e
                    .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
                    .unwrap();
                let (a, se) = (r.slip_angle_rad.unwrap(), r.slip_angle_se_rad.unwrap());
                let (da, dfy) = (a - alpha, (r.fy_n - fy) / fy);
                table.push(format!(
                    "{preset:?} {channel:?} Fz {fz} alpha {alpha}: {:.6} (se {:.2e}) Fy {:.1} vs {fy:.1} ({:+.3} %), {} steps",
                    a,
                    se,
                    r.fy_n,
                    100.0 * dfy,
                    r.iterations
                ));
                assert!(da.abs() < 5e-4, "{}", table.last().unwrap());
                assert!(dfy.abs() < 0.02, "{}", table.last().unwrap());
                assert!(da.abs() < 6.0 * se + 1e-6, "{}", table.last().unwrap());
            }
        }
    }
    eprintln!("{}", table.join("\n"));
}

#[test]
fn a_clean_record_is_estimated_exactly() {
    let p = Preset::Table2.params();
    let channel = LateralChannel::StrainDiff { y_lat: 0.05 };
    let (model, s, phi, x, fy) = record(Preset::Table2, 3000.0, 0.03, channel, 0.0, 0);
    let n = model.loads().points_in_contact();
    let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
    let r = e
        .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
        .unwrap();
    assert!((r.slip_angle_rad.unwrap() - 0.03).abs() < 1e-7, "{r:?}");
    assert!((r.fy_n - fy).abs() < 1e-5 * fy.abs(), "{r:?}");
}

#[test]
fn bad_lateral_input_is_an_error() {
    let p = Preset::Table2.params();
    let channel = LateralChannel::StrainDiff { y_lat: 0.04 };
    let (model, s, phi, mut x, _) = record(Preset::Table2, 3000.0, 0.02, channel, 0.0, 0);
    let n = model.loads().points_in_contact();
    let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
    assert!(
        e.estimate(
            model.loads(),
            s.patch_lead_rad,
            s.slip,
            channel,
            &phi[..10],
            &x[..10]
        )
        .is_err()
    );
    assert!(
        e.estimate(
            model.loads(),
            s.patch_lead_rad,
            s.slip,
            LateralChannel::StrainDiff { y_lat: -1.0 },
            &phi,
            &x
        )
        .is_err()
    );
    // Half a revolution is refused.
    let half = phi.len() / 2;
    assert!(
        e.estimate(
            model.loads(),
            s.patch_lead_rad,
            s.slip,
            channel,
            &phi[..half],
            &x[..half]
        )
        .is_err()
    );
    // So is a revolution whose angles are not uniform (one sample 1e-3 rad off).
    let mut jittered = phi.clone();
    jittered[7] += 1e-3;
    let err = e
        .estimate(
            model.loads(),
            s.patch_lead_rad,
            s.slip,
            channel,
            &jittered,
            &x,
        )
        .unwrap_err();
    assert!(err.to_string().contains("phi_rad"), "{err}");
    x[5] = f64::NAN;
    assert!(
        e.estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
            .is_err()
    );
    assert!(LateralEstimator::new(&p, KMH, n, 0).is_err());
}

/// The estimator's revolution, and the brush's solve and response, allocate nothing once
/// planned (the counting allocator).
#[test]
fn a_lateral_estimate_allocates_nothing() {
    use flexring_testkit::allocations;
    let p = Preset::Table2.params();
    let channel = LateralChannel::StrainDiff { y_lat: 0.04 };
    let (model, s, phi, x, _) = record(Preset::Table2, 3000.0, 0.02, channel, 0.005, 3);
    let n = model.loads().points_in_contact();
    let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
    let (mut brush, _) = LateralContact::of_solved(&model, &s, 0.02).unwrap();
    let (mut u, mut t) = (vec![0.0; phi.len()], vec![0.0; phi.len()]);
    e.estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
        .unwrap();
    let count = allocations(|| {
        e.estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
            .unwrap();
        brush
            .solve(model.loads(), s.patch_lead_rad, s.slip, 0.03)
            .unwrap();
        brush.respond(&phi, &mut u, &mut t).unwrap();
    });
    assert_eq!(count, 0);
    // Re-planned in place for another pressure and speed (what the sensor FMU does), then
    // solved and read at one angle.
    let mut q = p;
    q.p0 *= 1.1;
    q.c_w = 2.0;
    let lateral = flexring::lateral::LateralParams::of(&q);
    let count = allocations(|| {
        brush.set_tire(&q, &lateral, KMH + 5.0).unwrap();
    });
    assert_eq!(count, 0, "set_tire");
    let count = allocations(|| {
        brush
            .solve(model.loads(), s.patch_lead_rad, s.slip, 0.03)
            .unwrap();
    });
    assert_eq!(count, 0, "solve after set_tire");
    let count = allocations(|| {
        flexring::sensor::lateral::lateral_reading_at(
            &mut brush, p.radius, 30.0, -0.005, 0.04, 0.1,
        )
        .unwrap();
    });
    assert_eq!(count, 0, "reading_at");
}

/// A brush re-planned in place (`set_tire`: another pressure, rolling damping and speed)
/// solves as a brush planned new for that tire, to the last bit.
#[test]
fn a_brush_re_planned_in_place_is_a_new_brush() {
    let p = Preset::Int1.params();
    let (model, s, phi, _, _) = record(
        Preset::Int1,
        3000.0,
        0.02,
        LateralChannel::AccelY { y: -0.001 },
        0.0,
        1,
    );
    let (mut brush, _) = LateralContact::of_solved(&model, &s, 0.02).unwrap();
    let mut q = p;
    q.p0 *= 1.2;
    q.c_w = 3.0;
    let lateral = flexring::lateral::LateralParams::of(&q);
    brush.set_tire(&q, &lateral, KMH + 10.0).unwrap();
    let n = model.loads().points_in_contact();
    let mut fresh = LateralContact::new(&q, &lateral, KMH + 10.0, n).unwrap();
    let a = brush
        .solve(model.loads(), s.patch_lead_rad, s.slip, 0.03)
        .unwrap();
    let b = fresh
        .solve(model.loads(), s.patch_lead_rad, s.slip, 0.03)
        .unwrap();
    assert_eq!(a, b);
    let (mut u1, mut t1) = (vec![0.0; phi.len()], vec![0.0; phi.len()]);
    let (mut u2, mut t2) = (vec![0.0; phi.len()], vec![0.0; phi.len()]);
    brush.respond(&phi, &mut u1, &mut t1).unwrap();
    fresh.respond(&phi, &mut u2, &mut t2).unwrap();
    assert_eq!((u1, t1), (u2, t2));
    // A bad tire leaves the brush as it was.
    let mut bad = lateral;
    bad.k_y = f64::NAN;
    assert!(brush.set_tire(&q, &bad, KMH).is_err());
    assert_eq!(
        brush
            .solve(model.loads(), s.patch_lead_rad, s.slip, 0.03)
            .unwrap(),
        b
    );
}

/// The estimator re-planned for another tire (`set_tire`: what a tracking stream does) and
/// at another speed of a damped tire (`set_speed`, in place) estimates as one made new for
/// them, to the last bit, allocating nothing.
#[test]
fn an_estimator_re_planned_in_place_is_a_new_estimator() {
    use flexring_testkit::allocations;
    let channel = LateralChannel::StrainDiff { y_lat: 0.04 };
    let (model, s, phi, x, _) = record(Preset::Int1, 3000.0, 0.02, channel, 0.005, 5);
    let n = model.loads().points_in_contact() + 8;
    let p = Preset::Int1.params();
    let mut q = p;
    q.p0 *= 0.9;
    q.c_w = 2.0;
    let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
    let count = allocations(|| {
        e.set_tire(&q).unwrap();
        e.set_speed(KMH + 6.0).unwrap();
    });
    assert_eq!(count, 0);
    let mut fresh = LateralEstimator::new(&q, KMH + 6.0, n, 30).unwrap();
    let a = e
        .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
        .unwrap();
    let b = fresh
        .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
        .unwrap();
    assert_eq!(a, b);
}

/// A patch that slides whole (α far past saturation): the stress no longer depends on the
/// slip angle, so the estimate says none (None, not a wrong one with a small error), and Fy
/// is the friction limit.
#[test]
fn a_patch_that_slides_whole_has_no_slip_angle() {
    let p = Preset::Table2.params();
    for (channel, alpha) in [
        (LateralChannel::StrainDiff { y_lat: 0.04 }, 0.5),
        (LateralChannel::StrainDiff { y_lat: 0.04 }, -0.3),
        (LateralChannel::AccelY { y: -0.005 }, 0.3),
    ] {
        let (model, s, phi, x, fy) = record(Preset::Table2, 3000.0, alpha, channel, 0.001, 2);
        let n = model.loads().points_in_contact();
        let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
        let r = e
            .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
            .unwrap();
        assert_eq!(r.slip_angle_rad, None, "{channel:?} {alpha}: {r:?}");
        assert_eq!(r.slip_angle_se_rad, None);
        assert!((r.fy_n - fy).abs() < 0.01 * fy.abs(), "{r:?} vs {fy}");
        assert!((fy.abs() - p.mu_d * 3000.0).abs() < 0.01 * p.mu_d * 3000.0);
    }
    // Most of the patch sliding but short of saturation (77 % of the points at 0.1 rad):
    // still identified, at 0.5 % noise.
    for channel in [
        LateralChannel::StrainDiff { y_lat: 0.04 },
        LateralChannel::AccelY { y: -0.005 },
    ] {
        let (model, s, phi, x, fy) = record(Preset::Table2, 3000.0, 0.1, channel, 0.005, 3);
        let n = model.loads().points_in_contact();
        let mut e = LateralEstimator::new(&p, KMH, n, 30).unwrap();
        let r = e
            .estimate(model.loads(), s.patch_lead_rad, s.slip, channel, &phi, &x)
            .unwrap();
        let a = r.slip_angle_rad.expect("identified short of saturation");
        assert!((a - 0.1).abs() < 5e-3, "{channel:?}: {r:?}");
        assert!((r.fy_n - fy).abs() < 0.01 * fy.abs(), "{r:?} vs {fy}");
    }
}
