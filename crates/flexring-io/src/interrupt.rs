//! Ctrl-C: a flag that long commands (sweeps) poll between chunks.

use std::sync::atomic::{AtomicBool, Ordering};

/// The flag that SIGINT (Ctrl-C) sets, once [`interrupt_flag`] has installed the handler; a
/// second Ctrl-C ends the process as usual.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

#[cfg(unix)]
extern "C" fn on_interrupt(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
    // SAFETY: signal() is async-signal-safe; back to the default action for a second Ctrl-C.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_DFL);
    }
}

/// Installs a Ctrl-C handler that sets the returned flag (on Unix; elsewhere the flag is
/// never set and Ctrl-C ends the process).
pub fn interrupt_flag() -> &'static AtomicBool {
    #[cfg(unix)]
    // SAFETY: the handler only stores an atomic and calls signal(), both async-signal-safe.
    unsafe {
        libc::signal(
            libc::SIGINT,
            on_interrupt as extern "C" fn(libc::c_int) as libc::sighandler_t,
        );
    }
    &INTERRUPTED
}
