//! The streaming estimator on signals at constant and varying speed, made here by evaluating
//! the model at the sensor's angle sample by sample (not by the stream's own resampling).

use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator};
use flexring::sensor::SensorKind;
use flexring::{Params, Preset};
use proptest::prelude::*;
use std::f64::consts::PI;

/// The record at varying speed, made by the model at each sample's own angle
/// ([`flexring::sensor::record::strain_record`]).
fn record(
    p: &Params,
    fz: f64,
    kmh: impl Fn(f64) -> f64,
    seconds: f64,
    fs: f64,
    noise: f64,
) -> Vec<f64> {
    flexring::sensor::record::strain_record(p, fz, kmh, seconds, fs, noise).unwrap()
}

/// The stream of these tests: the records ([`flexring::sensor::record::strain_record`]) are the
/// paper's model, and so is its estimator.
fn stream(p: &Params, fs: f64, speed_kmh: Option<f64>) -> StreamEstimator {
    let mut cfg = EstimatorConfig::new(SensorKind::Strain);
    cfg.patch_modes = 120;
    cfg.load = flexring::LoadModel::Distributed;
    let mut s = StreamConfig::new(fs);
    s.speed_kmh = speed_kmh;
    StreamEstimator::new(p, cfg, s).unwrap()
}

fn run(st: &mut StreamEstimator, y: &[f64], chunk: usize) -> Vec<Revolution> {
    let mut out = vec![];
    for c in y.chunks(chunk.max(1)) {
        st.push(c, &mut |r| out.push(r));
    }
    st.finish(&mut |r| out.push(r));
    out
}

fn fz_error(r: &Revolution, fz: f64) -> f64 {
    let e = r.estimate.as_ref().expect("an estimate");
    (e.fz_n - fz) / fz
}

#[test]
fn constant_speed_every_revolution_within_one_percent() {
    let p = Preset::Int1.params();
    let y = record(&p, 1500.0, |_| 60.0, 2.0, 10_000.0, 0.01);
    for speed in [None, Some(60.0)] {
        let revs = run(&mut stream(&p, 10_000.0, speed), &y, 1000);
        assert!(revs.len() >= 15, "{speed:?}: {} revolutions", revs.len());
        for r in &revs {
            let e = r.estimate.as_ref().unwrap();
            assert!(fz_error(r, 1500.0).abs() < 0.01, "{speed:?} {r:?}");
            assert_eq!(e.flags, 0, "{speed:?} {r:?}");
            assert!((e.speed_kmh - 60.0).abs() < 0.1, "{speed:?} {r:?}");
        }
    }
}

#[test]
fn speed_ramp_40_to_100_kmh_in_3_s_every_revolution_within_2_percent_none_flagged() {
    let p = Preset::Int1.params();
    let kmh = |t: f64| 40.0 + 20.0 * t.clamp(0.0, 3.0);
    let y = record(&p, 1500.0, kmh, 3.0, 10_000.0, 0.01);
    let revs = run(&mut stream(&p, 10_000.0, None), &y, 4096);
    assert!(revs.len() >= 30, "{} revolutions", revs.len());
    let mut worst = 0.0f64;
    for r in &revs {
        let e = r.estimate.as_ref().unwrap();
        let err = fz_error(r, 1500.0);
        worst = worst.max(err.abs());
        assert!(err.abs() < 0.02, "{r:?}");
        assert_eq!(e.flags, 0, "{r:?}");
        // The speed at the passage.
        assert!(
            (e.speed_kmh - kmh(r.t_s)).abs() < 0.01 * kmh(r.t_s),
            "{r:?}"
        );
    }
    eprintln!(
        "ramp: {} revolutions, worst Fz error {:.3} %",
        revs.len(),
        100.0 * worst
    );
}

