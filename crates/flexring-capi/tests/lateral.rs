//! #27 through the C ABI: `flexring_lateral` on the last solve gives what `simulate
//! --slip-angle-rad` gives (the core's `LateralContact::of_solved`), u and θ at the caller's
//! angles, and refuses a model not solved, a concentrated load and a bad slip angle.

use flexring::{LoadCase, Model, ModelConfig, Params, Preset};
use flexring_capi::*;
use std::ptr;

#[test]
fn the_lateral_brush_through_the_abi() {
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let mut m = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_model_new(&p, 0.0, 0, 0, &mut m) },
        FlexringStatus::Ok
    );
    let mut out = FlexringLateral::default();
    // Not solved yet.
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    let case = FlexringLoadCase {
        fz_n: 2500.0,
        slip: 0.01,
        load: 0,
        patch_half_angle_rad: 0.0,
    };
    assert_eq!(
        unsafe { flexring_solve(m, &case, ptr::null_mut()) },
        FlexringStatus::Ok
    );
    let phi = [-0.2, 0.0, 0.1];
    let (mut u, mut t) = ([0.0; 3], [0.0; 3]);
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                phi.as_ptr(),
                3,
                u.as_mut_ptr(),
                t.as_mut_ptr(),
                &mut out,
            )
        },
        FlexringStatus::Ok
    );
    // The core's, on the same case.
    let tire = Params::preset(Preset::Int1);
    let mut model = Model::new(&tire, ModelConfig::converged(&tire, 0.0)).unwrap();
    let s = model
        .solve(&LoadCase {
            fz_n: 2500.0,
            slip: 0.01,
            ..LoadCase::default()
        })
        .unwrap();
    let (mut brush, l) = flexring::lateral::LateralContact::of_solved(&model, &s, 0.03).unwrap();
    assert_eq!(out.fy_n, l.fy_n);
    assert_eq!(out.mz_nm, l.mz_nm);
    assert_eq!(
        out.cornering_stiffness_n_per_rad,
        l.cornering_stiffness_n_per_rad
    );
    assert!(out.fy_n < 0.0 && out.mz_nm > 0.0);
    let (mut u2, mut t2) = ([0.0; 3], [0.0; 3]);
    brush.respond(&phi, &mut u2, &mut t2).unwrap();
    assert_eq!(u, u2);
    assert_eq!(t, t2);
    // A bad slip angle, a null buffer.
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                2.0,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    assert_ne!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                3,
                u.as_mut_ptr(),
                t.as_mut_ptr(),
                &mut out,
            )
        },
        FlexringStatus::Ok
    );
    unsafe { flexring_model_free(m) };
}

#[test]
fn a_concentrated_load_has_no_lateral_brush() {
    let p = FlexringParams::from(Params::preset(Preset::Table2));
    let mut m = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_model_new(&p, 0.0, 30, 100, &mut m) },
        FlexringStatus::Ok
    );
    let case = FlexringLoadCase {
        fz_n: 3000.0,
        slip: 0.0,
        load: flexring::LoadModel::Concentrated.code(),
        patch_half_angle_rad: 0.0,
    };
    assert_eq!(
        unsafe { flexring_solve(m, &case, ptr::null_mut()) },
        FlexringStatus::Ok
    );
    let mut out = FlexringLateral::default();
    assert_eq!(
        unsafe {
            flexring_lateral(
                m,
                0.03,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                &mut out,
            )
        },
        FlexringStatus::InvalidArgument
    );
    unsafe { flexring_model_free(m) };
}
