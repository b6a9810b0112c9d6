//! Interruptions: SIGINT (Ctrl-C) and SIGTERM leave nothing unfinished behind.
//!
//! [`install`] (every command, at its start) catches both signals. The handler only counts
//! the signal and wakes a watcher thread through a pipe (both async-signal-safe); the
//! watcher does the rest, in ordinary code:
//!
//! - a command that cannot stop half-way (most of them): the first signal removes the
//!   temporary files of the writes under way ([`crate::files::remove_temporaries`]: each
//!   destination keeps its old content) and ends the process with status 128 + the signal
//!   (130 for SIGINT, 143 for SIGTERM);
//! - a command that polls [`interrupt_flag`] (`flexring sweep`): the first signal sets the
//!   flag, the command stops after the cases in progress and finishes its output as a valid
//!   partial file, then ends with [`exit_code`]; a second signal ends it at once as above.
//!
//! Elsewhere than on Unix nothing is installed: Ctrl-C ends the process.

use std::sync::atomic::{AtomicBool, AtomicI32, AtomicUsize, Ordering};

/// Set by the first signal; what [`interrupt_flag`] returns.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Whether the command polls the flag (then the first signal only sets it).
static GRACEFUL: AtomicBool = AtomicBool::new(false);
/// Signals received.
static COUNT: AtomicUsize = AtomicUsize::new(0);
/// The last signal's number (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);
/// The pipe's write end, which the handler writes a byte to (-1: not installed).
#[cfg(unix)]
static WAKE: AtomicI32 = AtomicI32::new(-1);

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    SIGNAL.store(sig, Ordering::SeqCst);
    COUNT.fetch_add(1, Ordering::SeqCst);
    INTERRUPTED.store(true, Ordering::SeqCst);
    let fd = WAKE.load(Ordering::SeqCst);
    if fd >= 0 {
        let byte = 1u8;
        // SAFETY: write(2) is async-signal-safe; a full pipe only loses a wake-up that an
        // earlier byte already gives.
        unsafe {
            libc::write(fd, (&byte as *const u8).cast(), 1);
        }
    }
}

/// The watcher: waits for a wake-up, then stops the process or lets the command finish.
#[cfg(unix)]
fn watch(read_fd: libc::c_int) {
    let mut byte = 0u8;
    loop {
        // SAFETY: a valid descriptor and a one-byte buffer.
        let n = unsafe { libc::read(read_fd, (&mut byte as *mut u8).cast(), 1) };
        if n < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted {
            continue;
        }
        if n <= 0 {
            return;
        }
        if GRACEFUL.load(Ordering::SeqCst) && COUNT.load(Ordering::SeqCst) < 2 {
            eprintln!(
                "\ninterrupted: finishing the cases in progress and the output (again to stop \
                 at once, keeping nothing unfinished)"
            );
            continue;
        }
        let removed = crate::files::remove_temporaries();
        if removed > 0 {
            eprintln!("\ninterrupted: removed {removed} unfinished file(s); outputs are as before");
        } else {
            eprintln!("\ninterrupted");
        }
        std::process::exit(exit_code().unwrap_or(130));
    }
}

/// Catches SIGINT and SIGTERM as the module docs say (once; later calls do nothing).
pub fn install() {
    #[cfg(unix)]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            let mut fds = [0 as libc::c_int; 2];
            // SAFETY: a two-descriptor buffer.
            if unsafe { libc::pipe(fds.as_mut_ptr()) } != 0 {
                return;
            }
            let read_fd = fds[0];
            if std::thread::Builder::new()
                .name("flexring-signals".into())
                .spawn(move || watch(read_fd))
                .is_err()
            {
                return;
            }
            WAKE.store(fds[1], Ordering::SeqCst);
            for sig in [libc::SIGINT, libc::SIGTERM] {
                // SAFETY: the handler only stores atomics and calls write(2), all
                // async-signal-safe.
                unsafe {
                    libc::signal(
                        sig,
                        on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t,
                    );
                }
            }
        });
    }
}

/// Installs the handlers ([`install`]) with the first signal only setting the returned flag,
/// which the command polls to stop after the work in progress; a second signal stops at
/// once.
pub fn interrupt_flag() -> &'static AtomicBool {
    GRACEFUL.store(true, Ordering::SeqCst);
    install();
    &INTERRUPTED
}

/// The exit status that says the process was interrupted, 128 + the signal (130 for SIGINT,
/// 143 for SIGTERM), if a signal came.
pub fn exit_code() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        sig => Some(128 + sig),
    }
}
