//! The FMI 3.0 co-simulation functions, `extern "C"`, with the names and types of
//! `fmi3Functions.h` (fmpy's `c-code/`; `scripts/test.sh` compiles the header cbindgen makes
//! of this file against it). The same instances as FMI 2 ([`crate::unit::Instance`]) behind
//! the same guards, the runtime both versions share (the crate's private `runtime`): a
//! live-instance registry, `catch_unwind`, errors as `fmi3Error` with the message through
//! the log callback. This module holds only the C functions and their C types.
//!
//! Provided: instantiation for co-simulation (without event mode or early return), the
//! Float64, Int32, Boolean and String getters and setters (the FMUs' only types; the
//! independent variable `time` reads the FMU's time), initialisation, `fmi3DoStep`,
//! terminate, reset, get/set/free, serialise and deserialise state. Everything else returns
//! `fmi3Error` with a message saying why, and the other two instantiate functions return
//! null: model exchange, scheduled execution, event and configuration mode, clocks,
//! derivatives, dependencies and the types the FMUs do not use.

#![allow(non_snake_case, non_camel_case_types)]

use crate::error::{FmuError, Result};
use crate::runtime::{
    self, Component, Logger, deserialize_state, free_state, get_scalars, get_state, get_strings,
    instance_name, kind_of_token, serialize_state, set_scalars, set_state, set_strings, state_size,
};
use crate::unit::Instance;
use crate::variables::{FmuKind, Value, VarType};
use crate::version::{FmiFunction, FmiVersion};
use std::ffi::{CString, c_char, c_int, c_void};
use std::panic::catch_unwind;

/// `fmi3Instance`.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Int8`.
pub type fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean` (C `bool`).
pub type fmi3Boolean = bool;
/// `fmi3Char`.
pub type fmi3Char = c_char;
/// `fmi3String`.
pub type fmi3String = *const c_char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`.
pub type fmi3Binary = *const u8;
/// `fmi3Clock` (C `bool`).
pub type fmi3Clock = bool;
/// `fmi3Status` (an enum of int size).
pub type fmi3Status = c_int;
/// `fmi3DependencyKind`.
pub type fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier`.
pub type fmi3IntervalQualifier = c_int;
/// `fmi3LogMessageCallback`.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
/// `fmi3IntermediateUpdateCallback` (not used: no intermediate updates).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// `fmi3ClockUpdateCallback` (not used).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` (not used).
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback` (not used).
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

mod unsupported;
pub use crate::variables::time_value_reference;
pub use unsupported::*;

const ERROR: fmi3Status = runtime::ERROR;

/// This module's version, passed to the runtime.
const V: FmiVersion = FmiVersion::V3;

/// Runs `f` on the FMI 3 instance `c` ([`runtime::with`]).
fn with(
    c: fmi3Instance,
    function: &'static str,
    f: impl FnOnce(&mut Component) -> Result<()>,
) -> fmi3Status {
    runtime::with(V, c, function, f)
}

/// A function this FMU does not provide ([`runtime::unsupported`]).
fn unsupported(c: fmi3Instance, function: &'static str, why: &'static str) -> fmi3Status {
    runtime::unsupported(V, c, function, why)
}

/// `fmi3GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`: info messages on or off (errors are always logged).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let _ = (nCategories, categories);
    with(instance, "fmi3SetDebugLogging", |comp| {
        comp.logging_on = loggingOn;
        Ok(())
    })
}

/// `fmi3InstantiateModelExchange`: not provided (co-simulation only); null.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = (
        instanceName,
        instantiationToken,
        resourcePath,
        visible,
        loggingOn,
    );
    refuse(
        instanceEnvironment,
        logMessage,
        "flexring's FMUs are co-simulation FMUs: no model exchange",
    );
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not provided (co-simulation only); null.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3LockPreemptionCallback,
    unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (
        instanceName,
        instantiationToken,
        resourcePath,
        visible,
        loggingOn,
    );
    let _ = (clockUpdate, lockPreemption, unlockPreemption);
    refuse(
        instanceEnvironment,
        logMessage,
        "flexring's FMUs are co-simulation FMUs: no scheduled execution",
    );
    std::ptr::null_mut()
}

/// Logs `message` as an error through `log` before there is an instance.
fn refuse(env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, message: &str) {
    if let Some(log) = log {
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's callback with its environment.
        unsafe { log(env, ERROR, c"logStatusError".as_ptr(), msg.as_ptr()) };
    }
}

/// `fmi3InstantiateCoSimulation`: an instance of the FMU whose instantiation token is
/// `instantiationToken`, without event mode; null on failure (logged).
///
/// # Safety
/// The strings are NUL-terminated or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let _ = (
        resourcePath,
        visible,
        earlyReturnAllowed,
        intermediateUpdate,
    );
    let _ = (
        requiredIntermediateVariables,
        nRequiredIntermediateVariables,
    );
    let made = catch_unwind(|| {
        let kind = (|| -> Result<FmuKind> {
            if eventModeUsed {
                return Err(FmuError::Instantiate {
                    function: FmiFunction::Instantiate.name(V),
                    reason: "flexring's FMUs have no event mode (hasEventMode is false)".into(),
                });
            }
            // SAFETY: NUL-terminated or null.
            unsafe { kind_of_token(V, instantiationToken) }
        })();
        match kind {
            Ok(kind) => {
                Component {
                    inst: Instance::for_version(kind, V),
                    // SAFETY: NUL-terminated or null.
                    name: unsafe { instance_name(instanceName) },
                    logger: Logger::V3(logMessage),
                    env: instanceEnvironment,
                    logging_on: loggingOn,
                    strings: Vec::new(),
                }
                .register()
            }
            Err(e) => {
                refuse(instanceEnvironment, logMessage, &e.to_string());
                std::ptr::null_mut()
            }
        }
    });
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi3FreeInstance`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    Component::free(instance, V);
}

