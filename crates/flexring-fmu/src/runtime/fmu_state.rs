//! FMU states: copies of an instance behind the C side's `FMUstate` pointers, kept in a
//! registry of their own so that a stale or foreign state is refused, not dereferenced; and
//! their serialised form ([`crate::state`]).

use super::{Component, null, registry};
use crate::error::{FmuError, Result};
use crate::unit::Instance;
use crate::version::{FmiFunction, FmiVersion};
use std::collections::HashSet;
use std::ffi::c_void;
use std::sync::Mutex;

/// The live states (addresses).
static STATES: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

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

/// The live state behind `state`, else an error naming the functions of `version`.
fn state_ref<'a>(state: *mut c_void, version: FmiVersion) -> Result<&'a Instance> {
    if state.is_null() || !registry(&STATES, |s| s.contains(&(state as usize))) {
        return Err(FmuError::BadState {
            function: FmiFunction::DeserializeFmuState.name(version),
            reason: "not a state of this FMU",
        });
    }
    // SAFETY: a live state made by get_state or deserialize_state.
    Ok(unsafe { &*(state as *const Instance) })
}

/// The instance becomes the copy in `state`.
pub(crate) fn set_state(comp: &mut Component, state: *mut c_void) -> Result<()> {
    let version = comp.version();
    let s = state_ref(state, version)?;
    if s.kind() != comp.inst.kind() {
        return Err(FmuError::BadState {
            function: FmiFunction::DeserializeFmuState.name(version),
            reason: "the state is of the other FMU",
        });
    }
    comp.inst = s.clone();
    comp.inst.set_version(version);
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
    version: FmiVersion,
    state: *mut c_void,
    size: *mut usize,
    function: &'static str,
) -> Result<()> {
    if size.is_null() {
        return Err(null(function, "size"));
    }
    let n = crate::state::serialize(state_ref(state, version)?)?.len();
    // SAFETY: checked non-null.
    unsafe { *size = n };
    Ok(())
}

/// `state` serialised into the caller's `size` bytes at `out`.
pub(crate) fn serialize_state(
    version: FmiVersion,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
    function: &'static str,
) -> Result<()> {
    if out.is_null() {
        return Err(null(function, "serializedState"));
    }
    let bytes = crate::state::serialize(state_ref(state, version)?)?;
    if bytes.len() != size {
        return Err(FmuError::BadState {
            function: FmiFunction::DeserializeFmuState.name(version),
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
    let version = comp.version();
    let inst = crate::state::deserialize_for(bytes, version)?;
    if inst.kind() != comp.inst.kind() {
        return Err(FmuError::BadState {
            function: FmiFunction::DeserializeFmuState.name(version),
            reason: "the state is of the other FMU",
        });
    }
    let p = Box::into_raw(Box::new(inst));
    registry(&STATES, |s| s.insert(p as usize));
    // SAFETY: the slot is valid.
    unsafe { *slot = p as *mut c_void };
    Ok(())
}
