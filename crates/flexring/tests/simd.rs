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
