//! The directional gyro's bench report as the human table.

use crate::instrument::bench::VariantReport;
use crate::instrument::bench::table::{
    RATIOS_NOTE, setup_line, variant_heading, variant_row, whole_run_line,
};
use crate::instruments::directional_gyro::bench::budget::INTEGRAL_RUN_SIM_S;
use crate::instruments::directional_gyro::bench::report::BenchReport;

impl BenchReport {
    /// The human table.
    pub fn table(&self) -> String {
        let mut out = format!(
            "bench: {} — {} at dt = {} s (ω_n·dt = {:.3}), {} s simulated per variant, median of {} reps\n\n",
            self.scenario,
            self.integrator,
            self.timestep_s,
            self.nutation_dt,
            self.duration_s,
            self.reps
        );
        let bare_cpu = self.bare.cpu_us_per_step;
        let row = |name: &str, v: &VariantReport, r: f64, rw: f64| {
            variant_row(name, v, bare_cpu, (r, rw))
        };
        out += &variant_heading();
        out += &row("(a) bare mj_step", &self.bare, 1.0, 1.0);
        out += &row(
            "(b) rig loop, no recording",
            &self.rig,
            self.ratio_rig_over_bare,
            self.ratio_rig_over_bare_wall,
        );
        out += &row(
            "(c) rig loop, recording",
            &self.recording,
            self.ratio_recording_over_bare,
            self.ratio_recording_over_bare_wall,
        );
        match (&self.simplified, self.ratio_simplified_over_bare) {
            (Some(v), Some(r)) => {
                out += &row(
                    "(d) simplified ODE (own step)",
                    v,
                    r,
                    self.bare.sim_s_per_wall_s / v.sim_s_per_wall_s,
                )
            }
            _ => {
                out += &format!(
                    "{:<34} missing: {}\n",
                    "(d) simplified ODE",
                    self.simplified_missing.as_deref().unwrap_or("")
                )
            }
        }
        out += RATIOS_NOTE;
        out += &whole_run_line(self.ratio_run_over_bare, self.ratio_recording_run_over_bare);
        out += &setup_line(1e3 * self.setup_s, "wall", self.load_average);
        if let Some(p) = &self.parallel {
            out += &p.line();
        }
        out += &format!(
            "recording over the rig loop (c/b, CPU): {:.3}\n",
            self.ratio_recording_over_rig
        );
        let b = &self.budget;
        let ok = |x: bool| if x { "ok" } else { "OVER" };
        out += &format!(
            "budget: b/a {:.3} (limit {}) {}; c/a {:.3} (limit {}) {}; {} s run (projected, recording) {:.1} s (limit {} s) {}",
            self.ratio_rig_over_bare,
            b.rig_over_bare_max,
            ok(b.rig_ok),
            self.ratio_recording_over_bare,
            b.recording_over_bare_max,
            ok(b.recording_ok),
            INTEGRAL_RUN_SIM_S,
            b.integral_run_projected_wall_s,
            b.integral_run_wall_max_s,
            ok(b.integral_run_ok)
        );
        if let (Some(p), Some(x)) = (&self.parallel, b.two_job_ok) {
            out += &format!(
                "; {}-job speed-up {:.2} (at least {:.1}) {}",
                p.threads,
                p.speedup,
                b.two_job_speedup_min * p.threads as f64 / 2.0,
                ok(x)
            );
        }
        out += "\n";
        out += &self.speedup.table();
        if let Some(f) = &self.frontier {
            out += &f.table();
        }
        if let Some(rows) = &self.scaling {
            out += "\nscaling of the rig loop (b), median wall and CPU time:\n";
            out += &format!(
                "{:>12} {:>12} {:>10} {:>10} {:>10} {:>12}\n",
                "sim s", "dt s", "steps", "wall s", "CPU s", "CPU µs/step"
            );
            for r in rows {
                out += &format!(
                    "{:>12} {:>12} {:>10} {:>10.3} {:>10.3} {:>12.3}\n",
                    r.duration_s, r.timestep_s, r.steps, r.wall_s, r.cpu_s, r.cpu_us_per_step
                );
            }
        }
        out
    }
}
