//! The FMI 2.0 co-simulation functions, `extern "C"`, with the names and argument types of
//! `fmi2Functions.h` (the FMI headers that ship with fmpy, `fmpy/c-code/`; `scripts/test.sh`
//! compiles the header cbindgen makes of this file against them).
//!
//! Every function checks its pointers and its component (a live instance of this library,
//! looked up in a registry, so a freed or foreign pointer is refused, not dereferenced),
//! runs inside `catch_unwind` so that no panic crosses the boundary, and reports a failure
//! as `fmi2Error` with the message through the logger callback. Instances share nothing:
//! several may live in one process.

#![allow(non_snake_case, non_camel_case_types)]

use crate::error::{FmuError, Result};
use crate::unit::Instance;
use crate::variables::{FmuKind, Value};
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;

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

const OK: fmi2Status = 0;
const WARNING: fmi2Status = 1;
const DISCARD: fmi2Status = 2;
const ERROR: fmi2Status = 3;
const CO_SIMULATION: fmi2Type = 1;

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

/// How a component reports: FMI 2's variadic logger or FMI 3's message callback.
#[derive(Clone, Copy)]
pub(crate) enum Logger {
    /// `fmi2CallbackLogger`.
    V2(Option<fmi2CallbackLogger>),
    /// `fmi3LogMessageCallback`, spelled out (environment, status, category, message) so
    /// that this module, which `fmi3` builds on, does not use `fmi3`: the same type.
    V3(Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>),
}

/// An instance with what the C side gave it: its name, logger and environment.
pub(crate) struct Component {
    pub(crate) inst: Instance,
    pub(crate) name: CString,
    pub(crate) logger: Logger,
    pub(crate) env: *mut c_void,
    pub(crate) logging_on: bool,
    /// The strings of the last get-string call, alive until the next.
    pub(crate) strings: Vec<CString>,
}

impl Component {
    pub(crate) fn log(&self, status: c_int, category: &CStr, message: &str) {
        if status == OK && !self.logging_on {
            return;
        }
        match self.logger {
            Logger::V2(Some(logger)) => {
                // The message is the format (with its '%' doubled), as FMUs commonly pass
                // it: a logger that formats its arguments prints it unchanged, and one that
                // does not still gets the text.
                let msg =
                    CString::new(message.replace('\0', " ").replace('%', "%%")).unwrap_or_default();
                // SAFETY: the logger was given by the master with this environment; the
                // format has no conversion, so no argument is read.
                unsafe {
                    logger(
                        self.env,
                        self.name.as_ptr(),
                        status,
                        category.as_ptr(),
                        msg.as_ptr(),
                    )
                };
            }
            Logger::V3(Some(logger)) => {
                let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
                // SAFETY: the callback was given by the importer with this environment.
                unsafe { logger(self.env, status, category.as_ptr(), msg.as_ptr()) };
            }
            Logger::V2(None) | Logger::V3(None) => {}
        }
    }

    /// A live component of FMI `version` (2 or 3) from its pointer, else None.
    fn live<'a>(c: *mut c_void, version: u8) -> Option<&'a mut Component> {
        if c.is_null() || !registry(&LIVE, |s| s.contains(&(c as usize))) {
            return None;
        }
        // SAFETY: `c` is a live component made by an instantiate function (checked in the
        // registry); the FMI standard forbids calling one instance from two threads at once.
        let comp = unsafe { &mut *(c as *mut Component) };
        let v = match comp.logger {
            Logger::V2(_) => 2,
            Logger::V3(_) => 3,
        };
        (v == version).then_some(comp)
    }

    /// Boxes the component, registers it and returns its pointer.
    pub(crate) fn register(self) -> *mut c_void {
        let p = Box::into_raw(Box::new(self));
        registry(&LIVE, |s| s.insert(p as usize));
        p as *mut c_void
    }

    /// Frees a registered component of `version` (a stale or foreign pointer is ignored).
    pub(crate) fn free(c: *mut c_void, version: u8) {
        if Component::live(c, version).is_some() && registry(&LIVE, |s| s.remove(&(c as usize))) {
            // SAFETY: made by Box::into_raw in `register` and removed from the registry, so
            // freed once.
            let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Component) }));
        }
    }
}

