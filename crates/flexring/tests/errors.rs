//! Every class of invalid input gives its named error, never a panic.

mod common;

use common::*;
use flexring::response::GridEvaluator;
use flexring::{Error, LoadCase, Model, ModelConfig, Params, PatchSpec, Preset};

fn param_error(key: &str, value: f64) -> Error {
    let mut p = table2();
    p.set(key, value).unwrap();
    Model::new(&p, ModelConfig::default()).unwrap_err()
}

#[test]
fn non_finite_parameters_name_the_key() {
    for key in flexring::params::KEYS {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            if key == "k_t" && bad == f64::INFINITY {
                continue; // a rigid tread, tested below
            }
            match param_error(key, bad) {
                Error::InvalidParameter { name, .. } => assert_eq!(name, key),
                e => panic!("{key}: {e}"),
            }
        }
    }
}

#[test]
fn an_infinite_tread_stiffness_is_a_rigid_tread() {
    let mut p = table2();
    p.k_t = f64::INFINITY;
    assert!(p.validate().is_ok());
    assert_eq!(p.tread(), flexring::Tread::Winkler(f64::INFINITY));
    // Zero is no Winkler tread: the tread is the layer.
    p.k_t = 0.0;
    assert!(p.validate().is_ok());
    assert!(matches!(p.tread(), flexring::Tread::Layer { .. }));
    p.k_t = -1.0;
    assert!(matches!(
        p.validate(),
        Err(Error::InvalidParameter { name: "k_t", .. })
    ));
}

#[test]
fn the_tread_layer_has_its_own_rules() {
    for (key, bad) in [("nu_t", 0.5), ("nu_t", 0.0), ("e_t", 0.0), ("t_t", 0.0)] {
        let mut p = table2();
        p.set(key, bad).unwrap();
        match p.validate() {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, key, "{key}={bad}"),
            other => panic!("{key}={bad}: {other:?}"),
        }
    }
}

#[test]
fn negative_parameters_are_rejected() {
    for key in flexring::params::KEYS {
        match param_error(key, -1.0) {
            Error::InvalidParameter { name, value, .. } => {
                assert_eq!(name, key);
                assert_eq!(value, -1.0);
            }
            e => panic!("{key}: {e}"),
        }
    }
}

#[test]
fn zero_stiffness_and_geometry_are_rejected() {
    for key in [
        "b", "h", "ei", "radius", "rho_a", "k_w", "k_v", "k_x", "mu_s",
    ] {
        assert!(
            matches!(param_error(key, 0.0), Error::InvalidParameter { name, .. } if name == key),
            "{key}"
        );
    }
    // Zero damping and zero pressure are physical.
    let mut p = table2();
    p.p0 = 0.0;
    p.c_w = 0.0;
    assert!(p.validate().is_ok());
}

#[test]
fn physically_impossible_combinations_are_rejected() {
    let mut p = table2();
    p.mu_d = 1.2; // above mu_s = 1.0
    assert!(matches!(
        p.validate(),
        Err(Error::InvalidParameter { name: "mu_d", .. })
    ));
    let mut p = table2();
    p.h = 0.5; // thicker than the radius
    assert!(matches!(
        p.validate(),
        Err(Error::InvalidParameter { name: "h", .. })
    ));
}

#[test]
fn unknown_keys_and_presets() {
    let mut p = table2();
    let e = p.set("k_z", 1.0).unwrap_err();
    assert!(matches!(&e, Error::UnknownKey { key, .. } if key == "k_z"));
    assert!(
        e.to_string().contains("k_w"),
        "the message lists the known keys: {e}"
    );
    assert!(matches!(p.get("stiffness"), Err(Error::UnknownKey { .. })));
    assert!(matches!(
        Preset::from_name("table9"),
        Err(Error::UnknownPreset { .. })
    ));
    assert_eq!(Preset::from_name("INT2").unwrap(), Preset::Int2);
}

