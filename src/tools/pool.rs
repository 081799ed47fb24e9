//! The work queue under sweeps and test programmes: items taken in the order given by
//! `jobs` worker threads, each item's result handed over as it finishes. On SIGINT/SIGTERM
//! ([`crate::base::interrupt`]) no new item starts; running items stop by themselves (a run
//! checks the flag at its observation times).

use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs `work(k)` for `k` in `0..n` on `jobs` threads (at least one, at most `n`), taking the
/// items in that order, and calls `done(k, result)` on the worker's thread as each finishes.
/// No new item starts once SIGINT/SIGTERM arrived or `stop()` says so. Returns how many items
/// were started (fewer than `n` after a stop).
pub fn run_queue<T>(
    n: usize,
    jobs: usize,
    stop: impl Fn() -> bool + Sync,
    work: impl Fn(usize) -> T + Sync,
    done: impl Fn(usize, T) + Sync,
) -> usize {
    let next = AtomicUsize::new(0);
    let started = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(n.max(1)) {
            scope.spawn(|| {
                loop {
                    if crate::base::interrupt::requested().is_some() || stop() {
                        break;
                    }
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    if k >= n {
                        break;
                    }
                    started.fetch_add(1, Ordering::SeqCst);
                    let result = work(k);
                    done(k, result);
                }
            });
        }
    });
    started.into_inner()
}

/// CPU time of the calling thread (s): what one item cost, whatever the other threads do.
pub fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// Every item runs exactly once, whatever the number of threads, and each result reaches
    /// `done` with its own index.
    #[test]
    fn every_item_once_on_any_number_of_threads() {
        for jobs in [1, 2, 5, 64] {
            let seen = Mutex::new(vec![0usize; 37]);
            let started = run_queue(
                37,
                jobs,
                || false,
                |k| k * k,
                |k, r| {
                    assert_eq!(r, k * k);
                    seen.lock().unwrap()[k] += 1;
                },
            );
            assert_eq!(started, 37);
            assert!(seen.into_inner().unwrap().iter().all(|&c| c == 1), "jobs {jobs}");
        }
        assert_eq!(run_queue(0, 4, || false, |k| k, |_, _| panic!("no items")), 0);
    }

    /// A busy loop's thread CPU time grows; the clock is per thread.
    #[test]
    fn thread_cpu_time_grows_with_work() {
        let t0 = thread_cpu_s();
        let mut x = 0u64;
        for i in 0..20_000_000u64 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
        }
        std::hint::black_box(x);
        assert!(thread_cpu_s() > t0, "CPU time did not advance");
    }
}
