//! Tires through the C ABI: a struct filled with the paper's 13 keys only (the tread fields
//! left zero, as a C initialiser leaves them) is the preset with its tread.

use flexring_capi::*;
use std::ptr;

/// Solves `fz` on `p` with the load model `load` through the C functions; the rim lowering.
unsafe fn rim_lowering(p: &FlexringParams, load: FlexringLoadModel, fz: f64) -> f64 {
    unsafe {
        let mut model = ptr::null_mut();
        assert_eq!(
            flexring_model_new(p, 0.0, 120, 0, &mut model),
            FlexringStatus::Ok
        );
        let case = FlexringLoadCase {
            fz_n: fz,
            slip: 0.0,
            load: load as i32,
            patch_half_angle_rad: 0.0,
        };
        let mut s = FlexringSummary::default();
        assert_eq!(flexring_solve(model, &case, &mut s), FlexringStatus::Ok);
        flexring_model_free(model);
        s.rim_lowering_m
    }
}

#[test]
fn a_struct_with_the_papers_13_keys_is_the_preset_with_its_tread() {
    unsafe {
        let mut preset = FlexringParams::default();
        assert_eq!(
            flexring_params_preset(c"int1".as_ptr(), &mut preset),
            FlexringStatus::Ok
        );
        let old = FlexringParams {
            k_t: 0.0,
            e_t: 0.0,
            nu_t: 0.0,
            t_t: 0.0,
            ..preset
        };
        for load in [
            FlexringLoadModel::Distributed,
            FlexringLoadModel::Concentrated,
            FlexringLoadModel::Unilateral,
        ] {
            assert_eq!(
                rim_lowering(&old, load, 1500.0),
                rim_lowering(&preset, load, 1500.0),
                "{load:?}"
            );
        }
    }
}

#[test]
fn the_load_model_codes_are_the_cores() {
    for (c, l) in [
        (
            FlexringLoadModel::Unilateral,
            flexring::LoadModel::Unilateral,
        ),
        (
            FlexringLoadModel::Distributed,
            flexring::LoadModel::Distributed,
        ),
        (
            FlexringLoadModel::Concentrated,
            flexring::LoadModel::Concentrated,
        ),
    ] {
        assert_eq!(c as i32, l.code());
        assert_eq!(flexring::LoadModel::try_from(c as i32).unwrap(), l);
    }
    assert_eq!(
        FlexringLoadModel::Unilateral as i32,
        flexring::LoadModel::DEFAULT.code()
    );
}

/// The C sensor enum is the core's code table (`SensorKind::code`, `TryFrom<i32>`), which
/// the estimator FMU's `sensor` also reads.
#[test]
fn the_c_sensor_codes_are_the_cores() {
    use flexring::sensor::SensorKind;
    for (c, k) in [
        (FlexringSensorKind::Strain, SensorKind::Strain),
        (FlexringSensorKind::Laser, SensorKind::Laser),
        (FlexringSensorKind::Accelerometer, SensorKind::Accelerometer),
    ] {
        assert_eq!(c as i32, k.code());
        assert_eq!(SensorKind::try_from(c as i32).unwrap(), k);
    }
    assert!(SensorKind::try_from(3).is_err());
}
