//! The fast path against the slow direct triple sum of eq. (15), on seeded random cases.

mod common;

use common::*;
use flexring::reference::direct;
use flexring::response::GridEvaluator;
use flexring::{LoadCase, LoadModel, PatchSpec, Preset};
use proptest::prelude::*;

/// |fast − ref| ≤ 1e-10 · max|ref| for each output (relative to the curve's scale, since a
/// pointwise relative error is meaningless at a zero crossing).
fn assert_close(name: &str, fast: &[f64], reference: &[f64]) {
    let scale = max_abs(reference).max(1e-300);
    for (j, (f, r)) in fast.iter().zip(reference).enumerate() {
        assert!(
            (f - r).abs() <= 1e-10 * scale,
            "{name}[{j}]: fast {f:e} reference {r:e} (scale {scale:e})"
        );
    }
}

proptest! {
    #![proptest_config(seeded_48())]

    #[test]
    fn fast_path_matches_direct_triple_sum(
        preset in 0usize..3,
        fz in 200.0f64..6000.0,
        slip in -0.4f64..0.4,
        speed in 0.0f64..144.0,
        damping in prop_oneof![Just(0.0), 1.0f64..800.0],
        modes in 1usize..70,
        steps in 1usize..160,
        concentrated in any::<bool>(),
        half_angle in prop_oneof![Just(None), (0.02f64..1.2).prop_map(Some)],
        points in 1usize..400,
        y_frac in -1.0f64..1.0,
        offset in -3.2f64..3.2,
    ) {
        let mut p = Preset::ALL[preset].params();
        p.c_w = damping;
        p.c_v = 0.5 * damping;
        let mut m = model(&p, speed, modes, steps);
        let case = LoadCase {
            fz_n: fz,
            slip,
            load: if concentrated { LoadModel::Concentrated } else { LoadModel::Distributed },
            patch: half_angle.map_or(PatchSpec::Geometric, PatchSpec::HalfAngle),
        };
        m.solve(&case).unwrap();
        let y = y_frac * p.h / 2.0;

        // Arbitrary angles, through the O(points · modes) series.
        let phi: Vec<f64> = (0..points).map(|j| offset + 0.731 * j as f64).collect();
        let (mut w, mut v, mut e) = (vec![0.0; points], vec![0.0; points], vec![0.0; points]);
        m.response().evaluate(&phi, y, &mut w, &mut v, &mut e).unwrap();
        let (mut rw, mut rv, mut re) = (vec![0.0; points], vec![0.0; points], vec![0.0; points]);
        flexring::reference::direct_many(m.basis(), m.loads(), &phi, y, &mut rw, &mut rv, &mut re);
        assert_close("w", &w, &rw);
        assert_close("v", &v, &rv);
        assert_close("strain", &e, &re);

        // The uniform grid, through the FFT evaluator (or its fallback when coarse).
        let mut grid = GridEvaluator::new(points).unwrap();
        grid.evaluate(m.response(), y, &mut w, &mut v, &mut e).unwrap();
        let gphi = grid.phi().to_vec();
        flexring::reference::direct_many(m.basis(), m.loads(), &gphi, y, &mut rw, &mut rv, &mut re);
        assert_close("grid w", &w, &rw);
        assert_close("grid v", &v, &rv);
        assert_close("grid strain", &e, &re);
    }
}

#[test]
fn point_evaluation_matches_reference_at_the_reference_case() {
    let mut m = model(&table2(), 0.0, 30, 100);
    m.solve(&LoadCase {
        load: LoadModel::Distributed,
        ..LoadCase::default()
    })
    .unwrap();
    for phi in [-3.0, -0.4, -0.31, 0.0, 0.17, 0.33, 2.5] {
        let fast = m.response().at(phi, -0.005);
        let slow = direct(m.basis(), m.loads(), phi, -0.005);
        approx::assert_relative_eq!(fast.w, slow.w, epsilon = 1e-16, max_relative = 1e-11);
        approx::assert_relative_eq!(fast.v, slow.v, epsilon = 1e-16, max_relative = 1e-11);
        approx::assert_relative_eq!(
            fast.strain,
            slow.strain,
            epsilon = 1e-16,
            max_relative = 1e-11
        );
    }
}

/// Each of the grid evaluator's three ways (the even/odd split of an even grid with 4M < N,
/// the full-length FFTs of an odd grid or of 4M ≥ N > 2M, the direct series of N ≤ 2M)
/// equals the direct triple sum, with damping and slip (every coefficient non-zero), and the
/// strain alone equals the strain of the full evaluation bit for bit where both use the FFT.
#[test]
fn every_grid_path_matches_the_direct_sum() {
    let mut p = Preset::Int1.params();
    p.c_w = 300.0;
    p.c_v = 150.0;
    for (modes, points) in [(30, 360), (30, 361), (30, 122), (60, 200), (45, 90), (1, 6)] {
        let mut m = model(&p, 80.0, modes, 100);
        m.solve(&LoadCase {
            fz_n: 2500.0,
            slip: -0.08,
            load: LoadModel::Distributed,
            ..LoadCase::default()
        })
        .unwrap();
        let y = -p.h / 2.0;
        let (mut w, mut v, mut e) = (vec![0.0; points], vec![0.0; points], vec![0.0; points]);
        let mut grid = GridEvaluator::new(points).unwrap();
        grid.evaluate(m.response(), y, &mut w, &mut v, &mut e)
            .unwrap();
        let (mut rw, mut rv, mut re) = (vec![0.0; points], vec![0.0; points], vec![0.0; points]);
        flexring::reference::direct_many(
            m.basis(),
            m.loads(),
            grid.phi(),
            y,
            &mut rw,
            &mut rv,
            &mut re,
        );
        assert_close(&format!("w, {modes} modes on {points}"), &w, &rw);
        assert_close(&format!("v, {modes} modes on {points}"), &v, &rv);
        assert_close(&format!("strain, {modes} modes on {points}"), &e, &re);
        let mut alone = vec![0.0; points];
        grid.evaluate_strain(m.response(), y, &mut alone).unwrap();
        if 2 * modes < points {
            assert_eq!(alone, e, "strain alone, {modes} modes on {points}");
        } else {
            assert_close("strain alone, direct series", &alone, &re);
        }
    }
}