#[test]
fn speed_step_60_to_80_kmh_straddling_revolution_flagged_or_within_3_percent() {
    let p = Preset::Int1.params();
    let kmh = |t: f64| if t < 1.0 { 60.0 } else { 80.0 };
    let y = record(&p, 1500.0, kmh, 2.0, 10_000.0, 0.01);
    let revs = run(&mut stream(&p, 10_000.0, None), &y, 4096);
    assert!(revs.len() >= 20, "{} revolutions", revs.len());
    let mut flagged = 0;
    for r in &revs {
        let ok = match &r.estimate {
            Ok(e) => {
                if e.flags & flags::SPEED_CHANGE != 0 {
                    flagged += 1;
                    true
                } else {
                    fz_error(r, 1500.0).abs() < 0.03
                }
            }
            Err(_) => false,
        };
        assert!(ok, "{r:?}");
    }
    assert!(flagged >= 1, "the step is flagged");
    let worst = revs
        .iter()
        .filter(|r| r.estimate.as_ref().is_ok_and(|e| e.flags == 0))
        .map(|r| fz_error(r, 1500.0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "step: {} revolutions, {flagged} flagged speed_change, worst unflagged Fz error {:.3} %",
        revs.len(),
        100.0 * worst
    );
}

#[test]
fn first_estimate_within_two_revolutions() {
    let p = Preset::Int1.params();
    let fs = 10_000.0;
    let y = record(&p, 1500.0, |_| 60.0, 1.0, fs, 0.01);
    let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(60.0) * fs;
    for speed in [None, Some(60.0)] {
        let mut st = stream(&p, fs, speed);
        let mut first = None;
        for (i, c) in y.chunks(64).enumerate() {
            st.push(c, &mut |r| {
                first.get_or_insert((i + 1) * 64);
                assert!(fz_error(&r, 1500.0).abs() < 0.02, "{r:?}");
            });
        }
        // Within two revolutions at a known speed; else once the passage after the first
        // revolution with a passage before it is in (the record starts 0.3 revolutions
        // before a passage: that one is a neighbour only, so 2.3 revolutions and the patch).
        let at = first.expect("an estimate") as f64;
        let most = 2.0;
        assert!(
            at <= most * per_rev,
            "{speed:?}: first after {at} samples ({:.2} revolutions)",
            at / per_rev
        );
        eprintln!(
            "{speed:?}: first estimate after {:.2} revolutions",
            at / per_rev
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

    /// The estimates do not depend on how the samples are chunked.
    #[test]
    fn estimates_do_not_depend_on_the_chunks(chunk in 1usize..5000) {
        let p = Preset::Int1.params();
        let kmh = |t: f64| 50.0 + 10.0 * t;
        let y = record(&p, 1200.0, kmh, 1.0, 5_000.0, 0.01);
        let a = run(&mut stream(&p, 5_000.0, None), &y, 5_000);
        let b = run(&mut stream(&p, 5_000.0, None), &y, chunk);
        prop_assert!(a.len() >= 5);
        prop_assert_eq!(a, b);
    }
}

/// A TPMS pressure per sample: a record at 1.0 bar then one at 1.3 bar (INT1's parameters
/// at 1.0 bar), estimated with the pressure at each sample: every revolution away from the
/// join within 2 %; without the pressure, those at 1.3 bar are far off.
#[test]
fn the_pressure_per_sample_reaches_each_revolution() {
    let p = Preset::Int1.params();
    let fs = 10_000.0;
    let mut high = p;
    high.p0 = 1.3e5;
    let mut y = record(&p, 1500.0, |_| 60.0, 1.0, fs, 0.01);
    let join = y.len();
    y.extend(record(&high, 1500.0, |_| 60.0, 1.0, fs, 0.01));
    let p0: Vec<f64> = (0..y.len())
        .map(|j| if j < join { 1.0e5 } else { 1.3e5 })
        .collect();
    let mut cfg = EstimatorConfig::new(SensorKind::Strain);
    cfg.patch_modes = 120;
    cfg.load = flexring::LoadModel::Distributed;
    cfg.p0_range_pa = Some([0.7e5, 1.5e5]);
    let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(60.0) * fs;
    let away = |r: &Revolution| {
        let (a, b) = (r.first_sample as f64, (r.first_sample + r.samples) as f64);
        b < join as f64 - per_rev || a > join as f64 + per_rev
    };
    for with in [true, false] {
        let mut st = StreamEstimator::new(&p, cfg, StreamConfig::new(fs)).unwrap();
        let mut revs = vec![];
        for (c, q) in y.chunks(1000).zip(p0.chunks(1000)) {
            if with {
                st.push_with_pressure(c, q, &mut |r| revs.push(r)).unwrap();
            } else {
                st.push(c, &mut |r| revs.push(r));
            }
        }
        let (mut low_n, mut high_n) = (0, 0);
        let mut worst = [0.0f64; 2];
        for r in revs.iter().filter(|r| away(r)) {
            let e = r.estimate.as_ref().unwrap();
            let err = fz_error(r, 1500.0).abs();
            let half = usize::from(r.first_sample >= join);
            worst[half] = worst[half].max(err);
            if (r.first_sample as f64) < join as f64 {
                low_n += 1;
                assert!(err < 0.02, "{with}: {r:?}");
            } else {
                high_n += 1;
                if with {
                    assert!(err < 0.02, "{r:?}");
                    assert_eq!(e.p0_pa, 1.3e5);
                    assert_eq!(e.flags, 0, "{r:?}");
                } else {
                    assert!(err > 0.05, "{r:?}");
                }
            }
        }
        assert!(low_n >= 7 && high_n >= 7, "{low_n} {high_n}");
        eprintln!(
            "pressure given: {with}: worst Fz error at 1.0 bar {:.2} %, at 1.3 bar {:.2} %",
            100.0 * worst[0],
            100.0 * worst[1]
        );
    }
    // Outside the range, and lengths that differ, are errors.
    let mut st = StreamEstimator::new(&p, cfg, StreamConfig::new(fs)).unwrap();
    assert!(
        st.push_with_pressure(&y[..10], &p0[..9], &mut |_| {})
            .is_err()
    );
    let mut errs = 0;
    let q = vec![2.0e5; y.len()];
    st.push_with_pressure(&y, &q, &mut |r| errs += r.estimate.is_err() as usize)
        .unwrap();
    assert!(errs >= 10);
}

/// With the wheel angle at each sample (an encoder), a revolution needs no neighbouring
/// passage: the ramp is estimated as well, and the first estimate is out within two
/// revolutions without the speed.
#[test]
fn a_wheel_angle_column_gives_each_revolution_its_angle() {
    let p = Preset::Int1.params();
    let fs = 10_000.0;
    let kmh = |t: f64| 40.0 + 20.0 * t.clamp(0.0, 3.0);
    let y = record(&p, 1500.0, kmh, 3.0, fs, 0.01);
    let angle = flexring::sensor::record::wheel_angle(p.radius, &kmh, 3.0, fs);
    let mut st = stream(&p, fs, None);
    let mut revs = vec![];
    let mut first = None;
    for (i, (c, a)) in y.chunks(64).zip(angle.chunks(64)).enumerate() {
        st.push_with(c, None, Some(a), &mut |r| {
            first.get_or_insert((i + 1) * 64);
            revs.push(r)
        })
        .unwrap();
    }
    st.finish(&mut |r| revs.push(r));
    assert!(revs.len() >= 30, "{}", revs.len());
    let mut worst = 0.0f64;
    for r in &revs {
        let e = r.estimate.as_ref().unwrap();
        worst = worst.max(fz_error(r, 1500.0).abs());
        assert!(fz_error(r, 1500.0).abs() < 0.02, "{r:?}");
        assert_eq!(e.flags, 0, "{r:?}");
        assert!(
            (e.speed_kmh - kmh(r.t_s)).abs() < 0.005 * kmh(r.t_s),
            "{r:?}"
        );
    }
    // The first revolution with a whole window (the record starts 0.3 revolutions before a
    // passage, so the second passage, at 1.3), out when its last sample is in.
    let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(40.0) * fs;
    let at = first.unwrap() as f64 / per_rev;
    assert!(at <= 2.0, "first after {at:.2} revolutions");
    eprintln!(
        "wheel angle: {} revolutions, worst Fz error {:.3} %, first after {at:.2} revolutions",
        revs.len(),
        100.0 * worst
    );
    // An angle that does not increase is not used: the revolutions take their angle from
    // the passages, and the stream counts them (#24 item 18: they were errors, or silently
    // estimated).
    let mut st = stream(&p, fs, None);
    let flat = vec![1.0; y.len()];
    let mut ok = 0;
    st.push_with(&y, None, Some(&flat), &mut |r| {
        ok += r.estimate.as_ref().is_ok_and(|e| e.flags == 0) as usize
    })
    .unwrap();
    assert!(
        ok >= 25 && st.angle_fallbacks() >= ok,
        "{ok} {}",
        st.angle_fallbacks()
    );
    assert!(
        st.push_with(&y[..5], None, Some(&flat[..4]), &mut |_| {})
            .is_err()
    );
}

/// Without the speed, at any start phase of the record: the first estimate is out within two
/// revolutions and the end of the passage that completes them (its half-width, the 32
/// samples that close it and a 64-sample block), unflagged and within 2 % of Fz, on a
/// 40 → 100 km/h ramp and at constant speed. The first revolution's angle map comes from two
/// passages and the ratio of their widths (a passage lasts the less the faster the wheel
/// turns). At the phases 0.8-0.95 the first revolution's feature baseline is far off (543 N
/// for 1500 N) and every start of the fit from it ended in a wrong minimum, flagged `misfit`;
/// the fit now also starts from loads over the table's range when the others misfit.
#[test]
fn first_estimate_at_any_start_phase() {
    let p = Preset::Int1.params();
    let fs = 10_000.0;
    let ramp = |t: f64| 40.0 + 20.0 * t.clamp(0.0, 3.0);
    let (mut worst_at, mut worst_err) = (0.0f64, 0.0f64);
    for (name, kmh) in [
        ("ramp", &ramp as &dyn Fn(f64) -> f64),
        ("constant", &|_| 60.0),
    ] {
        let y = record(&p, 1500.0, kmh, 1.2, fs, 0.01);
        for skip in [0.0, 0.1, 0.2, 0.35, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95] {
            let t0 = skip * 2.0 * PI * p.radius / flexring::kmh_to_mps(kmh(0.0));
            let k0 = (t0 * fs) as usize;
            let mut st = stream(&p, fs, None);
            let mut first = None;
            for (i, c) in y[k0..].chunks(64).enumerate() {
                st.push(c, &mut |r| {
                    first.get_or_insert(((i + 1) * 64, r));
                });
            }
            let (at, r) = first.expect("an estimate");
            let e = r.estimate.as_ref().unwrap();
            let err = fz_error(&r, 1500.0);
            assert!(err.abs() < 0.02, "{name} skip {skip}: {r:?}");
            assert_eq!(e.flags, 0, "{name} skip {skip}: {r:?}");
            // Revolutions of samples, at the speed of the slice's start.
            let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(kmh(t0)) * fs;
            let revs = at as f64 / per_rev;
            let tail = (32.0 + 64.0) / per_rev + 0.06;
            assert!(
                revs <= 2.0 + tail,
                "{name} skip {skip}: {revs:.2} revolutions ({r:?})"
            );
            worst_at = worst_at.max(revs);
            worst_err = worst_err.max(err.abs());
        }
    }
    eprintln!(
        "first estimate without the speed, 11 start phases, ramp and constant: at most \
         {worst_at:.2} revolutions, worst Fz error {:.3} %",
        100.0 * worst_err
    );
}

/// The wheel angle from a speed signal: the trapezoidal rule from 0 at the first known
/// speed; a sample without a speed gives no angle, and the next speed bridges its time.
#[test]
fn the_wheel_angle_integrates_the_speed() {
    use flexring::inverse::stream::WheelAngle;
    let mut a = WheelAngle::new(0.25);
    assert_eq!(a.advance(f64::NAN, 0.1), None);
    assert_eq!(a.advance(10.0, 0.1), Some(0.0));
    // A ramp 10 → 12 m/s over 0.1 s: the mean speed 11 m/s over R = 0.25 m.
    let th = a.advance(12.0, 0.1).unwrap();
    assert!((th - 11.0 * 0.1 / 0.25).abs() < 1e-12, "{th}");
    assert_eq!(a.advance(f64::NAN, 0.1), None);
    let th2 = a.advance(12.0, 0.1).unwrap();
    assert!((th2 - th - 12.0 * 0.2 / 0.25).abs() < 1e-12, "{th2}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// A wheel-angle column as lab data has it (#24, item 18): NaN cells (0.1 %), wrapped to
    /// ±π, or decreasing. Wrapped, it is unwrapped and gives the revolutions the clean
    /// column gives; with NaN cells or decreasing, the revolutions it cannot serve take
    /// their angle from the passages (counted), and every revolution is estimated within 2 %
    /// (a NaN cell made every revolution an error; a wrapped column gave none).
    #[test]
    fn a_faulty_wheel_angle_column_costs_no_revolution(seed in any::<u64>(), kind in 0usize..3) {
        let p = Preset::Int1.params();
        let fs = 10_000.0;
        let kmh = |_: f64| 60.0;
        let y = record(&p, 1500.0, kmh, 1.5, fs, 0.01);
        let clean = flexring::sensor::record::wheel_angle(p.radius, &kmh, 1.5, fs);
        let mut rng = flexring::sensor::SplitMix64::new(seed);
        let faulty: Vec<f64> = clean
            .iter()
            .map(|a| match kind {
                0 if rng.uniform() < 0.001 => f64::NAN,
                0 => *a,
                1 => (a + PI).rem_euclid(2.0 * PI) - PI,
                _ => -a,
            })
            .collect();
        let revs_of = |angle: &[f64]| {
            let mut st = stream(&p, fs, None);
            let mut revs = vec![];
            for (c, a) in y.chunks(500).zip(angle.chunks(500)) {
                st.push_with(c, None, Some(a), &mut |r| revs.push(r)).unwrap();
            }
            st.finish(&mut |r| revs.push(r));
            (revs, st.angle_fallbacks())
        };
        let (want, none) = revs_of(&clean);
        prop_assert_eq!(none, 0);
        let (got, fallbacks) = revs_of(&faulty);
        prop_assert!(got.len() >= want.len() - 1, "{} of {}", got.len(), want.len());
        for r in &got {
            let e = r.estimate.as_ref().unwrap();
            prop_assert!(fz_error(r, 1500.0).abs() < 0.02, "{:?}", r);
            prop_assert_eq!(e.flags, 0);
        }
        match kind {
            1 => {
                prop_assert_eq!(fallbacks, 0);
                for (a, b) in got.iter().zip(&want) {
                    prop_assert!((a.t_s - b.t_s).abs() < 1e-9);
                    let (ea, eb) = (a.estimate.as_ref().unwrap(), b.estimate.as_ref().unwrap());
                    prop_assert!((ea.fz_n - eb.fz_n).abs() < 1e-6 * eb.fz_n);
                }
            }
            2 => prop_assert!(fallbacks >= got.len() - 1),
            _ => {}
        }
    }
}

/// A revolution without an estimate is written with the keys of every row: `flags` (its
/// faults, as names) and `error`, not a key of its own (`faults`, #24 item 21).
#[cfg(feature = "serde")]
#[test]
fn a_revolution_without_an_estimate_has_flags_and_an_error() {
    let r = Revolution {
        rev: 3,
        t_s: 0.25,
        first_sample: 100,
        samples: 900,
        faults: flags::DROPOUT | flags::PARSE_ERROR,
        estimate: Err(flexring::Error::InvalidChoice {
            name: "signal",
            reason: "too short",
        }),
        track: None,
        lateral: None,
    };
    let v: serde_json::Value = serde_json::to_value(&r).unwrap();
    assert_eq!(
        v["flags"],
        serde_json::json!(["dropout", "parse_error"]),
        "{v}"
    );
    assert!(v["error"].as_str().unwrap().contains("too short"), "{v}");
    assert!(v.get("faults").is_none(), "{v}");
    let clean = Revolution { faults: 0, ..r };
    let v: serde_json::Value = serde_json::to_value(&clean).unwrap();
    assert_eq!(v["flags"], serde_json::json!([]), "{v}");
}
