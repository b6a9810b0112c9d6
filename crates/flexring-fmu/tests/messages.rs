//! The messages name the caller's FMI version: an FMI 3 instance logs `fmi3Terminate` where an
//! FMI 2 one logs `fmi2Terminate`, and never an FMI 2 function; the FMI 2 messages are as they
//! were. Through the FMI 3 C functions with a log callback (FMI 2's logger is variadic, which
//! stable Rust cannot define), and through the Rust instances of both versions.

use flexring_fmu::fmi3::*;
use flexring_fmu::variables::value_reference;
use flexring_fmu::version::{FmiFunction, FmiVersion};
use flexring_fmu::{FmuKind, Instance, Value, state};
use std::ffi::{CStr, CString, c_char, c_int, c_void};

/// The log callback: appends the message to the `Vec<String>` the environment points to.
unsafe extern "C" fn collect(
    env: *mut c_void,
    status: c_int,
    _: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the environment is the test's Vec; the message is NUL-terminated.
    let (messages, msg) = unsafe { (&mut *(env as *mut Vec<String>), CStr::from_ptr(msg)) };
    messages.push(format!("{status} {}", msg.to_string_lossy()));
}

/// An FMI 3 co-simulation instance of `kind` logging into `messages` (null when refused).
fn instantiate(token: &str, event_mode: bool, messages: &mut Vec<String>) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    // SAFETY: valid strings; the environment outlives the instance.
    unsafe {
        fmi3InstantiateCoSimulation(
            c"m3".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            event_mode,
            false,
            std::ptr::null(),
            0,
            messages as *mut Vec<String> as *mut c_void,
            Some(collect),
            None,
        )
    }
}

/// `fmi3DoStep` without the flags.
fn step(c: fmi3Instance, t: f64, h: f64) -> fmi3Status {
    let null = std::ptr::null_mut();
    // SAFETY: null flag pointers are allowed.
    unsafe { fmi3DoStep(c, t, h, true, null, null, null, std::ptr::null_mut()) }
}

/// Asserts the last message holds `text` and that no message names an FMI 2 function.
fn last_says(messages: &[String], text: &str) {
    let last = messages.last().expect("a message");
    assert!(last.starts_with("3 "), "{last}");
    assert!(last.contains(text), "{last:?} lacks {text:?}");
    for m in messages {
        assert!(!m.contains("fmi2"), "an FMI 3 caller reads {m:?}");
    }
}

