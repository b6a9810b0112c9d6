//! The tread layer against an independent plane-strain finite-element model
//! (`benchmarks/tread_fe.py`, scikit-fem: quadratic elements of the bonded layer tied to the
//! modal ring, frictionless unilateral contact on a flat road; its results are stored in
//! `benchmarks/tread_fe.json`). Every preset at 1000, 3000 and 5000 N, tread Poisson's ratios
//! 0.45 and 0.3: the rim lowering within 2 %, the contact length within 10 %, the belt's
//! curvature at the patch centre (1 − G(0)/R, what the radial accelerometer reads there
//! relative to its free level) within 0.06. The Winkler bed k_t = E b/t, for comparison, is
//! off by up to 7 % and 41 %.

use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

/// (rim lowering, contact length, curvature ratio at the centre) of the unilateral contact.
fn solve(p: &Params, fz: f64) -> (f64, f64, f64) {
    let mut m = Model::new(p, ModelConfig::converged(p, 0.0)).unwrap();
    let s = m
        .solve(&LoadCase {
            fz_n: fz,
            load: LoadModel::Unilateral,
            ..LoadCase::default()
        })
        .unwrap();
    // 1 − G(0)/R with G = w + w'' = −ε R²/y (eq. 2, at y = 1 m).
    let curvature = 1.0 + m.response().at(0.0, 1.0).strain * p.radius;
    (s.rim_lowering_m, s.contact_length_m, curvature)
}

#[test]
fn the_tread_layer_agrees_with_the_finite_element_layer() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../benchmarks/tread_fe.json"
    );
    let fe: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let cases = fe["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 18);
    let (mut worst, mut worst_winkler) = ([0.0f64; 3], [0.0f64; 2]);
    eprintln!(
        "| preset | Fz | ν | δ FE | layer | Winkler | L FE | layer | Winkler | κ FE | layer |"
    );
    for c in cases {
        let preset = Preset::from_name(c["preset"].as_str().unwrap()).unwrap();
        let (fz, nu) = (c["fz_n"].as_f64().unwrap(), c["nu_t"].as_f64().unwrap());
        let mut layer = preset.params();
        layer.nu_t = nu;
        let mut winkler = layer;
        winkler.k_t = layer.layer_winkler_equivalent();
        let (d, l, k) = solve(&layer, fz);
        let (dw, lw, _) = solve(&winkler, fz);
        let (d_fe, l_fe, k_fe) = (
            c["rim_lowering_m"].as_f64().unwrap(),
            c["contact_length_m"].as_f64().unwrap(),
            c["curvature_ratio_centre"].as_f64().unwrap(),
        );
        let what = format!("{} {fz} N ν {nu}", preset.name());
        let (ed, el, ek) = (
            (d / d_fe - 1.0).abs(),
            (l / l_fe - 1.0).abs(),
            (k - k_fe).abs(),
        );
        assert!(ed < 0.02, "{what}: δ {d} vs FE {d_fe}");
        assert!(el < 0.10, "{what}: L {l} vs FE {l_fe}");
        assert!(ek < 0.06, "{what}: curvature {k} vs FE {k_fe}");
        worst = [worst[0].max(ed), worst[1].max(el), worst[2].max(ek)];
        worst_winkler = [
            worst_winkler[0].max((dw / d_fe - 1.0).abs()),
            worst_winkler[1].max((lw / l_fe - 1.0).abs()),
        ];
        eprintln!(
            "| {} | {fz} | {nu} | {:.3} | {:.3} | {:.3} | {:.1} | {:.1} | {:.1} | {k_fe:.3} | {k:.3} |",
            preset.name(),
            d_fe * 1e3,
            d * 1e3,
            dw * 1e3,
            l_fe * 1e3,
            l * 1e3,
            lw * 1e3
        );
    }
    eprintln!(
        "worst: layer δ {:.2} %, L {:.1} %, κ {:.3}; Winkler δ {:.1} %, L {:.0} %",
        100.0 * worst[0],
        100.0 * worst[1],
        worst[2],
        100.0 * worst_winkler[0],
        100.0 * worst_winkler[1]
    );
    // The layer is the better tread model by far.
    assert!(worst_winkler[1] > 2.0 * worst[1]);
}
