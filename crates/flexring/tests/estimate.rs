//! Real-time estimation on signals like `flexring signal`'s (120 modes, 10 kHz, 1 % noise).

use flexring::inverse::estimate::{Estimator, EstimatorConfig, flags};
use flexring::inverse::lm::StopReason;
use flexring::sensor::{Sampling, SensorKind, SensorPlan, add_noise};
use flexring::{LoadCase, Model, ModelConfig, Params, Preset};

/// These cases are the paper's model (the parabola): the signals and the estimator both.
const LOAD: flexring::LoadModel = flexring::LoadModel::Distributed;

/// The estimator's configuration for `kind` on the paper's model.
fn paper_config(
    kind: flexring::sensor::SensorKind,
) -> flexring::inverse::estimate::EstimatorConfig {
    let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
    cfg.load = LOAD;
    cfg
}

/// One revolution of `kind` (mounted at −π: the patch passes mid-revolution), with noise of
/// `noise` times the signal's peak, and the true summary.
fn revolution(
    p: &Params,
    kind: SensorKind,
    fz: f64,
    slip: f64,
    kmh: f64,
    noise: f64,
    seed: u64,
) -> (Vec<f64>, flexring::Summary, f64) {
    let v = kmh;
    let (mut a, s) = flexring::sensor::record::revolution(p, kind, fz, slip, v, LOAD).unwrap();
    let peak = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    add_noise(&mut a, noise * peak, seed).unwrap();
    (a, s, v)
}

#[test]
fn accuracy_on_int1_strain_and_int2_laser_with_one_percent_noise() {
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let (mut model_err, mut base_err) = (0.0, 0.0);
    let mut count = 0;
    for (preset, kind) in [
        (Preset::Int1, SensorKind::Strain),
        (Preset::Int2, SensorKind::Laser),
    ] {
        let p = preset.params();
        let mut est = Estimator::new(&p, 0.0, paper_config(kind)).unwrap();
        for (i, fz) in [300.0, 1000.0, 2500.0, 5000.0].into_iter().enumerate() {
            for (k, slip) in [-0.15, -0.05, 0.0, 0.1, 0.15].into_iter().enumerate() {
                let kmh = [20.0, 60.0, 100.0][(i + k) % 3];
                let (sig, truth, v) =
                    revolution(&p, kind, fz, slip, kmh, 0.01, (i * 10 + k) as u64);
                est.reset();
                let e = est.estimate(&sig, 10_000.0, Some(v)).unwrap();
                let ef = (e.fz_n - fz).abs() / fz;
                let ex = (e.fx_n - truth.fx_n).abs() / fz;
                let el =
                    (e.contact_length_m - truth.contact_length_m).abs() / truth.contact_length_m;
                assert!(
                    ef < 0.02,
                    "{preset:?} {fz} N slip {slip} {kmh} km/h: Fz {} ({:.2} %)",
                    e.fz_n,
                    100.0 * ef
                );
                assert!(
                    ex < 0.03,
                    "{preset:?} {fz} N slip {slip}: Fx {} vs {} ({:.2} % of Fz)",
                    e.fx_n,
                    truth.fx_n,
                    100.0 * ex
                );
                assert!(
                    el < 0.03,
                    "{preset:?} {fz} N slip {slip}: contact length off {:.2} %",
                    100.0 * el
                );
                assert_eq!(
                    e.flags & (flags::NO_PATCH | flags::CLIPPED | flags::NOT_CONVERGED),
                    0,
                    "flags {}",
                    e.flags
                );
                assert!(
                    e.fz_se_n > 0.0 && e.fx_se_n.is_finite(),
                    "{preset:?} {fz} {slip}: {e:?}"
                );
                worst = (worst.0.max(ef), worst.1.max(ex), worst.2.max(el));
                model_err += ef;
                if let Ok(b) = est.baseline(&sig, 10_000.0, v) {
                    base_err += (b.fz_n - fz).abs() / fz;
                }
                count += 1;
            }
        }
    }
    eprintln!(
        "worst: Fz {:.3} %, Fx {:.3} % of Fz, L {:.3} %",
        100.0 * worst.0,
        100.0 * worst.1,
        100.0 * worst.2
    );
    // The model-based estimator beats the feature-based baseline.
    assert!(
        model_err < base_err,
        "model {} vs baseline {}",
        model_err / count as f64,
        base_err / count as f64
    );
}

