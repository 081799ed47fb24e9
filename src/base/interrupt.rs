//! Interrupts: SIGINT (Ctrl-C) and SIGTERM ask the run loop to stop cleanly.
//!
//! [`install`] puts a minimal handler on both signals. It only stores the signal number in an
//! atomic (the one thing a handler may safely do); the run loop (`pipeline::advance`, a layer above) polls
//! [`requested`] at every observation time (`sim.record_hz`), stops there, flushes and closes
//! the recording and writes the summary with `"interrupted": true` and the estimates of the
//! part that ran. A second signal while the first is being handled exits at once
//! (`_exit(128 + signal)`, async-signal-safe): outputs then stay under their temporary
//! `.partial` names and finished outputs are untouched.
//!
//! Exit code of an interrupted run: 128 + the signal number, the shell's convention —
//! 130 for SIGINT, 143 for SIGTERM ([`exit_code`]).

use crate::base::error::RigError;
use std::sync::atomic::{AtomicI32, Ordering};

/// The first signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Exit code of a run stopped by SIGINT (128 + 2).
pub const EXIT_SIGINT: i32 = 128 + libc::SIGINT;
/// Exit code of a run stopped by SIGTERM (128 + 15).
pub const EXIT_SIGTERM: i32 = 128 + libc::SIGTERM;

extern "C" fn on_signal(sig: libc::c_int) {
    if SIGNAL.swap(sig, Ordering::SeqCst) != 0 {
        // Second signal: the user insists. _exit is async-signal-safe (no destructors run).
        unsafe { libc::_exit(128 + sig) };
    }
}

/// Installs the handler for SIGINT and SIGTERM (idempotent).
pub fn install() -> Result<(), RigError> {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction is valid; the handler only touches an atomic or _exits.
        let rc = unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            libc::sigemptyset(&mut sa.sa_mask);
            sa.sa_flags = libc::SA_RESTART;
            libc::sigaction(sig, &sa, std::ptr::null_mut())
        };
        if rc != 0 {
            return Err(RigError::other(format!(
                "cannot install the handler for signal {sig}: {}",
                std::io::Error::last_os_error()
            )));
        }
    }
    Ok(())
}

/// The signal that asked for a stop, if any.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Exit code for an interrupted run: 128 + signal (130 for SIGINT, 143 for SIGTERM).
pub fn exit_code() -> Option<i32> {
    requested().map(|s| 128 + s)
}

/// Name of a signal for messages.
pub fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}
