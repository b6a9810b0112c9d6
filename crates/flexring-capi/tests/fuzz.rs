//! Property-based fuzzing of the C ABI with random argument values (seeded proptest): no
//! call panics (the `Internal` status), and a call that succeeds gives finite numbers.

use flexring_capi::*;
use proptest::prelude::*;
use std::ptr;

/// A value that is often ordinary and sometimes hostile.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -3.0f64..3.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1.0),
        1 => Just(0.0),
        1 => Just(1e-170),
        1 => Just(1e300),
    ]
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("FLEXRING_FUZZ_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(64),
        rng_seed: proptest::test_runner::RngSeed::Fixed(15),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Random parameter scalings (10^x of each INT1 value, or a hostile value), speeds and
    /// load cases, through model_new and solve.
    #[test]
    fn model_and_solve_with_random_arguments(
        scale in proptest::collection::vec(value(), 14),
        speed in value(),
        fz in value(),
        slip in value(),
        load in -2i32..5,
        patch in value(),
        modes in 0u32..64,
    ) {
        let mut p = FlexringParams::from(flexring::Params::preset(flexring::Preset::Int1));
        let fields: [&mut f64; 14] = [
            &mut p.b, &mut p.h, &mut p.ei, &mut p.radius, &mut p.rho_a, &mut p.k_w, &mut p.k_v,
            &mut p.c_w, &mut p.c_v, &mut p.k_x, &mut p.p0, &mut p.mu_s, &mut p.mu_d, &mut p.k_t,
        ];
        for (f, s) in fields.into_iter().zip(&scale) {
            // An ordinary draw scales by 10^s; a hostile one replaces the value.
            *f = if (-3.0..3.0).contains(s) && *s != -1.0 && *s != 0.0 { *f * 10f64.powf(*s) } else { *s };
        }
        let mut m: *mut FlexringModel = ptr::null_mut();
        let st = unsafe { flexring_model_new(&p, 10.0 * speed.abs(), modes, 50, &mut m) };
        prop_assert_ne!(st, FlexringStatus::Internal);
        if st != FlexringStatus::Ok {
            prop_assert!(m.is_null());
            return Ok(());
        }
        let case = FlexringLoadCase {
            fz_n: 1000.0 * fz,
            slip: 0.1 * slip,
            load,
            patch_half_angle_rad: 0.1 * patch,
        };
        let mut s = FlexringSummary::default();
        let st = unsafe { flexring_solve(m, &case, &mut s) };
        prop_assert_ne!(st, FlexringStatus::Internal);
        if st == FlexringStatus::Ok {
            for v in [s.fz_n, s.fx_n, s.rim_lowering_m, s.contact_length_m, s.patch_half_angle_rad] {
                prop_assert!(v.is_finite(), "{s:?}");
            }
            let (mut w, mut v, mut e) = (0.0, 0.0, 0.0);
            let phi = 0.1;
            let st = unsafe { flexring_evaluate(m, &phi, 1, -0.005, &mut w, &mut v, &mut e) };
            prop_assert_ne!(st, FlexringStatus::Internal);
            if st == FlexringStatus::Ok {
                prop_assert!(w.is_finite() && v.is_finite() && e.is_finite());
            }
        }
        unsafe { flexring_model_free(m) };
    }

    /// Random stream arguments and samples.
    #[test]
    fn stream_with_random_arguments(
        fs in value(),
        speed in value(),
        kind in -1i32..4,
        samples in proptest::collection::vec(value(), 0..400),
    ) {
        let p = FlexringParams::from(flexring::Params::preset(flexring::Preset::Int1));
        let mut st: *mut FlexringStream = ptr::null_mut();
        let s = unsafe {
            flexring_stream_new(&p, kind, 2000.0 * fs.abs(), 30.0 * speed, 30, 30, 0, 0.0, 0.0, &mut st)
        };
        prop_assert_ne!(s, FlexringStatus::Internal);
        if s != FlexringStatus::Ok {
            return Ok(());
        }
        let mut out = [FlexringRevolution::default(); 4];
        let mut n = 0usize;
        let y: Vec<f64> = samples.iter().map(|v| 1e-4 * v).collect();
        let s = unsafe { flexring_stream_push(st, y.as_ptr(), y.len(), out.as_mut_ptr(), 4, &mut n) };
        prop_assert_ne!(s, FlexringStatus::Internal);
        let s = unsafe { flexring_stream_finish(st, out.as_mut_ptr(), 4, &mut n) };
        prop_assert_ne!(s, FlexringStatus::Internal);
        for r in &out[..n] {
            if r.status == FlexringStatus::Ok {
                prop_assert!(r.estimate.fz_n.is_finite());
            }
        }
        unsafe { flexring_stream_free(st) };
    }
}