#[test]
fn speed_from_the_revolution_and_warm_starts() {
    let p = Preset::Int1.params();
    let mut est = Estimator::new(&p, 0.0, paper_config(SensorKind::Strain)).unwrap();
    let mut iterations = vec![];
    for seed in 0..6 {
        let (sig, truth, v) = revolution(&p, SensorKind::Strain, 1500.0, -0.08, 60.0, 0.01, seed);
        let e = est.estimate(&sig, 10_000.0, None).unwrap();
        // Speed from N samples per revolution: within one sample of the truth.
        assert!(
            (e.speed_kmh - v).abs() < v / sig.len() as f64,
            "speed {} vs {v}",
            e.speed_kmh
        );
        assert!((e.fz_n - 1500.0).abs() < 0.02 * 1500.0);
        assert!((e.fx_n - truth.fx_n).abs() < 0.03 * 1500.0);
        iterations.push(e.iterations);
        // It stops on a criterion of inverse::lm's, not on its limit, and says which.
        assert!(
            matches!(
                e.stop_reason,
                StopReason::CostChange | StopReason::StepSize | StopReason::NoDescent
            ),
            "{:?}",
            e.stop_reason
        );
        assert_eq!(e.flags & flags::NOT_CONVERGED, 0);
    }
    // Warm-started revolutions need no more iterations than the first, cold one.
    assert!(
        iterations[1..].iter().all(|&i| i <= iterations[0].max(4)),
        "{iterations:?}"
    );
}

#[test]
fn flags_and_bad_input() {
    let p = Preset::Int1.params();
    let mut est = Estimator::new(&p, 0.0, paper_config(SensorKind::Strain)).unwrap();
    let (sig, _, v) = revolution(&p, SensorKind::Strain, 1000.0, 0.0, 60.0, 0.01, 1);
    // A clipped sensor.
    let top = sig.iter().fold(f64::MIN, |a, b| a.max(*b)) * 0.6;
    let clipped: Vec<f64> = sig.iter().map(|x| x.min(top)).collect();
    assert_ne!(
        est.estimate(&clipped, 1e4, Some(v)).unwrap().flags & flags::CLIPPED,
        0
    );
    // Pure noise: no patch.
    let mut noise = vec![0.0; sig.len()];
    add_noise(&mut noise, 1e-5, 3).unwrap();
    est.reset();
    // An estimate of pure noise succeeds (the input is valid) and says it found no patch.
    let e = est.estimate(&noise, 1e4, Some(v)).unwrap();
    assert_ne!(e.flags & flags::NO_PATCH, 0, "{e:?}");
    // A signal of another shape, 3|ε| (the compressive dips folded into tension), does not
    // fit.
    est.reset();
    let wrong: Vec<f64> = sig.iter().map(|x| 3.0 * x.abs()).collect();
    let e = est.estimate(&wrong, 1e4, Some(v)).unwrap();
    assert_ne!(e.flags & flags::MISFIT, 0, "{e:?}");
    assert!(est.estimate(&sig[..10], 1e4, Some(v)).is_err());
    assert!(est.estimate(&sig, 0.0, Some(v)).is_err());
    let mut nan = sig.clone();
    nan[4] = f64::NAN;
    assert!(est.estimate(&nan, 1e4, Some(v)).is_err());
}

