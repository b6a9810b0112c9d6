//! Parameter identification: round trips on simulated records.

mod common;

use flexring::inverse::identify::{FitConfig, Longitudinal, Record, fit};
use flexring::response::uniform_grid;
use flexring::sensor::{SensorKind, SplitMix64, wrap_angle};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};

/// These round trips are the paper's model (the parabola): the records and the fit both.
fn paper() -> FitConfig {
    FitConfig {
        load: LoadModel::Distributed,
        ..FitConfig::default()
    }
}

/// A record of `sensor` simulated on `points` uniform angles (or times when `time` is Some).
#[allow(clippy::too_many_arguments)]
fn simulated(
    truth: &Params,
    name: &str,
    fz: f64,
    speed_kmh: f64,
    slip: f64,
    sensor: SensorKind,
    points: usize,
    noise_frac: f64,
    seed: u64,
) -> Record {
    let v = speed_kmh;
    let mut m = Model::new(
        truth,
        ModelConfig {
            speed_kmh: v,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    m.solve(&LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::Distributed,
        ..LoadCase::default()
    })
    .unwrap();
    let mut phi = vec![0.0; points];
    uniform_grid(points, &mut phi).unwrap();
    let (mut w, mut vv, mut e) = (vec![0.0; points], vec![0.0; points], vec![0.0; points]);
    m.response()
        .evaluate(&phi, -truth.h / 2.0, &mut w, &mut vv, &mut e)
        .unwrap();
    let mut y = match sensor {
        SensorKind::Strain => e,
        SensorKind::Laser => w,
        SensorKind::Accelerometer => unimplemented!("not used here"),
    };
    let peak = y.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut rng = SplitMix64::new(seed);
    for x in &mut y {
        *x += noise_frac * peak * rng.normal();
    }
    Record {
        name: name.into(),
        fz_n: fz,
        speed_kmh: v,
        longitudinal: Longitudinal::Slip(slip),
        p0_pa: None,
        sensor,
        sensor_offset_m: None,
        x_is_time: false,
        x: phi,
        y,
        fit_offset: false,
        fit_patch: false,
        lateral: None,
    }
}

fn off(p: &Params, keys: &[&str], factors: &[f64]) -> Params {
    let mut q = *p;
    for (k, f) in keys.iter().zip(factors) {
        q.set(k, p.get(k).unwrap() * f).unwrap();
    }
    q
}

#[test]
fn noise_free_int1_strain_round_trip_within_half_a_percent() {
    let truth = Preset::Int1.params();
    let recs = vec![
        simulated(
            &truth,
            "500N_10kmh",
            500.0,
            10.0,
            0.0,
            SensorKind::Strain,
            720,
            0.0,
            1,
        ),
        simulated(
            &truth,
            "1000N_30kmh",
            1000.0,
            30.0,
            0.0,
            SensorKind::Strain,
            720,
            0.0,
            2,
        ),
    ];
    let keys = ["ei", "k_w", "k_v"];
    let start = off(&truth, &keys, &[1.3, 0.7, 1.3]);
    let r = fit(&start, &keys, &recs, &paper()).unwrap();
    for (k, v) in keys.iter().zip(&r.values) {
        let t = truth.get(k).unwrap();
        assert!(
            ((v - t) / t).abs() < 5e-3,
            "{k}: {v} vs {t} ({})",
            r.stop_reason
        );
    }
    assert!(r.rmse_normalised < 1e-6, "rmse {}", r.rmse_normalised);
    assert_eq!(r.records.len(), 2);
    assert!(r.iterations > 0 && r.evaluations > r.iterations);
}

#[test]
fn noisy_int1_strain_estimates_within_three_standard_errors() {
    let truth = Preset::Int1.params();
    let recs = vec![
        simulated(
            &truth,
            "a",
            500.0,
            10.0,
            0.0,
            SensorKind::Strain,
            720,
            0.02,
            11,
        ),
        simulated(
            &truth,
            "b",
            1000.0,
            30.0,
            0.0,
            SensorKind::Strain,
            720,
            0.02,
            12,
        ),
    ];
    let keys = ["ei", "k_w", "k_v"];
    let start = off(&truth, &keys, &[1.3, 0.7, 1.3]);
    let r = fit(&start, &keys, &recs, &paper()).unwrap();
    for ((k, v), se) in keys.iter().zip(&r.values).zip(&r.std_errors) {
        let t = truth.get(k).unwrap();
        assert!(se.is_finite() && *se > 0.0, "{k}: standard error {se}");
        assert!(
            (v - t).abs() < 3.0 * se,
            "{k}: {v} vs {t}, standard error {se}"
        );
    }
    // RMSE ≈ noise std (2 % of each record's peak).
    for (rec, fitrec) in recs.iter().zip(&r.records) {
        let peak = rec.y.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let ratio = fitrec.rmse / (0.02 * peak);
        assert!(
            (0.9..1.1).contains(&ratio),
            "{}: rmse / noise = {ratio}",
            rec.name
        );
    }
    assert_eq!(r.correlation.len(), 3);
    assert!((r.correlation[1][1] - 1.0).abs() < 1e-9);
}

#[test]
fn int2_radial_displacement_with_slip_recovers_k_x() {
    let truth = Preset::Int2.params();
    let recs = vec![
        simulated(
            &truth,
            "1000N",
            1000.0,
            20.0,
            0.0,
            SensorKind::Laser,
            720,
            0.0,
            1,
        ),
        simulated(
            &truth,
            "3000N_s-0.11",
            3000.0,
            20.0,
            -0.11,
            SensorKind::Laser,
            720,
            0.0,
            2,
        ),
        simulated(
            &truth,
            "3000N_s-0.16",
            3000.0,
            20.0,
            -0.16,
            SensorKind::Laser,
            720,
            0.0,
            3,
        ),
    ];
    let keys = ["ei", "k_w", "k_v", "k_x"];
    let start = off(&truth, &keys, &[0.7, 1.3, 0.7, 1.3]);
    let r = fit(&start, &keys, &recs, &paper()).unwrap();
    for (k, v) in keys.iter().zip(&r.values) {
        let t = truth.get(k).unwrap();
        assert!(
            ((v - t) / t).abs() < 5e-3,
            "{k}: {v} vs {t} ({})",
            r.stop_reason
        );
    }
}

#[test]
fn time_records_with_an_unknown_offset_and_a_measured_force() {
    let truth = Preset::Int2.params();
    let base = simulated(
        &truth,
        "t",
        3000.0,
        36.0,
        -0.1,
        SensorKind::Laser,
        720,
        0.0,
        4,
    );
    // The same samples against time, with the sensor's angle at t = 0 unknown (0.4 rad off
    // what the peak suggests) and the slip replaced by the Fx it produced.
    let v = 36.0; // km/h
    let omega = flexring::kmh_to_mps(v) / truth.radius;
    let shift = 0.4;
    let mut m = Model::new(
        &truth,
        ModelConfig {
            speed_kmh: v,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    let s = m
        .solve(&LoadCase {
            fz_n: 3000.0,
            slip: -0.1,
            load: LoadModel::Distributed,
            ..LoadCase::default()
        })
        .unwrap();
    let n = 720;
    let t: Vec<f64> = (0..n)
        .map(|j| j as f64 * 2.0 * std::f64::consts::PI / omega / n as f64)
        .collect();
    let phi: Vec<f64> = t
        .iter()
        .map(|t| wrap_angle(-2.0 + shift + omega * t))
        .collect();
    let (mut w, mut vv, mut e) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    m.response()
        .evaluate(&phi, 0.0, &mut w, &mut vv, &mut e)
        .unwrap();
    let rec = flexring::inverse::identify::Record {
        name: "time".into(),
        speed_kmh: v,
        longitudinal: Longitudinal::Force(s.fx_n),
        x_is_time: true,
        x: t,
        y: w,
        fit_offset: true,
        ..base
    };
    let keys = ["k_w"];
    let start = off(&truth, &keys, &[1.2]);
    let r = fit(&start, &keys, &[rec], &paper()).unwrap();
    assert!(
        ((r.values[0] - truth.k_w) / truth.k_w).abs() < 5e-3,
        "k_w {}",
        r.values[0]
    );
    assert!(
        (wrap_angle(r.records[0].offset_rad - (-2.0 + shift))).abs() < 1e-3,
        "offset {}",
        r.records[0].offset_rad
    );
    assert!(
        (r.records[0].slip + 0.1).abs() < 1e-3,
        "slip {}",
        r.records[0].slip
    );
}

#[test]
fn fitting_a_patch_and_bad_requests() {
    let truth = Preset::Int1.params();
    let mut rec = simulated(
        &truth,
        "p",
        1000.0,
        10.0,
        0.0,
        SensorKind::Strain,
        360,
        0.0,
        5,
    );
    rec.fit_patch = true;
    let r = fit(&truth, &["ei"], std::slice::from_ref(&rec), &paper()).unwrap();
    let mut m = Model::new(&truth, ModelConfig::default()).unwrap();
    let g = m.geometric_patch(1000.0).unwrap().phi_r;
    assert!((r.records[0].patch_half_angle_rad - g).abs() < 1e-3 * g);
    assert!(fit(&truth, &["k_q"], std::slice::from_ref(&rec), &paper()).is_err());
    assert!(fit(&truth, &[], std::slice::from_ref(&rec), &paper()).is_err());
    assert!(fit(&truth, &["ei"], &[], &paper()).is_err());
    let mut bad = rec.clone();
    bad.x[5] = bad.x[4];
    assert!(fit(&truth, &["ei"], &[bad], &paper()).is_err());
    let _ = PatchSpec::Geometric;
}

#[test]
fn accelerometer_records_round_trip() {
    // A radial-acceleration record sampled by the sensor plan, fitted back for k_w and EI.
    use flexring::sensor::{Sampling, SensorKind, SensorPlan};
    let truth = Preset::Table2.params();
    let v = 50.0; // km/h
    let mut m = Model::new(
        &truth,
        ModelConfig {
            speed_kmh: v,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    let s = Sampling::new(&truth, 8000.0);
    let mut plan = SensorPlan::new(&truth, v, 30, SensorKind::Accelerometer, &s).unwrap();
    let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    plan.signal(
        &mut m,
        &LoadCase {
            fz_n: 2500.0,
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
        &mut ar,
        &mut at,
    )
    .unwrap();
    let rec = Record {
        name: "accel".into(),
        fz_n: 2500.0,
        speed_kmh: v,
        longitudinal: Longitudinal::Slip(0.0),
        p0_pa: None,
        sensor: SensorKind::Accelerometer,
        sensor_offset_m: None,
        x_is_time: false,
        x: (0..plan.len())
            .map(|j| {
                -std::f64::consts::PI + j as f64 * flexring::kmh_to_mps(v) / truth.radius / 8000.0
            })
            .collect(),
        y: ar,
        fit_offset: false,
        fit_patch: false,
        lateral: None,
    };
    let keys = ["ei", "k_w"];
    let start = off(&truth, &keys, &[1.25, 0.8]);
    let r = fit(&start, &keys, &[rec], &paper()).unwrap();
    for (k, val) in keys.iter().zip(&r.values) {
        let t = truth.get(k).unwrap();
        assert!(((val - t) / t).abs() < 5e-3, "{k}: {val} vs {t}");
    }
}

/// The report describes the solution, not a state left over from the Jacobian: each
/// record's fitted signal equals an independent solve at the reported parameters, patch and
/// slip, and its RMSE is that of the fitted signal against the measurement.
#[test]
fn the_report_holds_the_optimum() {
    let truth = Preset::Int1.params();
    let recs = vec![
        simulated(
            &truth,
            "a",
            800.0,
            20.0,
            -0.05,
            SensorKind::Strain,
            360,
            0.02,
            5,
        ),
        simulated(
            &truth,
            "b",
            1500.0,
            40.0,
            0.0,
            SensorKind::Strain,
            360,
            0.02,
            6,
        ),
    ];
    let keys = ["ei", "k_w"];
    let start = off(&truth, &keys, &[1.2, 0.8]);
    let r = fit(&start, &keys, &recs, &paper()).unwrap();
    assert!(r.stop_reason.converged(), "{}", r.stop_reason);
    for (rec, out) in recs.iter().zip(&r.records) {
        let mut m = Model::new(
            &r.params,
            ModelConfig {
                speed_kmh: rec.speed_kmh,
                ..ModelConfig::default()
            },
        )
        .unwrap();
        m.solve(&LoadCase {
            fz_n: rec.fz_n,
            slip: out.slip,
            patch: PatchSpec::HalfAngle(out.patch_half_angle_rad),
            load: LoadModel::Distributed,
        })
        .unwrap();
        // The patch and slip reported are those of the geometric rule at the optimum.
        let geometric = m.geometric_patch(rec.fz_n).unwrap().phi_r;
        assert!(
            (out.patch_half_angle_rad - geometric).abs() < 1e-12,
            "{}",
            rec.name
        );
        m.solve(&LoadCase {
            fz_n: rec.fz_n,
            slip: out.slip,
            patch: PatchSpec::HalfAngle(out.patch_half_angle_rad),
            load: LoadModel::Distributed,
        })
        .unwrap();
        let phi: Vec<f64> = rec
            .x
            .iter()
            .map(|x| wrap_angle(out.offset_rad + x))
            .collect();
        let n = phi.len();
        let (mut w, mut v, mut e) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        m.response()
            .evaluate(&phi, -r.params.h / 2.0, &mut w, &mut v, &mut e)
            .unwrap();
        let scale = e.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (j, (f, s)) in out.fitted.iter().zip(&e).enumerate() {
            assert!(
                (f - s).abs() < 1e-9 * scale,
                "{} sample {j}: {f} vs {s}",
                rec.name
            );
        }
        let rmse = (out
            .fitted
            .iter()
            .zip(&rec.y)
            .map(|(f, y)| (f - y) * (f - y))
            .sum::<f64>()
            / n as f64)
            .sqrt();
        assert!(
            (rmse - out.rmse).abs() < 1e-9 * out.rmse,
            "{rmse} vs {}",
            out.rmse
        );
    }
}
