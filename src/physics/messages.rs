//! MuJoCo's own messages (warnings and errors) go through the rig: printed on stderr as the
//! rig's warnings and kept for the summary of the run that raised them, never written to a
//! `MUJOCO_LOG.TXT` in the user's directory (MuJoCo's default handler would write one).
//!
//! MuJoCo calls the handler synchronously on the thread that raised the message, so the
//! messages are kept per thread: a sweep's worker threads each see only their own run's.

use mujoco_rs::prelude::MjLogMessage;
use std::cell::RefCell;
use std::sync::Once;

thread_local! {
    /// Messages raised on this thread since the last [`take`].
    static KEPT: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

static INSTALL: Once = Once::new();

/// Most messages kept per run (a diverging model can warn at every step).
const MAX_KEPT: usize = 100;

fn handler(msg: &MjLogMessage) {
    use mujoco_rs::mujoco_c::mjtLogLevel::{mjLOG_ERROR, mjLOG_WARNING};
    let level = msg.level();
    // Info and debug messages (e.g. compile timings) are MuJoCo's diagnostics, not the user's.
    if level != mjLOG_WARNING && level != mjLOG_ERROR {
        return;
    }
    let mut text = msg.subject().trim().to_string();
    if let Some(body) = msg.body().map(str::trim).filter(|b| !b.is_empty()) {
        text = format!("{text}: {body}");
    }
    let kind = if level == mjLOG_ERROR { "error" } else { "warning" };
    eprintln!("rig: MuJoCo {kind}: {text}");
    KEPT.with(|k| {
        let mut k = k.borrow_mut();
        if k.len() < MAX_KEPT {
            k.push(format!("MuJoCo {kind}: {text}"));
        }
    });
}

/// Routes MuJoCo's messages to the rig (idempotent). Called before the first model is loaded,
/// so no other thread uses MuJoCo while the hook is set.
pub fn install() {
    // SAFETY: `Once` makes the first caller set the hook while every other caller waits; no
    // thread can have used MuJoCo before, since every use goes through `Plant::new`.
    INSTALL.call_once(|| unsafe { mujoco_rs::logging::set_log_handler(handler) });
}

/// The messages raised on this thread since the last call, oldest first.
pub fn take() -> Vec<String> {
    KEPT.with(|k| std::mem::take(&mut *k.borrow_mut()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A warning raised through MuJoCo reaches the rig's list (and stderr), and no log file is
    /// written in the working directory.
    #[test]
    fn mujoco_warnings_are_kept_and_no_log_file_is_written() {
        install();
        take();
        mujoco_rs::prelude::log_warning("a test warning from the rig");
        let kept = take();
        assert_eq!(kept, ["MuJoCo warning: a test warning from the rig"], "{kept:?}");
        assert!(take().is_empty(), "take() empties the list");
        assert!(!std::path::Path::new("MUJOCO_LOG.TXT").exists(), "MuJoCo wrote its own log file");
    }
}