/// With damping (which shifts the deformation towards the trailing edge, more at speed), an
/// estimator made at the signal's speed still recovers Fz and Fx.
#[test]
fn the_estimator_recovers_the_load_of_a_damped_tire() {
    let mut p = Preset::Int1.params();
    p.c_w = 250.0;
    p.c_v = 120.0;
    for (kmh, fz, slip, seed) in [(40.0, 1500.0, -0.05, 3), (90.0, 3000.0, 0.03, 4)] {
        let (sig, truth, v) = revolution(&p, SensorKind::Strain, fz, slip, kmh, 0.01, seed);
        let mut est = Estimator::new(&p, kmh, paper_config(SensorKind::Strain)).unwrap();
        let e = est.estimate(&sig, 10_000.0, Some(v)).unwrap();
        assert!(
            (e.fz_n - fz).abs() < 0.02 * fz,
            "{kmh} km/h: Fz {} vs {fz}",
            e.fz_n
        );
        assert!(
            (e.fx_n - truth.fx_n).abs() < 0.03 * fz,
            "{kmh} km/h: Fx {} vs {}",
            e.fx_n,
            truth.fx_n
        );
        assert_eq!(e.flags & flags::NOT_CONVERGED, 0, "{e:?}");
    }
}

#[test]
fn a_sliding_tire_has_no_slip_but_keeps_its_force() {
    let p = Preset::Int1.params();
    let kind = SensorKind::Strain;
    let mut est = Estimator::new(&p, 0.0, paper_config(kind)).unwrap();
    for (k, slip) in [-0.3, 0.3].into_iter().enumerate() {
        let (sig, truth, v) = revolution(&p, kind, 1500.0, slip, 60.0, 0.01, 40 + k as u64);
        est.reset();
        let e = est.estimate(&sig, 10_000.0, Some(v)).unwrap();
        assert!(e.flags & flags::SLIDING != 0, "slip {slip}: {e:?}");
        assert_eq!((e.slip, e.slip_se), (None, None), "slip {slip}");
        assert!(
            (e.fx_n - truth.fx_n).abs() < 0.03 * 1500.0,
            "slip {slip}: Fx {} vs {}",
            e.fx_n,
            truth.fx_n
        );
        assert!(
            e.fx_se_n.is_finite() && e.rim_lowering_se_m.is_finite(),
            "{e:?}"
        );
    }
    // In adhesion the slip is reported, with its error.
    let (sig, _, v) = revolution(&p, kind, 1500.0, -0.02, 60.0, 0.01, 42);
    est.reset();
    let e = est.estimate(&sig, 10_000.0, Some(v)).unwrap();
    assert_eq!(e.flags & flags::SLIDING, 0, "{e:?}");
    let (s, se) = (e.slip.unwrap(), e.slip_se.unwrap());
    assert!((s + 0.02).abs() < 0.005 && se.is_finite(), "{e:?}");
}