#[test]
fn bad_configuration_is_rejected() {
    let p = table2();
    let cfg = |speed_kmh, modes, load_steps| ModelConfig {
        speed_kmh,
        modes,
        load_steps,
    };
    for (c, key) in [
        (cfg(-1.0, 30, 100), "speed_kmh"),
        (cfg(f64::NAN, 30, 100), "speed_kmh"),
        (cfg(0.0, 0, 100), "modes"),
        (cfg(0.0, 1_000_000, 100), "modes"),
        (cfg(0.0, 30, 0), "load_steps"),
    ] {
        match Model::new(&p, c) {
            Err(Error::InvalidInput { name, .. }) => assert_eq!(name, key),
            other => panic!("{key}: {other:?}"),
        }
    }
    assert!(matches!(
        GridEvaluator::new(0),
        Err(Error::InvalidInput { name: "points", .. })
    ));
}

#[test]
fn bad_load_cases_are_rejected() {
    let mut m = model(&table2(), 0.0, 30, 100);
    // The paper's model: the one that takes a given patch.
    let base = LoadCase {
        load: flexring::LoadModel::Distributed,
        ..LoadCase::default()
    };
    let cases = [
        (LoadCase { fz_n: 0.0, ..base }, "fz_n"),
        (
            LoadCase {
                fz_n: -10.0,
                ..base
            },
            "fz_n",
        ),
        (
            LoadCase {
                fz_n: f64::NAN,
                ..base
            },
            "fz_n",
        ),
        (LoadCase { slip: 1.5, ..base }, "slip"),
        (
            LoadCase {
                slip: f64::INFINITY,
                ..base
            },
            "slip",
        ),
        (
            LoadCase {
                patch: PatchSpec::HalfAngle(0.0),
                ..base
            },
            "patch_half_angle_rad",
        ),
        (
            LoadCase {
                patch: PatchSpec::HalfAngle(1.6),
                ..base
            },
            "patch_half_angle_rad",
        ),
        (
            LoadCase {
                patch: PatchSpec::HalfAngle(f64::NAN),
                ..base
            },
            "patch_half_angle_rad",
        ),
        (
            LoadCase {
                patch: PatchSpec::Length(0.7),
                ..base
            },
            "patch_length_m",
        ),
        (
            LoadCase {
                patch: PatchSpec::Length(-0.1),
                ..base
            },
            "patch_length_m",
        ),
    ];
    for (case, key) in cases {
        match m.solve(&case) {
            Err(Error::InvalidInput { name, .. }) => assert_eq!(name, key),
            other => panic!("{key}: {other:?}"),
        }
    }
}

#[test]
fn impossible_patch_is_reported() {
    let mut m = model(&table2(), 0.0, 30, 100);
    let e = m
        .solve(&LoadCase {
            fz_n: 1e6,
            ..LoadCase::default()
        })
        .unwrap_err();
    assert!(matches!(e, Error::PatchNotFound { .. }), "{e}");
    // Beyond the load's rule (flexring::rules::FZ_N), refused before the patch solve.
    let e = m
        .solve(&LoadCase {
            fz_n: 1e9,
            ..LoadCase::default()
        })
        .unwrap_err();
    assert!(matches!(e, Error::InvalidInput { name: "fz_n", .. }), "{e}");
}

#[test]
fn wrong_buffer_lengths_are_reported() {
    let mut m = model(&table2(), 0.0, 30, 100);
    m.solve(&LoadCase::default()).unwrap();
    let phi = [0.0, 0.1, 0.2];
    let (mut w, mut v, mut e) = ([0.0; 3], [0.0; 2], [0.0; 3]);
    assert!(matches!(
        m.response().evaluate(&phi, 0.0, &mut w, &mut v, &mut e),
        Err(Error::BufferLength {
            name: "v",
            expected: 3,
            got: 2
        })
    ));
    let mut grid = GridEvaluator::new(8).unwrap();
    assert!(matches!(
        grid.evaluate(m.response(), 0.0, &mut w, &mut [0.0; 3], &mut e),
        Err(Error::BufferLength { name: "w", .. })
    ));
    // A response built for other loads refuses a projection it has no scratch for.
    let mut r = flexring::response::ModalResponse::new(m.basis(), 10);
    assert!(matches!(
        r.project(m.basis(), m.loads()),
        Err(Error::BufferLength { .. })
    ));
}