/// `fmi3EnterInitializationMode`: the start time (tolerance and stop time are not used).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let _ = (toleranceDefined, tolerance, stopTimeDefined, stopTime);
    with(instance, "fmi3EnterInitializationMode", |comp| {
        comp.inst.setup_experiment(startTime)?;
        comp.inst.enter_initialization()
    })
}

/// `fmi3ExitInitializationMode`: the model built, the outputs at the start time; the FMU is
/// then in step mode.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    with(instance, "fmi3ExitInitializationMode", |comp| {
        comp.inst.exit_initialization()
    })
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    with(instance, "fmi3Terminate", |comp| comp.inst.terminate())
}

/// `fmi3Reset`: back to the instantiated state.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    with(instance, "fmi3Reset", |comp| {
        comp.inst.reset();
        Ok(())
    })
}

/// `fmi3GetFloat64`; the value reference after the table's is the independent `time`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_scalars(
            V,
            instance,
            "fmi3GetFloat64",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r| {
                if r == time_value_reference(i.kind()) {
                    return Ok(i.time_s());
                }
                match i.get(r, VarType::Real)? {
                    Value::Real(x) => Ok(*x),
                    _ => Ok(f64::NAN),
                }
            },
        )
    }
}

/// `fmi3SetFloat64` (the independent `time` is not settable).
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(
            V,
            instance,
            "fmi3SetFloat64",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r, v| {
                if r == time_value_reference(i.kind()) {
                    return Err(FmuError::NotSettable {
                        name: "time",
                        reason: "the independent variable is set by fmi3DoStep",
                    });
                }
                i.set(r, Value::Real(v))
            },
        )
    }
}

/// `fmi3GetInt32`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_scalars(
            V,
            instance,
            "fmi3GetInt32",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r| match i.get(r, VarType::Integer)? {
                Value::Integer(x) => Ok(*x),
                _ => Ok(0),
            },
        )
    }
}

/// `fmi3SetInt32`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(
            V,
            instance,
            "fmi3SetInt32",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r, v| i.set(r, Value::Integer(v)),
        )
    }
}

/// `fmi3GetBoolean`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_scalars(
            V,
            instance,
            "fmi3GetBoolean",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r| Ok(matches!(i.get(r, VarType::Boolean)?, Value::Boolean(true))),
        )
    }
}

/// `fmi3SetBoolean`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements (C `bool`, 0 or 1).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(
            V,
            instance,
            "fmi3SetBoolean",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |i, r, v| i.set(r, Value::Boolean(v)),
        )
    }
}

/// `fmi3GetString`: the strings stay valid until the next call on the instance that changes
/// them.
///
/// # Safety
/// The arrays hold `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_strings(
            V,
            instance,
            "fmi3GetString",
            valueReferences,
            nValueReferences,
            values,
            nValues,
        )
    }
}

/// `fmi3SetString`.
///
/// # Safety
/// The arrays hold `nValueReferences` elements; the strings are NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_strings(
            V,
            instance,
            "fmi3SetString",
            valueReferences,
            nValueReferences,
            values,
            nValues,
        )
    }
}

/// `fmi3DoStep`: the inputs held over the step, the outputs at its end; never an event, an
/// early return or the end of the simulation.
///
/// # Safety
/// The flag pointers are valid or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    with(instance, "fmi3DoStep", |comp| {
        let result = comp
            .inst
            .do_step(currentCommunicationPoint, communicationStepSize);
        // SAFETY: the caller's flags, when given.
        unsafe {
            for p in [eventHandlingNeeded, terminateSimulation, earlyReturn] {
                if !p.is_null() {
                    *p = false;
                }
            }
            if !lastSuccessfulTime.is_null() {
                *lastSuccessfulTime = comp.inst.time_s();
            }
        }
        result
    })
}

/// `fmi3GetFMUState`: a copy of the instance.
///
/// # Safety
/// `FMUState` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with(instance, "fmi3GetFMUState", |comp| {
        get_state(comp, FMUState, "fmi3GetFMUState")
    })
}

/// `fmi3SetFMUState`: the instance becomes the copy.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    with(instance, "fmi3SetFMUState", |comp| {
        set_state(comp, FMUState)
    })
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// `FMUState` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with(instance, "fmi3FreeFMUState", |_| {
        free_state(FMUState);
        Ok(())
    })
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `size` points to a `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    with(instance, "fmi3SerializedFMUStateSize", |_| {
        state_size(V, FMUState, size, "fmi3SerializedFMUStateSize")
    })
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// `serializedState` holds `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    with(instance, "fmi3SerializeFMUState", |_| {
        serialize_state(V, FMUState, serializedState, size, "fmi3SerializeFMUState")
    })
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUState` points to a state slot.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with(instance, "fmi3DeserializeFMUState", |comp| {
        deserialize_state(
            comp,
            serializedState,
            size,
            FMUState,
            "fmi3DeserializeFMUState",
        )
    })
}
