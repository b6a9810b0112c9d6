//! `fit` of the out-of-plane keys (#27 item 4) to lateral records the sensor model made: a
//! tire whose `ei_lat`, `gj`, `k_y` and `k_y_tread` differ from the derived ones, recovered
//! from the derived start.

use flexring::inverse::identify::{FitConfig, LateralRecord, Longitudinal, Record, fit};
use flexring::lateral::{LateralContact, LateralParams};
use flexring::sensor::lateral::lateral_readings;
use flexring::sensor::{
    Sampling, SensorKind,
    record::{Degradation, make_signal},
};
use flexring::{LoadCase, Model, ModelConfig, Params, Preset};

const KMH: f64 = 60.0;

/// A record of `truth` at (fz, α): one revolution of the pair's mean strain and its
/// `strain_diff` (or the accelerometer's a_r and a_y) against the angle, with `noise` of
/// each channel's peak.
fn record(truth: &Params, kind: SensorKind, fz: f64, alpha: f64, noise: f64) -> Record {
    let cfg = FitConfig::default();
    let mut model = Model::new(
        truth,
        ModelConfig {
            speed_kmh: KMH,
            modes: cfg.modes,
            load_steps: cfg.load_steps,
        },
    )
    .unwrap();
    let case = LoadCase {
        fz_n: fz,
        ..LoadCase::default()
    };
    let sampling = Sampling {
        sample_rate_hz: 5000.0,
        revolutions: 1.0,
        mount_angle_rad: -std::f64::consts::PI,
        gravity: false,
        sensor_offset_m: truth.inner_liner_offset(),
    };
    let none = Degradation {
        noise: None,
        seed: 0,
        quantize: None,
    };
    let mut made = make_signal(&mut model, kind, &sampling, &case, none).unwrap();
    let (mut brush, _) = LateralContact::of_solved(&model, &made.summary, alpha).unwrap();
    let r = lateral_readings(
        &mut brush,
        truth,
        KMH,
        truth.inner_liner_offset(),
        0.04,
        &made.phi_rad,
    )
    .unwrap();
    let mut lat = match kind {
        SensorKind::Strain => r.strain_diff,
        _ => r.a_y_mps2,
    };
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if noise > 0.0 {
        let (a, b) = (peak(&made.ch1), peak(&lat));
        flexring::sensor::add_noise(&mut made.ch1, noise * a, 3).unwrap();
        flexring::sensor::add_noise(&mut lat, noise * b, 4).unwrap();
    }
    Record {
        name: format!("{fz} N, {alpha} rad"),
        fz_n: fz,
        speed_kmh: KMH,
        longitudinal: Longitudinal::Slip(0.0),
        p0_pa: None,
        sensor: kind,
        sensor_offset_m: None,
        x_is_time: false,
        x: made.phi_rad,
        y: made.ch1,
        fit_offset: false,
        fit_patch: false,
        lateral: Some(LateralRecord {
            slip_angle_rad: alpha,
            sensor_offset_lat_m: (kind == SensorKind::Strain).then_some(0.04),
            y: lat,
        }),
    }
}

/// The true tire: int1 with its out-of-plane keys moved from the derived ones.
fn truth() -> Params {
    let p = Preset::Int1.params();
    let d = LateralParams::of(&p);
    let mut t = p;
    t.set("ei_lat", 1.3 * d.ei_lat).unwrap();
    t.set("gj", 0.8 * d.gj).unwrap();
    t.set("k_y", 1.25 * d.k_y).unwrap();
    t.set("k_y_tread", 0.8 * d.k_y_tread).unwrap();
    t
}

#[test]
fn the_out_of_plane_keys_are_fitted_back_from_lateral_records() {
    let t = truth();
    let keys = ["ei_lat", "gj", "k_y", "k_y_tread"];
    // The accelerometer's records at smaller slip angles: at 0.03 rad (sliding in the rear
    // of the patch) its fit from the derived start stops in a local minimum (a residual six
    // times its noise on that record, under the misfit rule's 5 % of its RMS).
    let strain = [(1500.0, 0.01), (3000.0, 0.03), (4500.0, -0.02)];
    let accel = [(1500.0, 0.005), (3000.0, 0.01), (4500.0, -0.008)];
    for (kind, noise, tol, cases, column) in [
        (SensorKind::Strain, 0.0, 1e-3, strain, "strain_diff"),
        (SensorKind::Strain, 0.005, 0.01, strain, "strain_diff"),
        (SensorKind::Accelerometer, 0.005, 0.01, accel, "a_y_mps2"),
    ] {
        let records: Vec<Record> = cases
            .iter()
            .map(|(fz, a)| record(&t, kind, *fz, *a, noise))
            .collect();
        let start = Preset::Int1.params();
        let r = fit(&start, &keys, &records, &FitConfig::default()).unwrap();
        println!(
            "{kind:?} noise {noise}: {:?} (se {:?}), {} evaluations, warnings {:?}",
            r.values, r.std_errors, r.evaluations, r.warnings
        );
        // Each within its tolerance, or (at noise) within three of its standard errors: the
        // twist `gj` barely moves these records (its standard error says so).
        for ((k, v), se) in keys.iter().zip(&r.values).zip(&r.std_errors) {
            let want = t.get(k).unwrap();
            let off = (v - want).abs();
            assert!(
                off < tol * want || (noise > 0.0 && off < 3.0 * se),
                "{kind:?} {noise}: {k} {v} (se {se}) vs {want}"
            );
        }
        assert!(r.converged, "{:?}", r.warnings);
        // The report has the lateral channels after the records.
        assert_eq!(r.records.len(), 6);
        assert!(
            r.records[3].name.ends_with(&format!("({column})")),
            "{:?}",
            r.records[3].name
        );
    }
}

#[test]
fn an_out_of_plane_key_needs_a_lateral_channel() {
    let t = truth();
    let mut r = record(&t, SensorKind::Strain, 3000.0, 0.02, 0.0);
    r.lateral = None;
    let err = fit(&t, &["k_y"], &[r], &FitConfig::default()).unwrap_err();
    assert!(err.to_string().contains("lateral"), "{err}");
    let mut r = record(&t, SensorKind::Strain, 3000.0, 0.02, 0.0);
    if let Some(l) = r.lateral.as_mut() {
        l.sensor_offset_lat_m = Some(-0.04);
    }
    let err = fit(&t, &["k_y"], &[r], &FitConfig::default()).unwrap_err();
    assert!(err.to_string().contains("sensor_offset_lat_m"), "{err}");
}
