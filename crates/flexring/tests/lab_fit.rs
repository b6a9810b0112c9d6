//! #25, item 10: the standard measurements of a tire lab (a deflection curve, footprints
//! against load and pressure, a tap test's frequencies, a slip curve) made by flexring from a
//! tire fit back to that tire within 1 % (the round trip `characterize` → `fit`), from a
//! start 20-40 % off; and the characteristics agree with the lab values they summarise.

use flexring::inverse::identify::lab::{LabKind, LabRecord, characterize, lab_model, lab_value};
use flexring::inverse::identify::{FitConfig, fit_with_lab};
use flexring::{LoadModel, Preset};

fn lab_records(p: &flexring::Params, cfg: &FitConfig) -> Vec<LabRecord> {
    let mut model = lab_model(p, cfg.modes, cfg.load_steps, cfg.load).unwrap();
    let mut make = |kind, x: Vec<[f64; 2]>, fz_n| {
        let y = x
            .iter()
            .map(|x| lab_value(&mut model, p, cfg.load, kind, *x, fz_n).unwrap())
            .collect();
        LabRecord {
            name: format!("{kind:?}"),
            kind,
            x,
            y,
            fz_n,
            noise: None,
        }
    };
    let loads = [500.0, 1000.0, 1500.0, 2000.0];
    vec![
        make(LabKind::Deflection, loads.map(|f| [f, 0.0]).to_vec(), None),
        make(
            LabKind::Footprint,
            loads
                .iter()
                .flat_map(|f| [[*f, 0.8e5], [*f, 1.2e5]])
                .collect(),
            None,
        ),
        make(
            LabKind::Modes,
            (0..9).map(|n| [n as f64, 0.0]).collect(),
            None,
        ),
        make(
            LabKind::SlipCurve,
            [-0.03, -0.01, 0.01, 0.03].map(|s| [s, 0.0]).to_vec(),
            Some(1500.0),
        ),
    ]
}

#[test]
fn lab_measurements_fit_back_to_their_tire_within_1_percent() {
    let truth = Preset::Int1.params();
    let cfg = FitConfig {
        starts: 1,
        load: LoadModel::Distributed,
        ..FitConfig::default()
    };
    let lab = lab_records(&truth, &cfg);
    let keys = ["ei", "k_w", "k_v", "k_x"];
    let mut start = truth;
    for (k, f) in keys.iter().zip([1.3, 0.8, 1.2, 0.7]) {
        start.set(k, truth.get(k).unwrap() * f).unwrap();
    }
    let r = fit_with_lab(&start, &keys, &[], &lab, &cfg).unwrap();
    assert!(r.converged, "{:?}", r.warnings);
    for (k, v) in keys.iter().zip(&r.values) {
        let t = truth.get(k).unwrap();
        assert!((v - t).abs() < 0.01 * t, "{k}: {v} for {t}");
    }
    assert_eq!(r.records.len(), 4);
}

#[test]
fn characteristics_agree_with_the_lab_values() {
    let p = Preset::Table2.params();
    let mut m = lab_model(&p, 60, 100, LoadModel::Unilateral).unwrap();
    let c = characterize(&mut m, &p, LoadModel::Unilateral, 3000.0).unwrap();
    let mut v =
        |kind, x| lab_value(&mut m, &p, LoadModel::Unilateral, kind, x, Some(3000.0)).unwrap();
    // The same solves (the unilateral contact warm-starts: to its tolerance).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    assert!(close(c.deflection_m, v(LabKind::Deflection, [3000.0, 0.0])));
    assert!(close(
        c.contact_length_m,
        v(LabKind::Footprint, [3000.0, 0.0])
    ));
    // The stiffness is the slope of the deflection curve; the slip stiffness of the slip curve.
    let k = 200.0 / (v(LabKind::Deflection, [3100.0, 0.0]) - v(LabKind::Deflection, [2900.0, 0.0]));
    assert!(
        (c.vertical_stiffness_n_per_m - k).abs() < 0.02 * k,
        "{c:?} {k}"
    );
    let cx = (v(LabKind::SlipCurve, [0.001, 0.0]) - v(LabKind::SlipCurve, [-0.001, 0.0])) / 0.002;
    assert!((c.cx_n - cx).abs() < 0.02 * cx, "{c:?} {cx}");
    assert!(
        c.natural_frequency_hz
            .windows(2)
            .skip(1)
            .all(|w| w[1] > w[0]),
        "{c:?}"
    );
    assert!(c.loaded_radius_m < c.effective_rolling_radius_m);
}