/// The live components and states (addresses), so that a stale pointer is refused.
static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);
static STATES: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

fn registry(
    set: &Mutex<Option<HashSet<usize>>>,
    f: impl FnOnce(&mut HashSet<usize>) -> bool,
) -> bool {
    let mut g = set.lock().unwrap_or_else(|e| e.into_inner());
    f(g.get_or_insert_with(HashSet::new))
}

/// Runs `f` on the FMI-`version` component `c` of `function`, logs its error, returns the
/// status (the same codes in FMI 2 and 3).
pub(crate) fn with_version(
    version: u8,
    c: *mut c_void,
    function: &'static str,
    f: impl FnOnce(&mut Component) -> Result<()>,
) -> c_int {
    let Some(comp) = Component::live(c, version) else {
        return ERROR;
    };
    let result = catch_unwind(AssertUnwindSafe(|| f(comp)));
    match result {
        Ok(Ok(())) => OK,
        Ok(Err(e)) => {
            comp.log(ERROR, c"logStatusError", &format!("{function}: {e}"));
            ERROR
        }
        Err(_) => {
            comp.log(
                ERROR,
                c"logStatusError",
                &format!("{function}: internal error (a panic was caught); please report it"),
            );
            ERROR
        }
    }
}

/// Runs `f` on the FMI 2 component `c`.
fn with(
    c: fmi2Component,
    function: &'static str,
    f: impl FnOnce(&mut Component) -> Result<()>,
) -> fmi2Status {
    with_version(2, c, function, f)
}

/// The copy of the instance into the state slot `slot` (a previous state of ours in it is
/// freed first). `slot` is checked non-null.
pub(crate) fn get_state(
    comp: &Component,
    slot: *mut *mut c_void,
    function: &'static str,
) -> Result<()> {
    if slot.is_null() {
        return Err(null(function, "FMUstate"));
    }
    let copy = Box::new(comp.inst.clone());
    // SAFETY: the slot is valid (non-null, given by the caller).
    unsafe {
        let old = *slot;
        if !old.is_null() && registry(&STATES, |s| s.remove(&(old as usize))) {
            drop(Box::from_raw(old as *mut Instance));
        }
        let p = Box::into_raw(copy);
        registry(&STATES, |s| s.insert(p as usize));
        *slot = p as *mut c_void;
    }
    Ok(())
}

fn state_ref<'a>(state: *mut c_void) -> Result<&'a Instance> {
    if state.is_null() || !registry(&STATES, |s| s.contains(&(state as usize))) {
        return Err(FmuError::BadState {
            reason: "not a state of this FMU",
        });
    }
    // SAFETY: a live state made by get_state or deserialize_state.
    Ok(unsafe { &*(state as *const Instance) })
}

/// The instance becomes the copy in `state`.
pub(crate) fn set_state(comp: &mut Component, state: *mut c_void) -> Result<()> {
    let s = state_ref(state)?;
    if s.kind() != comp.inst.kind() {
        return Err(FmuError::BadState {
            reason: "the state is of the other FMU",
        });
    }
    comp.inst = s.clone();
    Ok(())
}

/// Frees the state in the slot (a null slot or a foreign state is left alone).
pub(crate) fn free_state(slot: *mut *mut c_void) {
    if slot.is_null() {
        return;
    }
    // SAFETY: the slot is valid.
    unsafe {
        let p = *slot;
        if !p.is_null() && registry(&STATES, |s| s.remove(&(p as usize))) {
            drop(Box::from_raw(p as *mut Instance));
        }
        *slot = std::ptr::null_mut();
    }
}

/// The serialised size of `state` into `size`.
pub(crate) fn state_size(
    state: *mut c_void,
    size: *mut usize,
    function: &'static str,
) -> Result<()> {
    if size.is_null() {
        return Err(null(function, "size"));
    }
    let n = crate::state::serialize(state_ref(state)?)?.len();
    // SAFETY: checked non-null.
    unsafe { *size = n };
    Ok(())
}

