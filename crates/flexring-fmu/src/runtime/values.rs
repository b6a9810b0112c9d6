//! The getters and setters of both FMI versions over the value references: the arrays
//! checked, each scalar read or written by a conversion the caller gives, the strings kept
//! alive in the component until the next call that changes them.

use super::{null, with};
use crate::error::{FmuError, Result};
use crate::unit::Instance;
use crate::variables::{Value, VarType};
use crate::version::FmiVersion;
use std::ffi::{CStr, CString, c_char, c_int, c_void};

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
    version: FmiVersion,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    nvalues: usize,
    read: impl Fn(&Instance, u32) -> Result<T>,
) -> c_int {
    with(version, c, function, |comp| {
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
    version: FmiVersion,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    nvalues: usize,
    write: impl Fn(&mut Instance, u32, T) -> Result<()>,
) -> c_int {
    with(version, c, function, |comp| {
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
    version: FmiVersion,
    c: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut *const c_char,
    nvalues: usize,
) -> c_int {
    with(version, c, function, |comp| {
        let n = check_arrays(function, vr, nvr, values.is_null(), nvalues)?;
        comp.strings.clear();
        for k in 0..n {
            // SAFETY: arrays of n elements (checked non-null when n > 0).
            let r = unsafe { *vr.add(k) };
            let s = match comp.inst.get(r, VarType::String)? {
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
    version: FmiVersion,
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
