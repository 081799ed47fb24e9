//! A run watched from another thread: a stop request and a progress count, shared between the
//! caller and the run loop (an embedding program's Ctrl-C, progress bar or failed callback).
//!
//! SIGINT/SIGTERM ([`crate::base::interrupt`]) stop every run of the process; a [`Monitor`]
//! stops only the runs it was handed (`pipeline::RunOptions::monitor`,
//! `tools::sweep::Settings::monitor`). The run loop polls [`Monitor::stop_reason`] where it polls
//! the signal flag, at every observation time (`sim.record_hz`), stops there and keeps what
//! ran exactly as on a signal (the summary's `interrupted`, with the reason among its
//! `warnings`). Progress is a plain count: whole simulated seconds for a run, finished points
//! for a sweep.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Shared between a run and whoever watches it (behind an `Arc`).
#[derive(Debug, Default)]
pub struct Monitor {
    stop: AtomicBool,
    reason: Mutex<Option<String>>,
    progress: AtomicU64,
}

impl Monitor {
    pub fn new() -> Monitor {
        Monitor::default()
    }

    /// Asks the run to stop at its next observation; the first reason given is kept.
    pub fn stop(&self, reason: &str) {
        let mut r = self.reason.lock().unwrap_or_else(|e| e.into_inner());
        if r.is_none() {
            *r = Some(reason.to_string());
        }
        self.stop.store(true, Ordering::SeqCst);
    }

    /// Whether a stop was asked for.
    pub fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Why the run was asked to stop, once it was.
    pub fn stop_reason(&self) -> Option<String> {
        if !self.stop_requested() {
            return None;
        }
        self.reason.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Sets the progress count (simulated seconds of a run).
    pub fn set_progress(&self, n: u64) {
        self.progress.store(n, Ordering::Relaxed);
    }

    /// Adds to the progress count (finished points of a sweep).
    pub fn add_progress(&self, n: u64) {
        self.progress.fetch_add(n, Ordering::Relaxed);
    }

    pub fn progress(&self) -> u64 {
        self.progress.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first reason is kept; progress counts.
    #[test]
    fn stop_and_progress() {
        let m = Monitor::new();
        assert_eq!(m.stop_reason(), None);
        m.stop("first");
        m.stop("second");
        assert_eq!(m.stop_reason().as_deref(), Some("first"));
        m.set_progress(5);
        m.add_progress(2);
        assert_eq!(m.progress(), 7);
    }
}
