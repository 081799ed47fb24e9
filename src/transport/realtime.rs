//! What `rig serve --realtime` does to keep its control instants on time (docs/lockstep.md#real-time),
//! and what it measures to say why one was not.
//!
//! - [`sleep_until`]: the pacing sleep, the last [`SPIN`] spun (a sleeping thread wakes up
//!   tens of microseconds after its timer, more on a busy machine; a spinning one at once).
//! - [`enter`]: the run's thread under SCHED_FIFO (other work on the machine cannot delay it)
//!   with reset-on-fork (threads it starts later, such as the recording's writers, stay under
//!   normal scheduling and cannot hold it up), and its memory locked (`mlockall`: no page of
//!   the rig's code or data is evicted and faulted back in from disk mid-run). Each is asked
//!   for and what was granted is said, with the reason when it was refused.
//! - [`Usage`], [`steal_s`], [`load_average`]: page faults and context switches of the run's
//!   thread, time the hypervisor took from the machine, and its load, so that a measurement
//!   taken on a loaded or stolen-from machine is recognisable in its summary.
//! - [`Series`]: a preallocated series of durations with its nearest-rank percentiles.

use std::time::{Duration, Instant};

/// How much of the pacing sleep is spun rather than slept.
pub const SPIN: Duration = Duration::from_micros(200);

/// SCHED_FIFO priority of the run's thread: above every normal thread, below the kernel's own
/// real-time threads (priority 50 and up), so that the rig cannot starve interrupt handling.
pub const FIFO_PRIORITY: i32 = 10;

/// Sleeps until `at`: a sleep to [`SPIN`] before it, then a spin.
pub fn sleep_until(at: Instant) {
    let now = Instant::now();
    if at > now + SPIN {
        std::thread::sleep(at - now - SPIN);
    }
    while Instant::now() < at {
        std::hint::spin_loop();
    }
}

/// What [`enter`] got: the scheduling and the memory locking, each as the summary says it.
#[derive(Debug, Clone, PartialEq)]
pub struct Granted {
    /// `SCHED_FIFO 10`, or `normal (SCHED_FIFO refused: …)`.
    pub scheduling: String,
    /// `locked`, or `not locked (…)`.
    pub memory: String,
}

/// Puts the calling thread under SCHED_FIFO ([`FIFO_PRIORITY`], reset on fork) and locks the
/// process's memory, present and future; says what it got. Both need root (CAP_SYS_NICE,
/// CAP_IPC_LOCK); without them the run goes on under normal scheduling and says so. Memory is
/// locked only where the lock has no limit (root, or an unlimited `ulimit -l`): locking the
/// future under a limit would make a later allocation fail instead of a page fault.
pub fn enter() -> Granted {
    let param = libc::sched_param { sched_priority: FIFO_PRIORITY };
    // SAFETY: a valid sched_param for the calling thread (pid 0).
    let fifo = unsafe {
        libc::sched_setscheduler(0, libc::SCHED_FIFO | libc::SCHED_RESET_ON_FORK, &param)
    };
    let scheduling = if fifo == 0 {
        format!("SCHED_FIFO {FIFO_PRIORITY}")
    } else {
        format!("normal (SCHED_FIFO refused: {})", std::io::Error::last_os_error())
    };
    Granted { scheduling, memory: lock_memory() }
}

fn lock_memory() -> String {
    let mut lim = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
    // SAFETY: getrlimit and geteuid only fill in / return values.
    let unlimited = unsafe { libc::getrlimit(libc::RLIMIT_MEMLOCK, &mut lim) } == 0
        && lim.rlim_cur == libc::RLIM_INFINITY;
    if !(unlimited || unsafe { libc::geteuid() } == 0) {
        return format!(
            "not locked (mlockall needs root or an unlimited `ulimit -l`; the limit is {} KiB)",
            lim.rlim_cur / 1024
        );
    }
    // SAFETY: mlockall takes only flags.
    if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
        "locked".into()
    } else {
        format!("not locked (mlockall refused: {})", std::io::Error::last_os_error())
    }
}

/// The calling thread's page faults and context switches so far (`getrusage(RUSAGE_THREAD)`),
/// and its time waiting on the run queue (`/proc/thread-self/schedstat`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Usage {
    pub minor_faults: i64,
    pub major_faults: i64,
    /// Switches away because the thread waited (a sleep, a read), and because it was preempted.
    pub voluntary_switches: i64,
    pub involuntary_switches: i64,
    /// Time it was ready to run but the (guest's) scheduler ran something else (ns). Near zero
    /// while its control instants were late: the delay came from below the scheduler (the
    /// hypervisor not running the machine's CPU, or an interrupt delivered late).
    pub run_queue_wait_ns: Option<u64>,
}

