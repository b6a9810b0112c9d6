//! The runtime behind both FMI versions' C functions, in their terms but not their types
//! (components are `*mut c_void`, statuses `c_int`: the same codes in FMI 2 and 3):
//!
//! | module | what |
//! |---|---|
//! | `values` | the scalar and string getters and setters over the value references |
//! | `fmu_state` | get, set, free, serialise and deserialise FMU states |
//!
//! and here the [`Component`] (an instance with what the C side gave it), the registry of
//! live components, [`with`], which guards every call (the component looked up, the call
//! run inside `catch_unwind`, its error logged), and the helpers of instantiation.
//!
//! [`crate::fmi2`] and [`crate::fmi3`] hold only the C functions and their C types; each
//! passes its [`FmiVersion`], so that a component of one version is refused by the other's
//! functions.

mod fmu_state;
mod values;

pub(crate) use fmu_state::{
    deserialize_state, free_state, get_state, serialize_state, set_state, state_size,
};
pub(crate) use values::{get_scalars, get_strings, set_scalars, set_strings};

use crate::error::{FmuError, Result};
use crate::unit::Instance;
use crate::variables::FmuKind;
use crate::version::{FmiFunction, FmiVersion};
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;

/// `fmi2OK`, `fmi3OK`.
pub(crate) const OK: c_int = 0;
/// `fmi2Error`, `fmi3Error`.
pub(crate) const ERROR: c_int = 3;

/// `fmi2CallbackLogger`, spelled out (environment, instance name, status, category,
/// message format, ...) so that the runtime does not use [`crate::fmi2`]: the same type.
pub(crate) type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi3LogMessageCallback`'s function, spelled out (environment, status, category,
/// message) so that the runtime does not use [`crate::fmi3`]: the same type.
pub(crate) type Fmi3Logger = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// How a component reports: FMI 2's variadic logger or FMI 3's message callback. Its
/// variant is the component's FMI version.
#[derive(Clone, Copy)]
pub(crate) enum Logger {
    /// `fmi2CallbackLogger`.
    V2(Option<Fmi2Logger>),
    /// `fmi3LogMessageCallback`.
    V3(Option<Fmi3Logger>),
}

impl Logger {
    /// The FMI version of the logger.
    pub(crate) fn version(self) -> FmiVersion {
        match self {
            Logger::V2(_) => FmiVersion::V2,
            Logger::V3(_) => FmiVersion::V3,
        }
    }
}

/// An instance with what the C side gave it: its name, logger and environment.
pub(crate) struct Component {
    /// The instance.
    pub(crate) inst: Instance,
    /// The instance name, passed back to an FMI 2 logger.
    pub(crate) name: CString,
    /// The logger, of the component's FMI version.
    pub(crate) logger: Logger,
    /// The master's environment, passed back to the logger.
    pub(crate) env: *mut c_void,
    /// Whether info messages are logged (errors always are).
    pub(crate) logging_on: bool,
    /// The strings of the last get-string call, alive until the next.
    pub(crate) strings: Vec<CString>,
}

impl Component {
    /// The component's FMI version.
    pub(crate) fn version(&self) -> FmiVersion {
        self.logger.version()
    }

    /// Logs `message` with `status` in `category` (an `OK` message only when logging is on).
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

    /// A live component of FMI `version` from its pointer, else None.
    fn live<'a>(c: *mut c_void, version: FmiVersion) -> Option<&'a mut Component> {
        if c.is_null() || !registry(&LIVE, |s| s.contains(&(c as usize))) {
            return None;
        }
        // SAFETY: `c` is a live component made by an instantiate function (checked in the
        // registry); the FMI standard forbids calling one instance from two threads at once.
        let comp = unsafe { &mut *(c as *mut Component) };
        (comp.version() == version).then_some(comp)
    }

    /// Boxes the component, registers it and returns its pointer.
    pub(crate) fn register(self) -> *mut c_void {
        let p = Box::into_raw(Box::new(self));
        registry(&LIVE, |s| s.insert(p as usize));
        p as *mut c_void
    }

    /// Frees a registered component of `version` (a stale or foreign pointer is ignored).
    pub(crate) fn free(c: *mut c_void, version: FmiVersion) {
        if Component::live(c, version).is_some() && registry(&LIVE, |s| s.remove(&(c as usize))) {
            // SAFETY: made by Box::into_raw in `register` and removed from the registry, so
            // freed once.
            let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Component) }));
        }
    }
}

/// The live components (addresses), so that a stale pointer is refused.
static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

/// Runs `f` on the registry `set` (a poisoned lock is taken over: the set stays valid).
fn registry(
    set: &Mutex<Option<HashSet<usize>>>,
    f: impl FnOnce(&mut HashSet<usize>) -> bool,
) -> bool {
    let mut g = set.lock().unwrap_or_else(|e| e.into_inner());
    f(g.get_or_insert_with(HashSet::new))
}

/// Runs `f` on the FMI-`version` component `c` of `function`, logs its error, returns the
/// status: `ERROR` for a pointer that is no live component of `version`.
pub(crate) fn with(
    version: FmiVersion,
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

/// A function the FMU does not provide, on the FMI-`version` component `c`: logged with
/// `why`, `ERROR`.
pub(crate) fn unsupported(
    version: FmiVersion,
    c: *mut c_void,
    function: &'static str,
    why: &'static str,
) -> c_int {
    with(version, c, function, |_| {
        Err(FmuError::Unsupported { function, why })
    })
}

/// The error of a null `argument` of `function`.
pub(crate) fn null(function: &'static str, argument: &'static str) -> FmuError {
    FmuError::NullPointer { function, argument }
}

/// The instance name the master gave (NUL-terminated), `flexring` when null.
///
/// # Safety
/// `name` is NUL-terminated or null.
pub(crate) unsafe fn instance_name(name: *const c_char) -> CString {
    if name.is_null() {
        CString::from(c"flexring")
    } else {
        // SAFETY: NUL-terminated by the caller.
        unsafe { CStr::from_ptr(name) }.to_owned()
    }
}

/// The FMU whose GUID (FMI 2) or instantiation token (FMI 3) is `token`, for the
/// instantiation function of `version`.
///
/// # Safety
/// `token` is NUL-terminated or null.
pub(crate) unsafe fn kind_of_token(version: FmiVersion, token: *const c_char) -> Result<FmuKind> {
    let function = FmiFunction::Instantiate.name(version);
    let argument = match version {
        FmiVersion::V2 => "fmuGUID",
        FmiVersion::V3 => "instantiationToken",
    };
    if token.is_null() {
        return Err(null(function, argument));
    }
    // SAFETY: NUL-terminated by the caller.
    let token = unsafe { CStr::from_ptr(token) }.to_string_lossy();
    FmuKind::from_guid(&token).ok_or_else(|| FmuError::Instantiate {
        function,
        reason: format!(
            "{} {token} is neither {} nor {}: the modelDescription.xml is not this library's",
            version.token_name(),
            FmuKind::Sensor.guid(),
            FmuKind::Estimator.guid()
        ),
    })
}