#[test]
fn gravity_on_both_sides_is_no_misfit() {
    let p = Preset::Int1.params();
    let kind = SensorKind::Accelerometer;
    let (v, fs) = (60.0, 10_000.0);
    let mut m = Model::new(&p, ModelConfig::converged(&p, v)).unwrap();
    let mut sampling = Sampling::new(&p, fs);
    sampling.gravity = true;
    let mut plan = SensorPlan::new(&p, v, m.config().modes, kind, &sampling).unwrap();
    let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    let case = LoadCase {
        fz_n: 1500.0,
        slip: -0.03,
        ..LoadCase::default()
    };
    plan.signal(&mut m, &case, &mut a, &mut b).unwrap();
    let peak = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    add_noise(&mut a, 0.01 * peak, 5).unwrap();
    a.truncate(plan.samples_per_revolution().round() as usize);
    // The default load model (the unilateral contact) for the signal and the estimator,
    // its contact on the signal's modes.
    let mut with = EstimatorConfig::new(kind);
    with.patch_modes = m.config().modes;
    with.gravity = true;
    let mut est = Estimator::new(&p, v, with).unwrap();
    let e = est.estimate(&a, fs, Some(v)).unwrap();
    assert!((e.fz_n - 1500.0).abs() < 0.03 * 1500.0, "{e:?}");
    assert_eq!(e.flags & flags::MISFIT, 0, "{e:?}");
    // Without it, the once-per-revolution g cos φ is left in the residual.
    let mut without = with;
    without.gravity = false;
    let mut est = Estimator::new(&p, v, without).unwrap();
    let without = est.estimate(&a, fs, Some(v)).unwrap();
    eprintln!(
        "gravity: Fz {:.1} N rms {:.3} m/s2 flags {}; ignored: Fz {:.1} N rms {:.3} m/s2 flags {}",
        e.fz_n, e.rms, e.flags, without.fz_n, without.rms, without.flags
    );
    assert!(without.rms > 2.0 * e.rms, "{} vs {}", without.rms, e.rms);
    // Gravity is the accelerometer's alone.
    let mut strain = paper_config(SensorKind::Strain);
    strain.gravity = true;
    assert!(Estimator::new(&p, v, strain).is_err());
}

/// The misfit test's false alarms on signals the model matches (each sensor, 0.1-3 % noise
/// of the range, two loads and slips, 30 seeds each: 720 revolutions): at most 1 % flagged,
/// and for the strain gauge (read exactly) the statistic `cost N/(ν σ̂²)` near its χ²/ν
/// mean of 1.
#[test]
fn misfit_false_alarms_on_matched_data() {
    let mut total = 0;
    let mut alarms = 0;
    for (preset, kind) in [
        (Preset::Int1, SensorKind::Strain),
        (Preset::Int2, SensorKind::Laser),
        (Preset::Int1, SensorKind::Accelerometer),
    ] {
        let p = preset.params();
        let mut est = Estimator::new(&p, 60.0, paper_config(kind)).unwrap();
        for (fz, slip) in [(800.0, 0.0), (2500.0, -0.05)] {
            let (clean, _, v) = revolution(&p, kind, fz, slip, 60.0, 0.0, 0);
            let (lo, hi) = clean
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            for noise in [0.001, 0.003, 0.01, 0.03] {
                let mut stat = vec![];
                for seed in 0..30 {
                    let mut y = clean.clone();
                    add_noise(&mut y, noise * (hi - lo), 100 + seed).unwrap();
                    let e = est.estimate(&y, 10_000.0, Some(v)).unwrap();
                    total += 1;
                    if e.flags & flags::MISFIT != 0 {
                        alarms += 1;
                    }
                    let nu = (2 * 31 - 1 - 3) as f64;
                    stat.push(e.rms * e.rms * y.len() as f64 / (e.noise * e.noise) / nu);
                }
                stat.sort_by(f64::total_cmp);
                // The strain gauge is read exactly: there the noise alone makes the residual.
                if noise >= 0.01 && kind == SensorKind::Strain {
                    let median = stat[stat.len() / 2];
                    assert!(
                        (0.8..1.3).contains(&median),
                        "{kind:?} {fz} {noise}: {median}"
                    );
                }
            }
        }
    }
    let rate = alarms as f64 / total as f64;
    eprintln!(
        "misfit false alarms: {alarms} of {total} ({:.2} %)",
        100.0 * rate
    );
    assert!(rate <= 0.01, "{alarms} of {total}");
}

/// The stop reasons' names (JSON, Python, C) are serde's names of the enum.
#[cfg(feature = "serde")]
#[test]
fn stop_reason_names_are_the_json_values() {
    for (reason, name) in flexring::inverse::lm::STOP_REASONS {
        let json = serde_json::to_string(&reason).unwrap();
        assert_eq!(json, format!("\"{}\"", name.to_str().unwrap()));
        assert_eq!(reason.name(), name.to_str().unwrap());
    }
}