/// The second field of `/proc/thread-self/schedstat`: time spent waiting on a run queue (ns).
fn run_queue_wait_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().nth(1)?.parse().ok()
}

impl Usage {
    pub fn now() -> Option<Usage> {
        // SAFETY: a zeroed rusage is valid and getrusage fills it in.
        let mut u: libc::rusage = unsafe { std::mem::zeroed() };
        (unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut u) } == 0).then_some(Usage {
            minor_faults: u.ru_minflt,
            major_faults: u.ru_majflt,
            voluntary_switches: u.ru_nvcsw,
            involuntary_switches: u.ru_nivcsw,
            run_queue_wait_ns: run_queue_wait_ns(),
        })
    }

    /// What happened between `earlier` and `self`, as the summary shows it.
    pub fn since(&self, earlier: &Usage) -> serde_json::Value {
        serde_json::json!({
            "minor_page_faults": self.minor_faults - earlier.minor_faults,
            "major_page_faults": self.major_faults - earlier.major_faults,
            "voluntary_context_switches": self.voluntary_switches - earlier.voluntary_switches,
            "involuntary_context_switches": self.involuntary_switches - earlier.involuntary_switches,
            "run_queue_wait_ms": self
                .run_queue_wait_ns
                .zip(earlier.run_queue_wait_ns)
                .map(|(a, b)| a.saturating_sub(b) as f64 * 1e-6),
        })
    }
}

/// Time the hypervisor has taken from this machine's CPUs so far, summed over them (s): the
/// `steal` column of `/proc/stat`'s `cpu` line. `None` where there is no such file.
pub fn steal_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/stat").ok()?;
    let ticks: f64 = text.lines().next()?.split_whitespace().nth(8)?.parse().ok()?;
    // SAFETY: sysconf only returns a value.
    let per_s = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    (per_s > 0).then(|| ticks / per_s as f64)
}

/// The machine's load average over the last minute (`/proc/loadavg`).
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg").ok()?.split_whitespace().next()?.parse().ok()
}

/// Durations (s) collected into a buffer allocated once, before the paced loop.
#[derive(Debug, Clone, Default)]
pub struct Series(Vec<f64>);

impl Series {
    pub fn with_capacity(n: usize) -> Series {
        Series(Vec::with_capacity(n))
    }

    pub fn push(&mut self, d: Duration) {
        self.0.push(d.as_secs_f64());
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `{p50, p99, max}` in ms, nearest rank (nulls when empty).
    pub fn summary_ms(&self) -> serde_json::Value {
        let mut sorted = self.0.clone();
        sorted.sort_by(f64::total_cmp);
        serde_json::json!({
            "p50": percentile_ms(&sorted, 0.5),
            "p99": percentile_ms(&sorted, 0.99),
            "max": sorted.last().map(|v| v * 1e3),
        })
    }
}

/// The `q`-quantile of sorted durations (s) in ms, by nearest rank.
pub fn percentile_ms(sorted_s: &[f64], q: f64) -> Option<f64> {
    if sorted_s.is_empty() {
        return None;
    }
    let rank = ((q * sorted_s.len() as f64).ceil() as usize).clamp(1, sorted_s.len());
    Some(sorted_s[rank - 1] * 1e3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nearest rank: of 1..=100 ms the 50th and 99th values, and the one value of one.
    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(|i| i as f64 * 1e-3).collect();
        assert!((percentile_ms(&v, 0.5).unwrap() - 50.0).abs() < 1e-9);
        assert!((percentile_ms(&v, 0.99).unwrap() - 99.0).abs() < 1e-9);
        assert!((percentile_ms(&[2e-3], 0.99).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(percentile_ms(&[], 0.5), None);
    }

    /// The pacing sleep never wakes early, nor very late (20 ms: the bound of a CI core shared
    /// with other work; the spun end makes it microseconds on an idle one).
    #[test]
    fn sleep_until_is_never_early() {
        for us in [50, 500, 3000] {
            let at = Instant::now() + Duration::from_micros(us);
            sleep_until(at);
            let late = Instant::now().saturating_duration_since(at);
            assert!(Instant::now() >= at);
            assert!(late < Duration::from_millis(20), "{late:?} late for a {us} µs sleep");
        }
    }
}
