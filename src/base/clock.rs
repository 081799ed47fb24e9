//! The clocks of a bench: process CPU time (insensitive to the machine's other users) and wall
//! time, started together; one timed loop; and the slot in which a run leaves the time of its
//! stepping loop for the caller that asked for it ([`LoopTime`]).

use std::sync::Mutex;
use std::time::Instant;

/// CPU time of the whole process, all its threads (rerun's included), in seconds.
pub fn process_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Wall and process-CPU clocks started together.
pub struct Clock {
    wall: Instant,
    cpu_s: f64,
}

impl Clock {
    /// Starts the clocks now.
    pub fn start() -> Clock {
        Clock { cpu_s: process_cpu_s(), wall: Instant::now() }
    }
    /// (wall, cpu) seconds since start.
    pub fn stop(&self) -> (f64, f64) {
        let wall = self.wall.elapsed().as_secs_f64();
        (wall, process_cpu_s() - self.cpu_s)
    }
}

/// One timed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub sim_s: f64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Process CPU time over the same interval (s): insensitive to other users of the machine.
    pub cpu_s: f64,
}

impl Timing {
    /// Wall µs per step.
    pub fn us_per_step(&self) -> f64 {
        1e6 * self.wall_s / self.steps as f64
    }
    /// CPU µs per step.
    pub fn cpu_us_per_step(&self) -> f64 {
        1e6 * self.cpu_s / self.steps as f64
    }
    /// Simulated seconds per wall second.
    pub fn sim_per_wall(&self) -> f64 {
        self.sim_s / self.wall_s
    }
}

/// Where a run leaves the wall and CPU time of its stepping loop alone (from its first step to
/// its last: no model loading, closed forms, summary or files), for a caller that hands one in
/// (`RunOptions::loop_time`; the bench, which compares that loop with the bare `mj_step`).
#[derive(Debug, Default)]
pub struct LoopTime(Mutex<Option<Timing>>);

impl LoopTime {
    /// Records the loop `clock` timed over `steps` steps of `dt_s`.
    pub fn record(&self, clock: &Clock, steps: u64, dt_s: f64) {
        let (wall_s, cpu_s) = clock.stop();
        let t = Timing { steps, sim_s: steps as f64 * dt_s, wall_s, cpu_s };
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(t);
    }

    /// The last loop recorded, if any.
    pub fn get(&self) -> Option<Timing> {
        *self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}
