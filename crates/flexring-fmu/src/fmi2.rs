//! The FMI 2.0 co-simulation functions, `extern "C"`, with the names and argument types of
//! `fmi2Functions.h` (the FMI headers that ship with fmpy, `fmpy/c-code/`; `scripts/test.sh`
//! compiles the header cbindgen makes of this file against them).
//!
//! This module holds only the C functions and their C types; the runtime both versions share
//! (the crate's private `runtime`) does the work. Every function checks its pointers and its
//! component (a live FMI 2 instance of this library, looked up in a registry, so a freed,
//! foreign or FMI 3 pointer is refused, not dereferenced), runs inside `catch_unwind` so
//! that no panic crosses the boundary, and reports a failure as `fmi2Error` with the message
//! through the logger callback. Instances share nothing: several may live in one process.

#![allow(non_snake_case, non_camel_case_types)]

use crate::error::{FmuError, Result};
use crate::runtime::{
    self, Component, Logger, deserialize_state, free_state, get_scalars, get_state, get_strings,
    instance_name, kind_of_token, null, serialize_state, set_scalars, set_state, set_strings,
    state_size,
};
use crate::unit::Instance;
use crate::variables::{FmuKind, Value, VarType};
use crate::version::{FmiFunction, FmiVersion};
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::panic::catch_unwind;