/// `state` serialised into the caller's `size` bytes at `out`.
pub(crate) fn serialize_state(
    state: *mut c_void,
    out: *mut u8,
    size: usize,
    function: &'static str,
) -> Result<()> {
    if out.is_null() {
        return Err(null(function, "serializedState"));
    }
    let bytes = crate::state::serialize(state_ref(state)?)?;
    if bytes.len() != size {
        return Err(FmuError::BadState {
            reason: "the buffer is not of the serialised state's size",
        });
    }
    // SAFETY: the caller's buffer holds `size` bytes.
    unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), out, size) };
    Ok(())
}

/// A state read back from the caller's `size` bytes at `bytes` into the slot.
pub(crate) fn deserialize_state(
    comp: &Component,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
    function: &'static str,
) -> Result<()> {
    if bytes.is_null() || slot.is_null() {
        return Err(null(function, "serializedState or FMUstate"));
    }
    // SAFETY: the caller's buffer holds `size` bytes.
    let bytes = unsafe { std::slice::from_raw_parts(bytes, size) };
    let inst = crate::state::deserialize(bytes)?;
    if inst.kind() != comp.inst.kind() {
        return Err(FmuError::BadState {
            reason: "the state is of the other FMU",
        });
    }
    let p = Box::into_raw(Box::new(inst));
    registry(&STATES, |s| s.insert(p as usize));
    // SAFETY: the slot is valid.
    unsafe { *slot = p as *mut c_void };
    Ok(())
}

