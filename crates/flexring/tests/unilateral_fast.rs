//! The fast symmetric path of the unilateral contact against the general active set (the
//! solver of earlier versions, kept as the reference): the same set in contact and the same
//! pressure to 1e-10, on every preset, loads of 300-6000 N, slips of ±0.3, Winkler treads
//! from 1e6 N/m² to rigid and the elastic layer; warm and cold alike. Every finite tread is
//! solved by the fast path itself; the rigid road falls back on the general solver.

use flexring::unilateral::SolvePath;
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

fn model(p: &Params, modes: usize, general: bool) -> Model {
    let mut m = Model::new(
        p,
        ModelConfig {
            modes,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    m.set_unilateral_general_only(general).unwrap();
    m
}

fn case(fz: f64, slip: f64) -> LoadCase {
    LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::Unilateral,
        ..LoadCase::default()
    }
}

/// The treads of the check: Winkler from soft to rigid, and the layer.
fn treads(p: &Params) -> Vec<(String, Params)> {
    let mut out = vec![("layer".to_string(), *p)];
    for k_t in [1e6, 1e7, p.layer_winkler_equivalent(), 1e9, f64::INFINITY] {
        let mut q = *p;
        q.k_t = k_t;
        out.push((format!("k_t={k_t:e}"), q));
    }
    out
}

/// Solves `fz`, `slip` on both and compares; returns whether the fast path solved it.
fn compare(fast: &mut Model, slow: &mut Model, fz: f64, slip: f64, what: &str) -> Option<bool> {
    let a = fast.solve(&case(fz, slip));
    let b = slow.solve(&case(fz, slip));
    match (&a, &b) {
        (Err(_), Err(_)) => return None,
        (Ok(_), Ok(_)) => {}
        _ => panic!("{what}: one solves, the other does not: {a:?} / {b:?}"),
    }
    let (a, b) = (a.unwrap(), b.unwrap());
    let (qa, qb) = (
        fast.unilateral().unwrap().pressure(),
        slow.unilateral().unwrap().pressure(),
    );
    let scale = qb.iter().fold(0.0f64, |m, q| m.max(q.abs()));
    for (i, (x, y)) in qa.iter().zip(qb).enumerate() {
        assert_eq!(
            *x > 0.0,
            *y > 0.0,
            "{what}: point {i} in contact in one only"
        );
        assert!((x - y).abs() <= 1e-10 * scale, "{what}: q[{i}] {x} vs {y}");
    }
    let rel = |x: f64, y: f64| (x - y).abs() <= 1e-10 * y.abs().max(1e-12);
    assert!(
        rel(a.rim_lowering_m, b.rim_lowering_m),
        "{what}: {a:?} {b:?}"
    );
    assert!(
        rel(a.fx_n, b.fx_n) || (a.fx_n - b.fx_n).abs() < 1e-9,
        "{what}"
    );
    assert_eq!(a.load_steps, b.load_steps, "{what}");
    assert_eq!(
        (a.patch_lead_rad, a.patch_trail_rad),
        (b.patch_lead_rad, b.patch_trail_rad),
        "{what}"
    );
    Some(fast.unilateral().unwrap().last_path() == Some(SolvePath::Prefix))
}

#[test]
fn the_fast_path_equals_the_general_active_set() {
    let loads = [300.0, 1000.0, 2000.0, 3000.0, 4500.0, 6000.0];
    let slips = [0.0, -0.3, 0.1, 0.3];
    let (mut solved, mut fast_path) = (0, 0);
    for preset in Preset::ALL {
        for (name, p) in treads(&preset.params()) {
            // A rigid road needs as many modes as points in contact.
            let modes = if p.k_t.is_infinite() { 200 } else { 120 };
            let (mut fast, mut slow) = (model(&p, modes, false), model(&p, modes, true));
            // Up the loads (warm from below) then down (warm from above).
            for &fz in loads.iter().chain(loads.iter().rev()) {
                for &slip in &slips {
                    let what = format!("{} {name} {fz} N slip {slip}", preset.name());
                    if let Some(prefix) = compare(&mut fast, &mut slow, fz, slip, &what) {
                        solved += 1;
                        fast_path += usize::from(prefix);
                        // Every finite tread is solved by the fast path; the rigid road
                        // (a first-kind problem, its LU without pivoting ill-conditioned)
                        // falls back on the general solver.
                        assert!(
                            prefix || p.k_t.is_infinite(),
                            "{what}: not by the fast path"
                        );
                    }
                }
            }
        }
    }
    assert!(solved > 300, "{solved} cases solved");
    eprintln!("{fast_path} of {solved} cases by the fast path");
}

#[test]
fn every_preset_is_solved_by_the_fast_path_warm_and_cold_alike() {
    for preset in Preset::ALL {
        let p = preset.params();
        let mut warm = model(&p, 120, false);
        for fz in [1000.0, 1500.0, 3000.0, 5000.0, 3000.0, 1000.0] {
            let a = warm.solve(&case(fz, 0.0)).unwrap();
            let mut cold = model(&p, 120, false);
            let b = cold.solve(&case(fz, 0.0)).unwrap();
            for m in [&warm, &cold] {
                assert_eq!(
                    m.unilateral().unwrap().last_path(),
                    Some(SolvePath::Prefix),
                    "{} {fz} N",
                    preset.name()
                );
            }
            // The same contact; only the steps of the walk differ.
            let (a, b) = (
                flexring::Summary {
                    patch_iterations: 0,
                    ..a
                },
                flexring::Summary {
                    patch_iterations: 0,
                    ..b
                },
            );
            assert_eq!(a, b, "{} {fz} N", preset.name());
            let (qa, qb) = (
                warm.unilateral().unwrap().pressure(),
                cold.unilateral().unwrap().pressure(),
            );
            assert_eq!(qa, qb, "{} {fz} N", preset.name());
        }
    }
}