/// `fmi2Component`.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`.
pub type fmi2String = *const c_char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Status` (an enum of int size on every platform FMI supports).
pub type fmi2Status = c_int;
/// `fmi2Type`.
pub type fmi2Type = c_int;
/// `fmi2StatusKind`.
pub type fmi2StatusKind = c_int;

const OK: fmi2Status = runtime::OK;
const WARNING: fmi2Status = 1;
const DISCARD: fmi2Status = 2;
const ERROR: fmi2Status = runtime::ERROR;
const CO_SIMULATION: fmi2Type = 1;

/// This module's version, passed to the runtime.
const V: FmiVersion = FmiVersion::V2;

/// Runs `f` on the FMI 2 component `c` ([`runtime::with`]).
fn with(
    c: fmi2Component,
    function: &'static str,
    f: impl FnOnce(&mut Component) -> Result<()>,
) -> fmi2Status {
    runtime::with(V, c, function, f)
}

/// A function this FMU does not provide ([`runtime::unsupported`]).
fn unsupported(c: fmi2Component, function: &'static str, why: &'static str) -> fmi2Status {
    runtime::unsupported(V, c, function, why)
}

/// `fmi2CallbackLogger`.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    /// The logger.
    pub logger: Option<fmi2CallbackLogger>,
    /// Not used (the FMU allocates with Rust's allocator: canNotUseMemoryManagementFunctions).
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Not used.
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Not used (no asynchronous steps).
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    /// Passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: turns the info messages on or off (errors are always logged).
///
/// # Safety
/// `categories` holds `nCategories` C strings (unused).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let _ = (nCategories, categories);
    with(c, "fmi2SetDebugLogging", |comp| {
        comp.logging_on = loggingOn != 0;
        Ok(())
    })
}

/// `fmi2Instantiate`: a co-simulation instance of the FMU whose GUID is `fmuGUID`; null on
/// failure (logged when there is a logger).
///
/// # Safety
/// The strings are NUL-terminated or null; `functions` points to the callbacks or is null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = (fmuResourceLocation, visible);
    let made = catch_unwind(|| {
        // SAFETY: the master passes valid callbacks or null.
        let (logger, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: NUL-terminated or null.
        let name = unsafe { instance_name(instanceName) };
        let mut comp = Component {
            inst: Instance::for_version(FmuKind::Sensor, V),
            name,
            logger: Logger::V2(logger),
            env,
            logging_on: loggingOn != 0,
            strings: Vec::new(),
        };
        let kind = (|| -> Result<FmuKind> {
            if fmuType != CO_SIMULATION {
                return Err(FmuError::Instantiate {
                    function: FmiFunction::Instantiate.name(V),
                    reason: "flexring's FMUs are co-simulation FMUs (fmi2CoSimulation)".into(),
                });
            }
            // SAFETY: NUL-terminated or null.
            unsafe { kind_of_token(V, fmuGUID) }
        })();
        match kind {
            Ok(kind) => {
                comp.inst = Instance::for_version(kind, V);
                comp.log(
                    OK,
                    c"logAll",
                    &format!("instantiated {}", kind.model_identifier()),
                );
                comp.register()
            }
            Err(e) => {
                comp.log(ERROR, c"logStatusError", &e.to_string());
                std::ptr::null_mut()
            }
        }
    });
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is a component of this library or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    Component::free(c, V);
}

/// `fmi2SetupExperiment`: the start time (tolerance and stop time are not used).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let _ = (toleranceDefined, tolerance, stopTimeDefined, stopTime);
    with(c, "fmi2SetupExperiment", |comp| {
        comp.inst.setup_experiment(startTime)
    })
}

/// `fmi2EnterInitializationMode`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with(c, "fmi2EnterInitializationMode", |comp| {
        comp.inst.enter_initialization()
    })
}

/// `fmi2ExitInitializationMode`: builds the model from the parameters and computes the
/// outputs at the start time.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with(c, "fmi2ExitInitializationMode", |comp| {
        comp.inst.exit_initialization()
    })
}

/// `fmi2Terminate`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with(c, "fmi2Terminate", |comp| comp.inst.terminate())
}

/// `fmi2Reset`: back to the instantiated state, every variable at its start value.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with(c, "fmi2Reset", |comp| {
        comp.inst.reset();
        Ok(())
    })
}

/// An FMI 2 Real, Integer or Boolean getter: the value of type `ty` converted by `f`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
unsafe fn get2<T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    ty: VarType,
    f: impl Fn(&Value) -> Option<T>,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_scalars(V, c, function, vr, nvr, value, nvr, |i, r| {
            f(i.get(r, ty)?).ok_or(FmuError::ValueReference {
                vr: r,
                expected: ty.name(V),
                fmu: i.kind().model_identifier(),
            })
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get2(
            c,
            "fmi2GetReal",
            vr,
            nvr,
            value,
            VarType::Real,
            |v| match v {
                Value::Real(x) => Some(*x),
                _ => None,
            },
        )
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get2(
            c,
            "fmi2GetInteger",
            vr,
            nvr,
            value,
            VarType::Integer,
            |v| match v {
                Value::Integer(x) => Some(*x),
                _ => None,
            },
        )
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get2(
            c,
            "fmi2GetBoolean",
            vr,
            nvr,
            value,
            VarType::Boolean,
            |v| match v {
                Value::Boolean(x) => Some(*x as fmi2Boolean),
                _ => None,
            },
        )
    }
}

/// `fmi2GetString`: the strings stay valid until the next call on the component that
/// changes them (`fmi2GetString`, `fmi2SetString`, `fmi2Reset`, `fmi2SetFMUstate`,
/// `fmi2FreeInstance`).
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { get_strings(V, c, "fmi2GetString", vr, nvr, value, nvr) }
}

/// `fmi2SetReal`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(V, c, "fmi2SetReal", vr, nvr, value, nvr, |i, r, x| {
            i.set(r, Value::Real(x))
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(V, c, "fmi2SetInteger", vr, nvr, value, nvr, |i, r, x| {
            i.set(r, Value::Integer(x))
        })
    }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(V, c, "fmi2SetBoolean", vr, nvr, value, nvr, |i, r, x| {
            i.set(r, Value::Boolean(x != 0))
        })
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements; the strings are NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { set_strings(V, c, "fmi2SetString", vr, nvr, value, nvr) }
}

/// `fmi2GetFMUstate`: a copy of the instance (`*FMUstate` reused if it is one).
///
/// # Safety
/// `FMUstate` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with(c, "fmi2GetFMUstate", |comp| {
        get_state(comp, FMUstate, "fmi2GetFMUstate")
    })
}

/// `fmi2SetFMUstate`: the instance becomes the copy.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with(c, "fmi2SetFMUstate", |comp| set_state(comp, FMUstate))
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `FMUstate` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with(c, "fmi2FreeFMUstate", |_| {
        free_state(FMUstate);
        Ok(())
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `size` points to a `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with(c, "fmi2SerializedFMUstateSize", |_| {
        state_size(V, FMUstate, size, "fmi2SerializedFMUstateSize")
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `serializedState` holds `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with(c, "fmi2SerializeFMUstate", |_| {
        serialize_state(
            V,
            FMUstate,
            serializedState as *mut u8,
            size,
            "fmi2SerializeFMUstate",
        )
    })
}

/// `fmi2DeSerializeFMUstate`: a state read back (the unit rebuilt and brought to its time).
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUstate` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with(c, "fmi2DeSerializeFMUstate", |comp| {
        deserialize_state(
            comp,
            serializedState as *const u8,
            size,
            FMUstate,
            "fmi2DeSerializeFMUstate",
        )
    })
}

/// `fmi2GetDirectionalDerivative`: not provided (providesDirectionalDerivative="false").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let _ = (
        vUnknown_ref,
        nUnknown,
        vKnown_ref,
        nKnown,
        dvKnown,
        dvUnknown,
    );
    unsupported(
        c,
        "fmi2GetDirectionalDerivative",
        "providesDirectionalDerivative is false",
    )
}