#[test]
fn presets_are_valid_and_round_trip_by_key() {
    for preset in Preset::ALL {
        let p = Params::preset(preset);
        p.validate().unwrap();
        let mut q = Params::preset(Preset::Table2);
        for (k, v) in p.values() {
            q.set(k, v).unwrap();
            assert_eq!(q.get(k).unwrap().to_bits(), v.to_bits());
        }
        assert_eq!(p, q);
    }
}

/// No infinity leaves as a result (#24, item 14): modal coefficients that overflow and a
/// quantisation that overflows are errors naming the output.
#[test]
fn outputs_that_overflow_are_errors_naming_them() {
    use flexring::modes::ModalBasis;
    for (key, value, output) in [
        ("ei", 1e300, "k_n_n_per_m2"),
        ("b", 1e300, "k_n_n_per_m2"),
        ("rho_a", 1e-300, "natural_frequency_hz"),
    ] {
        let mut p = Preset::Table2.params();
        p.set(key, value).unwrap();
        match ModalBasis::new(&p, 0.0, 30) {
            Err(Error::NonFinite { name, value, .. }) => {
                assert_eq!(name, output, "{key}");
                assert!(!value.is_finite());
            }
            other => panic!("{key} = {value}: {other:?}"),
        }
    }
    let mut s = vec![1e-3, -2e-3];
    let e = flexring::sensor::quantize(&mut s, 1e-320).unwrap_err();
    assert!(matches!(e, Error::NonFinite { name: "signal", .. }), "{e}");
    let mut s = vec![1e-3, -2e-3];
    flexring::sensor::quantize(&mut s, 1e-6).unwrap();
}

/// A deflection outside the linear ring theory is an error, not a result (#24, item 15):
/// the concentrated load at 150 kN lowered the rim by 0.96 m on a 0.3 m radius.
#[test]
fn a_rim_lowering_beyond_a_quarter_of_the_radius_is_an_error() {
    use flexring::LoadModel;
    let p = table2();
    for load in [LoadModel::Concentrated, LoadModel::Distributed] {
        let mut m = Model::new(&p, ModelConfig::default()).unwrap();
        let case = |fz_n| LoadCase {
            fz_n,
            slip: 0.0,
            load,
            patch: PatchSpec::Geometric,
        };
        match m.solve(&case(150_000.0)) {
            Err(Error::BeyondLinearRange {
                rim_lowering_m,
                radius_m,
                limit,
            }) => {
                assert!(rim_lowering_m > limit * radius_m, "{load:?}");
                assert_eq!(limit, flexring::config::MAX_RIM_LOWERING_OVER_RADIUS);
            }
            other => panic!("{load:?}: {other:?}"),
        }
        // The model stays usable, and a rated load is within the range.
        let s = m.solve(&case(3000.0)).unwrap();
        assert!(s.rim_lowering_m < 0.1 * p.radius, "{load:?}: {s:?}");
    }
}

/// A planned record is bounded by config::MAX_RECORD_SAMPLES (#24, item 6: `signal` held
/// 50 million samples at about 170 bytes each).
#[test]
fn a_record_beyond_its_sample_cap_is_refused_naming_the_samples() {
    use flexring::sensor::{Sampling, SensorKind, SensorPlan};
    let p = table2();
    let mut s = Sampling::new(&p, 1e6);
    s.revolutions = 1000.0;
    let e = SensorPlan::new(&p, 60.0, 30, SensorKind::Strain, &s).unwrap_err();
    match e {
        Error::InvalidInput { name, value, .. } => {
            assert_eq!(name, "samples");
            assert!(value > flexring::config::MAX_RECORD_SAMPLES as f64);
        }
        other => panic!("{other:?}"),
    }
    let mut s = Sampling::new(&p, 10_000.0);
    s.revolutions = 10.0;
    assert!(SensorPlan::new(&p, 60.0, 30, SensorKind::Strain, &s).is_ok());
}
