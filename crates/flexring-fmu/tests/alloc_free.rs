//! A communication step of the sensor FMU does not allocate once the FMU is initialised: at
//! constant inputs (the readings at the new angle), with a new load (a solve) and with a new
//! speed and pressure (the modal basis changed in place, then a solve), through the C
//! functions a master calls (`fmi2SetReal`, `fmi2DoStep`, `fmi2GetReal`); and under a slip
//! angle (the lateral brush solved, or re-planned in place). Counted by a per-thread global
//! allocator. (The estimator FMU keeps its inputs for a serialised state,
//! so its steps allocate as that history grows; see `unit::MAX_HISTORY_STEPS`.)

use flexring_fmu::FmuKind;
use flexring_fmu::fmi2::*;
use flexring_fmu::variables::value_reference;
use flexring_testkit::{Counting, allocations};
use std::ffi::CString;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_sensor_fmu_step_does_not_allocate() {
    run(false);
}

#[test]
fn a_sensor_fmu_step_under_a_slip_angle_does_not_allocate() {
    run(true);
}

fn run(lateral: bool) {
    let kind = FmuKind::Sensor;
    let guid = CString::new(kind.guid()).unwrap();
    // SAFETY: valid strings, no callbacks.
    let c = unsafe {
        fmi2Instantiate(
            c"a".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
    assert_eq!(fmi2EnterInitializationMode(c), 0);
    assert_eq!(fmi2ExitInitializationMode(c), 0);
    let vr = |n: &str| value_reference(kind, n).unwrap();
    let inputs = [
        vr("fz_n"),
        vr("speed_kmh"),
        vr("p0_pa"),
        vr("slip_angle_rad"),
    ];
    let outputs = [
        vr("strain"),
        vr("a_r_mps2"),
        vr("a_t_mps2"),
        vr("fx_n"),
        vr("fy_n"),
        vr("a_y_mps2"),
    ];
    let mut out = [0.0; 6];
    let h = 1e-4;
    let mut k = 0;
    let mut step = |fz: f64, speed: f64, p0: f64| {
        // Under a slip angle, a new one every step too.
        let alpha = if lateral { 0.02 + 1e-4 * k as f64 } else { 0.0 };
        let v = [fz, speed, p0, alpha];
        // SAFETY: arrays of the lengths given.
        unsafe {
            assert_eq!(fmi2SetReal(c, inputs.as_ptr(), 4, v.as_ptr()), 0);
            assert_eq!(fmi2DoStep(c, k as f64 * h, h, 1), 0);
            assert_eq!(fmi2GetReal(c, outputs.as_ptr(), 6, out.as_mut_ptr()), 0);
        }
        k += 1;
    };
    // A first step of each kind, then count.
    step(3000.0, 60.0, 1.2e5);
    step(3100.0, 61.0, 1.3e5);
    let n = allocations(|| {
        for _ in 0..5 {
            step(3100.0, 61.0, 1.3e5);
        }
    });
    assert_eq!(n, 0, "constant inputs");
    let n = allocations(|| {
        for j in 0..5 {
            step(3000.0 + 10.0 * j as f64, 61.0, 1.3e5);
        }
    });
    assert_eq!(n, 0, "a new load every step");
    let n = allocations(|| {
        for j in 0..5 {
            step(3000.0, 60.0 + j as f64, 1.2e5 + 1e3 * j as f64);
        }
    });
    assert_eq!(n, 0, "a new speed and pressure every step");
    assert!(out.iter().all(|v| v.is_finite()));
    assert_eq!(
        out[4] < 0.0,
        lateral,
        "Fy {} (ISO: α > 0 gives Fy < 0)",
        out[4]
    );
    assert_eq!(fmi2Terminate(c), 0);
    // SAFETY: a live component, freed once.
    unsafe { fmi2FreeInstance(c) };
}