pub(crate) fn null(function: &'static str, argument: &'static str) -> FmuError {
    FmuError::NullPointer { function, argument }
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
        let name = if instanceName.is_null() {
            CString::from(c"flexring")
        } else {
            // SAFETY: NUL-terminated by the caller.
            unsafe { CStr::from_ptr(instanceName) }.to_owned()
        };
        let mut comp = Component {
            inst: Instance::new(FmuKind::Sensor),
            name,
            logger: Logger::V2(logger),
            env,
            logging_on: loggingOn != 0,
            strings: Vec::new(),
        };
        let kind = (|| -> Result<FmuKind> {
            if fmuType != CO_SIMULATION {
                return Err(FmuError::Instantiate {
                    reason: "flexring's FMUs are co-simulation FMUs (fmi2CoSimulation)".into(),
                });
            }
            if fmuGUID.is_null() {
                return Err(null("fmi2Instantiate", "fmuGUID"));
            }
            // SAFETY: NUL-terminated by the caller.
            let guid = unsafe { CStr::from_ptr(fmuGUID) }.to_string_lossy();
            FmuKind::from_guid(&guid).ok_or_else(|| FmuError::Instantiate {
                reason: format!(
                    "GUID {guid} is neither {} nor {}: the modelDescription.xml is not this \
                     library's",
                    FmuKind::Sensor.guid(),
                    FmuKind::Estimator.guid()
                ),
            })
        })();
        match kind {
            Ok(kind) => {
                comp.inst = Instance::new(kind);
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
    Component::free(c, 2);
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

/// Checks the arrays of a getter or setter: the variables are scalars, so `nvalues` equals
/// `nvr` (FMI 2 passes `nvr` for both), and no array is null when there is something to
/// read.
fn check_arrays(
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values_null: bool,
    nvalues: usize,
) -> Result<usize> {
    if nvalues != nvr {
        return Err(FmuError::InvalidValue {
            name: "nValues",
            value: nvalues.to_string(),
            reason: format!(
                "the variables are scalars: nValues must equal nValueReferences ({nvr})"
            ),
        });
    }
    if nvr > 0 && (vr.is_null() || values_null) {
        return Err(null(function, "the value references or the values"));
    }
    Ok(nvr)
}

/// Reads `nvr` scalars by `read` into the caller's array, for the getters of both FMI
/// versions.
///
/// # Safety
/// `vr` and `values` hold `nvr` elements when `nvr > 0`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn get_scalars<T>(
    version: u8,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    nvalues: usize,
    read: impl Fn(&Instance, u32) -> Result<T>,
) -> c_int {
    with_version(version, c, function, |comp| {
        let n = check_arrays(function, vr, nvr, values.is_null(), nvalues)?;
        for k in 0..n {
            // SAFETY: arrays of n elements (checked non-null when n > 0).
            unsafe { *values.add(k) = read(&comp.inst, *vr.add(k))? };
        }
        Ok(())
    })
}

/// Sets `nvr` scalars from the caller's array by `write`, for the setters of both FMI
/// versions.
///
/// # Safety
/// `vr` and `values` hold `nvr` elements when `nvr > 0`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_scalars<T: Copy>(
    version: u8,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    nvalues: usize,
    write: impl Fn(&mut Instance, u32, T) -> Result<()>,
) -> c_int {
    with_version(version, c, function, |comp| {
        let n = check_arrays(function, vr, nvr, values.is_null(), nvalues)?;
        for k in 0..n {
            // SAFETY: arrays of n elements (checked non-null when n > 0).
            let (r, v) = unsafe { (*vr.add(k), *values.add(k)) };
            write(&mut comp.inst, r, v)?;
        }
        Ok(())
    })
}

/// The String getter of both FMI versions: the strings stay valid until the next call on
/// the component that changes them (a string getter or setter, reset, set state, free).
///
/// # Safety
/// `vr` and `values` hold `nvr` elements when `nvr > 0`.
pub(crate) unsafe fn get_strings(
    version: u8,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut *const c_char,
    nvalues: usize,
) -> c_int {
    with_version(version, c, function, |comp| {
        let n = check_arrays(function, vr, nvr, values.is_null(), nvalues)?;
        comp.strings.clear();
        for k in 0..n {
            // SAFETY: arrays of n elements (checked non-null when n > 0).
            let r = unsafe { *vr.add(k) };
            let s = match comp.inst.get(r, "String")? {
                Value::String(s) => CString::new(s.as_str()).unwrap_or_default(),
                _ => CString::default(),
            };
            // SAFETY: as above; a CString's bytes do not move when the Vec grows.
            unsafe { *values.add(k) = s.as_ptr() };
            comp.strings.push(s);
        }
        Ok(())
    })
}

/// The String setter of both FMI versions (each string NUL-terminated, none null).
///
/// # Safety
/// `vr` and `values` hold `nvr` elements when `nvr > 0`.
pub(crate) unsafe fn set_strings(
    version: u8,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const *const c_char,
    nvalues: usize,
) -> c_int {
    // SAFETY: forwarded from the caller.
    unsafe {
        set_scalars(version, c, function, vr, nvr, values, nvalues, |i, r, p| {
            if p.is_null() {
                return Err(null(function, "a string"));
            }
            // NUL-terminated by the caller (this closure runs inside the unsafe block above).
            let s = CStr::from_ptr(p).to_string_lossy().into_owned();
            i.set(r, Value::String(s))
        })
    }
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
    ty: &'static str,
    f: impl Fn(&Value) -> Option<T>,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get_scalars(2, c, function, vr, nvr, value, nvr, |i, r| {
            f(i.get(r, ty)?).ok_or(FmuError::ValueReference {
                vr: r,
                expected: ty,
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
        get2(c, "fmi2GetReal", vr, nvr, value, "Real", |v| match v {
            Value::Real(x) => Some(*x),
            _ => None,
        })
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
            "Integer",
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
            "Boolean",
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
    unsafe { get_strings(2, c, "fmi2GetString", vr, nvr, value, nvr) }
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
        set_scalars(2, c, "fmi2SetReal", vr, nvr, value, nvr, |i, r, x| {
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
        set_scalars(2, c, "fmi2SetInteger", vr, nvr, value, nvr, |i, r, x| {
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
        set_scalars(2, c, "fmi2SetBoolean", vr, nvr, value, nvr, |i, r, x| {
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
    unsafe { set_strings(2, c, "fmi2SetString", vr, nvr, value, nvr) }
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
        state_size(FMUstate, size, "fmi2SerializedFMUstateSize")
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

fn unsupported(c: fmi2Component, function: &'static str, why: &'static str) -> fmi2Status {
    with(c, function, |_| {
        Err(FmuError::Unsupported { function, why })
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