#[test]
fn an_fmi3_caller_reads_fmi3_names() {
    let mut messages = Vec::new();
    let sensor = FmuKind::Sensor.guid();
    assert!(instantiate(&sensor, true, &mut messages).is_null());
    last_says(
        &messages,
        "fmi3InstantiateCoSimulation: flexring's FMUs have no event mode",
    );
    assert!(instantiate("{nope}", false, &mut messages).is_null());
    last_says(
        &messages,
        "fmi3InstantiateCoSimulation: instantiation token {nope}",
    );

    let c = instantiate(&sensor, false, &mut messages);
    assert!(!c.is_null());
    assert_eq!(fmi3ExitInitializationMode(c), 3);
    last_says(
        &messages,
        "fmi3ExitInitializationMode: fmi3ExitInitializationMode is not allowed before \
         initialisation",
    );
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        0
    );
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        3
    );
    last_says(
        &messages,
        "fmi3EnterInitializationMode is not allowed in initialisation mode",
    );
    assert_eq!(fmi3ExitInitializationMode(c), 0);
    let k_w = [value_reference(FmuKind::Sensor, "k_w").unwrap()];
    // SAFETY: one value reference, one value.
    let set = unsafe { fmi3SetFloat64(c, k_w.as_ptr(), 1, [7e5].as_ptr(), 1) };
    assert_eq!(set, 3);
    last_says(
        &messages,
        "k_w: a fixed parameter is set before fmi3ExitInitializationMode",
    );
    assert_eq!(step(c, 0.5, 1e-4), 3);
    last_says(
        &messages,
        "fmi3DoStep: fmi3DoStep at t = 0.5 s, step 0.0001 s: the communication",
    );

    // States: a foreign pointer, bytes that are no state.
    assert_eq!(fmi3SetFMUState(c, 8 as fmi3FMUState), 3);
    last_says(
        &messages,
        "fmi3SetFMUState: fmi3DeserializeFMUState: not a state of this FMU",
    );
    let mut slot: fmi3FMUState = std::ptr::null_mut();
    let junk = [0u8; 16];
    // SAFETY: a buffer of 16 bytes, a valid slot.
    let read = unsafe { fmi3DeserializeFMUState(c, junk.as_ptr(), junk.len(), &mut slot) };
    assert_eq!(read, 3);
    last_says(
        &messages,
        "fmi3DeserializeFMUState: not a flexring FMU state",
    );

    assert_eq!(fmi3Terminate(c), 0);
    assert_eq!(fmi3Terminate(c), 3);
    last_says(
        &messages,
        "fmi3Terminate: fmi3Terminate is not allowed after fmi3Terminate",
    );
    assert_eq!(step(c, 0.0, 1e-4), 3);
    last_says(&messages, "fmi3DoStep is not allowed after fmi3Terminate");
    // The functions the FMU does not provide (made by one macro) say why.
    assert_eq!(fmi3EnterEventMode(c), 3);
    last_says(
        &messages,
        "fmi3EnterEventMode: fmi3EnterEventMode is not supported by this FMU (the FMU has no \
         event mode (hasEventMode is false))",
    );
    let mut f32s = [0f32];
    assert_eq!(fmi3GetFloat32(c, k_w.as_ptr(), 1, f32s.as_mut_ptr(), 1), 3);
    last_says(
        &messages,
        "fmi3GetFloat32 is not supported by this FMU (the FMU has no variable",
    );
    assert_eq!(fmi3SetTime(c, 1.0), 3);
    last_says(
        &messages,
        "fmi3SetTime is not supported by this FMU (the FMU is co-simulation only)",
    );
    // Reset keeps the version.
    assert_eq!(fmi3Reset(c), 0);
    assert_eq!(fmi3Terminate(c), 3);
    last_says(
        &messages,
        "fmi3Terminate is not allowed before initialisation",
    );
    fmi3FreeInstance(c);

    // The estimator: a failed step asks for fmi3Reset.
    let c = instantiate(&FmuKind::Estimator.guid(), false, &mut messages);
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        0
    );
    assert_eq!(fmi3ExitInitializationMode(c), 0);
    assert_eq!(step(c, 0.0, 1e-4), 0);
    assert_eq!(step(c, 1e-4, 2e-4), 3);
    last_says(
        &messages,
        "fmi3DoStep at t = 0.0001 s, step 0.0002 s: the estimator samples",
    );
    assert_eq!(step(c, 1e-4, 1e-4), 3);
    last_says(&messages, "after a failed step (call fmi3Reset)");
    fmi3FreeInstance(c);
}

/// The message of the error of `f` on a fresh sensor instance of `version`.
fn refused(
    version: FmiVersion,
    f: impl FnOnce(&mut Instance) -> flexring_fmu::Result<()>,
) -> String {
    let mut i = Instance::for_version(FmuKind::Sensor, version);
    f(&mut i).unwrap_err().to_string()
}

