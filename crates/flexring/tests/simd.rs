//! The dispatched projection kernel (AVX2 with fused multiply-adds where the CPU has it)
//! equals the baseline (SSE2) build on the reference test's 48 seeded cases, to 1e-12 of the
//! coefficients' scale and the geometric patch angle to 1e-12 relative (the builds sum in the
//! same order and differ by the fused roundings only, ~1e-15). Its own test binary, since the
//! switch is process-wide.

mod common;

use common::*;
use flexring::{LoadCase, LoadModel, PatchSpec, Preset};
use proptest::prelude::*;

proptest! {
    #![proptest_config(seeded_48())]

    #[test]
    fn dispatched_kernel_equals_the_baseline(
        preset in 0usize..3,
        fz in 200.0f64..6000.0,
        slip in -0.4f64..0.4,
        speed in 0.0f64..144.0,
        modes in 1usize..400,
        steps in 1usize..400,
        concentrated in any::<bool>(),
    ) {
        let p = Preset::ALL[preset].params();
        let case = LoadCase {
            fz_n: fz,
            slip,
            load: if concentrated { LoadModel::Concentrated } else { LoadModel::Distributed },
            patch: PatchSpec::Geometric,
        };
        let mut coefficients = vec![];
        for on in [true, false] {
            flexring::simd::set_dispatch(on);
            let mut m = model(&p, speed, modes, steps);
            let s = m.solve(&case).unwrap();
            let (a, b) = m.response().coefficients();
            coefficients.push((s, a.to_vec(), b.to_vec()));
        }
        flexring::simd::set_dispatch(true);
        let (fast, base) = (&coefficients[0], &coefficients[1]);
        let (pf, pb) = (fast.0.patch_half_angle_rad, base.0.patch_half_angle_rad);
        prop_assert!((pf - pb).abs() <= 1e-12 * pb, "patch {} vs {}", pf, pb);
        let scale = base.1.iter().chain(&base.2).fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in fast.1.iter().chain(&fast.2).zip(base.1.iter().chain(&base.2)) {
            prop_assert!((x - y).abs() <= 1e-12 * scale, "{} vs {}", x, y);
        }
    }
}

#[test]
fn the_level_is_named() {
    assert!(["avx2+fma", "baseline"].contains(&flexring::simd::level()));
}

#[test]
fn the_centre_deflection_is_the_series_at_zero_bit_for_bit() {
    for (preset, slip) in [
        (Preset::Table2, 0.0),
        (Preset::Int1, -0.1),
        (Preset::Int2, 0.2),
    ] {
        let p = preset.params();
        let mut m = model(&p, 40.0, 80, 120);
        m.solve(&LoadCase {
            slip,
            ..LoadCase::default()
        })
        .unwrap();
        assert_eq!(m.response().w_at_centre(), m.response().at(0.0, 0.0).w);
    }
}

/// The dispatched fill of the discrete loads (AVX2, four pairs at a time, where the CPU has
/// it) gives the portable fill's loads bit for bit: every point's angle, pressure, stress
/// and loads, and the resultant and brush force summed from the pairs, for the parabola and
/// a tabulated pressure, even and odd step counts, traction and braking.
#[test]
fn dispatched_fill_equals_the_baseline_bit_for_bit() {
    use flexring::contact::Loads;
    let p = Preset::Int1.params();
    let table: Vec<f64> = (0..64)
        .map(|i| 1.0e4 * (1.0 + (0.37 * i as f64).sin()))
        .collect();
    for steps in [1usize, 2, 3, 7, 8, 9, 15, 64, 100, 101, 257] {
        for slip in [0.0, 0.03, -0.2, 0.9] {
            let mut fills = vec![];
            for on in [true, false] {
                flexring::simd::set_dispatch(on);
                let mut distributed = Loads::new(steps.max(64)).unwrap();
                distributed
                    .fill_distributed(&p, 3500.0, slip, 0.21, steps)
                    .unwrap();
                let mut tabulated = Loads::new(64).unwrap();
                let n = 2 * (steps.min(64) / 2).max(1);
                tabulated
                    .fill_pressure(&p, slip, 0.004, -0.1, &table[..n])
                    .unwrap();
                fills.push([distributed, tabulated]);
            }
            flexring::simd::set_dispatch(true);
            for (fast, base) in fills[0].iter().zip(&fills[1]) {
                let arrays = |l: &Loads| {
                    [l.phi(), l.pressure(), l.tau_x(), l.q_w(), l.q_v()].map(|a| a.to_vec())
                };
                assert_eq!(arrays(fast), arrays(base), "{steps} steps, slip {slip}");
                assert_eq!(fast.resultant(0.3), base.resultant(0.3));
                assert_eq!(fast.brush_force(0.3), base.brush_force(0.3));
                assert_eq!(fast.has_tangential(), base.has_tangential());
            }
        }
    }
}

/// The unilateral contact's fast path (its folded kernel's columns and the block
/// factorization run in AVX2 builds) gives the portable build's pressure bit for bit, and its
/// summary to 1e-12 (the deformed edges' positions come from the modal series, whose
/// dispatched kernel fuses its roundings): every preset, its tread layer and a Winkler tread,
/// cold (the block factorization) and warm (the same factors, the walk over prefixes).
#[test]
fn dispatched_unilateral_contact_equals_the_baseline() {
    use flexring::unilateral::SolvePath;
    for preset in Preset::ALL {
        let layer = preset.params();
        let mut winkler = layer;
        winkler.k_t = layer.layer_winkler_equivalent();
        for p in [layer, winkler] {
            let mut runs = vec![];
            for on in [true, false] {
                flexring::simd::set_dispatch(on);
                let mut m = model(&p, 0.0, 120, 100);
                let mut run = vec![];
                for fz in [6000.0, 500.0, 3000.0, 3010.0] {
                    let case = LoadCase {
                        fz_n: fz,
                        load: LoadModel::Unilateral,
                        ..LoadCase::default()
                    };
                    let s = m.solve(&case).unwrap();
                    let u = m.unilateral().unwrap();
                    assert_eq!(u.last_path(), Some(SolvePath::Prefix), "{}", preset.name());
                    run.push((s, u.pressure().to_vec()));
                }
                runs.push(run);
            }
            flexring::simd::set_dispatch(true);
            for ((a, qa), (b, qb)) in runs[0].iter().zip(&runs[1]) {
                let what = format!("{} {} N", preset.name(), b.fz_n);
                assert_eq!(qa, qb, "{what}");
                assert_eq!(a.load_steps, b.load_steps, "{what}");
                assert_eq!(a.patch_half_angle_rad, b.patch_half_angle_rad, "{what}");
                for (x, y) in [
                    (a.rim_lowering_m, b.rim_lowering_m),
                    (a.contact_length_m, b.contact_length_m),
                ] {
                    assert!((x - y).abs() <= 1e-12 * y.abs(), "{what}: {x} vs {y}");
                }
            }
        }
    }
}
