//! Status codes, the last error message (a fixed thread-local buffer) and the guard that
//! turns errors and panics into a status at the C boundary.

use std::cell::RefCell;
use std::ffi::c_char;
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Status of every call.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexringStatus {
    /// Success.
    Ok = 0,
    /// An input is invalid (the message names it).
    InvalidArgument = 1,
    /// A required pointer is NULL.
    NullPointer = 2,
    /// A buffer is shorter than the call needs.
    BufferTooSmall = 3,
    /// An internal error (a caught panic); please report it.
    Internal = 4,
}

const MESSAGE_CAP: usize = 512;

thread_local! {
    static LAST_ERROR: RefCell<[u8; MESSAGE_CAP]> = const { RefCell::new([0; MESSAGE_CAP]) };
}

/// Writes into the fixed buffer, truncating, always leaving a NUL.
struct Fixed<'a> {
    buf: &'a mut [u8; MESSAGE_CAP],
    len: usize,
}

impl std::fmt::Write for Fixed<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for &b in s.as_bytes() {
            if self.len + 1 >= MESSAGE_CAP {
                break;
            }
            self.buf[self.len] = b;
            self.len += 1;
        }
        Ok(())
    }
}

fn set_error(args: std::fmt::Arguments) {
    LAST_ERROR.with(|e| {
        let mut buf = e.borrow_mut();
        let mut w = Fixed {
            buf: &mut buf,
            len: 0,
        };
        let _ = w.write_fmt(args);
        let end = w.len;
        buf[end] = 0;
    });
}

fn clear_error() {
    LAST_ERROR.with(|e| e.borrow_mut()[0] = 0);
}

/// Runs `f` under `catch_unwind`, turning errors and panics into a status and a message.
pub(crate) fn guard(f: impl FnOnce() -> Result<(), (FlexringStatus, String)>) -> FlexringStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {
            clear_error();
            FlexringStatus::Ok
        }
        Ok(Err((status, msg))) => {
            set_error(format_args!("{msg}"));
            status
        }
        Err(_) => {
            set_error(format_args!(
                "internal error: a panic was caught at the C boundary"
            ));
            FlexringStatus::Internal
        }
    }
}

pub(crate) fn invalid(e: flexring::Error) -> (FlexringStatus, String) {
    let status = match e {
        flexring::Error::BufferLength { .. } => FlexringStatus::BufferTooSmall,
        _ => FlexringStatus::InvalidArgument,
    };
    (status, e.to_string())
}

/// Rejects a NULL pointer, naming it.
pub(crate) fn non_null<T>(p: *const T, name: &str) -> Result<(), (FlexringStatus, String)> {
    if p.is_null() {
        return Err((FlexringStatus::NullPointer, format!("`{name}` is NULL")));
    }
    Ok(())
}

/// The text of the last error on this thread (empty after a successful call). The pointer
/// stays valid until the next flexring call on this thread.
#[unsafe(no_mangle)]
pub extern "C" fn flexring_last_error_message() -> *const c_char {
    LAST_ERROR.with(|e| e.as_ptr() as *const c_char)
}

/// The last error message as a `String` (for the tests).
#[cfg(test)]
pub(crate) fn message() -> String {
    // SAFETY: the buffer is NUL-terminated.
    unsafe { std::ffi::CStr::from_ptr(flexring_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}