#[test]
fn the_rust_instances_speak_their_version_and_fmi2s_messages_are_unchanged() {
    let terminate_twice = |i: &mut Instance| {
        i.setup_experiment(0.0)?;
        i.enter_initialization()?;
        i.exit_initialization()?;
        i.terminate()?;
        i.terminate()
    };
    assert_eq!(
        refused(FmiVersion::V2, terminate_twice),
        "fmi2Terminate is not allowed after fmi2Terminate"
    );
    assert_eq!(
        refused(FmiVersion::V3, terminate_twice),
        "fmi3Terminate is not allowed after fmi3Terminate"
    );
    // Instance::new is FMI 2's.
    assert_eq!(Instance::new(FmuKind::Sensor).version(), FmiVersion::V2);
    let late_parameter = |i: &mut Instance| {
        i.setup_experiment(0.0)?;
        i.enter_initialization()?;
        i.exit_initialization()?;
        i.set(
            value_reference(FmuKind::Sensor, "k_w").unwrap(),
            Value::Real(7e5),
        )
    };
    assert_eq!(
        refused(FmiVersion::V2, late_parameter),
        "k_w: a fixed parameter is set before fmi2ExitInitializationMode"
    );
    assert_eq!(
        refused(FmiVersion::V3, late_parameter),
        "k_w: a fixed parameter is set before fmi3ExitInitializationMode"
    );
    let setup_twice = |i: &mut Instance| {
        i.setup_experiment(0.0)?;
        i.enter_initialization()?;
        i.setup_experiment(0.0)
    };
    assert_eq!(
        refused(FmiVersion::V2, setup_twice),
        "fmi2SetupExperiment is not allowed in initialisation mode"
    );
    // FMI 3 sets the start time in fmi3EnterInitializationMode.
    assert_eq!(
        refused(FmiVersion::V3, setup_twice),
        "fmi3EnterInitializationMode is not allowed in initialisation mode"
    );
    // States read back: FMI 2's reader by default, each version's by deserialize_for.
    assert_eq!(
        state::deserialize(b"nothing").unwrap_err().to_string(),
        "fmi2DeSerializeFMUstate: the state ends early"
    );
    for v in FmiVersion::ALL {
        let e = state::deserialize_for(b"nothing", v)
            .unwrap_err()
            .to_string();
        let want = FmiFunction::DeserializeFmuState.name(v);
        assert_eq!(e, format!("{want}: the state ends early"));
        // A state read back speaks the version it was read for.
        let i = Instance::initialised(FmuKind::Sensor, &[]).unwrap();
        let back = state::deserialize_for(&state::serialize(&i).unwrap(), v).unwrap();
        assert_eq!(back.version(), v);
    }
    // An estimator too long to serialise names the state functions of its version.
    for v in FmiVersion::ALL {
        let mut i = Instance::for_version(FmuKind::Estimator, v);
        i.setup_experiment(0.0).unwrap();
        i.enter_initialization().unwrap();
        i.exit_initialization().unwrap();
        i.limit_history(1);
        for k in 0..2 {
            i.do_step(k as f64 * 1e-4, 1e-4).unwrap();
        }
        let e = state::serialize(&i).unwrap_err().to_string();
        let other = match v {
            FmiVersion::V2 => "fmi3",
            FmiVersion::V3 => "fmi2",
        };
        assert!(e.contains(FmiFunction::GetFmuState.name(v)), "{e}");
        assert!(!e.contains(other), "{e}");
    }
}

/// A getter of the wrong type names the type as the caller's version does: FMI 3's
/// `Float64` and `Int32`, FMI 2's `Real` and `Integer`.
#[test]
fn a_wrong_type_is_named_in_the_callers_version() {
    use flexring_fmu::VarType;
    let vr = value_reference(FmuKind::Sensor, "modes").unwrap();
    for (version, real, integer) in [
        (FmiVersion::V2, "no Real variable", "Integer"),
        (FmiVersion::V3, "no Float64 variable", "Int32"),
    ] {
        let i = Instance::for_version(FmuKind::Sensor, version);
        let e = i.get(vr, VarType::Real).unwrap_err().to_string();
        assert!(e.contains(real), "{e}");
        assert!(i.get(vr, VarType::Integer).is_ok());
        let fz = value_reference(FmuKind::Sensor, "fz_n").unwrap();
        let e = i.get(fz, VarType::Integer).unwrap_err().to_string();
        assert!(e.contains(integer), "{e}");
    }
}