/// `fmi2SetRealInputDerivatives`: not provided (canInterpolateInputs="false").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    unsupported(
        c,
        "fmi2SetRealInputDerivatives",
        "canInterpolateInputs is false",
    )
}

/// `fmi2GetRealOutputDerivatives`: not provided (maxOutputDerivativeOrder is 0).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        "maxOutputDerivativeOrder is 0",
    )
}

/// `fmi2DoStep`: the inputs held over the step, the outputs at its end.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    with(c, "fmi2DoStep", |comp| {
        comp.inst
            .do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// `fmi2CancelStep`: steps are synchronous; there is nothing to cancel.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsupported(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending")
}

/// `fmi2GetStatus`: not provided (no asynchronous steps).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let _ = (s, value);
    let _ = (WARNING, DISCARD);
    unsupported(c, "fmi2GetStatus", "fmi2DoStep never returns fmi2Pending")
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (2) gives the FMU's time.
///
/// # Safety
/// `value` points to a double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with(c, "fmi2GetRealStatus", |comp| {
        if value.is_null() {
            return Err(null("fmi2GetRealStatus", "value"));
        }
        if s != 2 {
            return Err(FmuError::Unsupported {
                function: "fmi2GetRealStatus",
                why: "only fmi2LastSuccessfulTime is a real status",
            });
        }
        // SAFETY: checked non-null.
        unsafe { *value = comp.inst.time_s() };
        Ok(())
    })
}

/// `fmi2GetIntegerStatus`: not provided.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let _ = (s, value);
    unsupported(
        c,
        "fmi2GetIntegerStatus",
        "FMI 2.0 defines no integer status",
    )
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (3) is false: the FMU never ends a run.
///
/// # Safety
/// `value` points to an int.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with(c, "fmi2GetBooleanStatus", |_| {
        if value.is_null() {
            return Err(null("fmi2GetBooleanStatus", "value"));
        }
        if s != 3 {
            return Err(FmuError::Unsupported {
                function: "fmi2GetBooleanStatus",
                why: "only fmi2Terminated is a boolean status",
            });
        }
        // SAFETY: checked non-null.
        unsafe { *value = 0 };
        Ok(())
    })
}

/// `fmi2GetStringStatus`: not provided.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let _ = (s, value);
    unsupported(
        c,
        "fmi2GetStringStatus",
        "fmi2DoStep never returns fmi2Pending",
    )
}
