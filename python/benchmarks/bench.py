"""Speed of the Python package, measured against baselines in the same run (not a test):

1. a correction law written in Python against the same law in Rust (the built-in positional
   law, M = −ε·H·s) on the paper's 300-s positional case (`Scenario.builtin("positional")`);
2. `gyro_rig.run()` of the built-in law against `rig run --mode positional` (the binary of the
   same build, `--no-record --no-plots --json`), end to end.

Variants alternate, REPS times each; medians of process CPU time (what the machine's other
users change least) and of wall time are printed with the machine and its load.

    .venv/bin/python python/benchmarks/bench.py [REPS]      # default 3
"""

import json
import os
import pathlib
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import gyro_rig as g

ROOT = pathlib.Path(__file__).resolve().parents[2]
RIG = ROOT / "target" / "release" / "rig"


class Positional:
    """The built-in positional law in Python: the same operations in the same order."""

    name = "positional"

    def __init__(self, eps_per_s):
        self.eps_per_s = eps_per_s

    def torques(self, i):
        k = self.eps_per_s * i.h_n_m_s
        return (-(0.0 * 0.0 + k * i.reading_rad), 0.0)


def in_process(scenario, law=None):
    c0, w0 = time.process_time(), time.perf_counter()
    run = g.run(scenario, law=law)
    return time.process_time() - c0, time.perf_counter() - w0, run.summary


def cli(out):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    p = subprocess.run([str(RIG), "run", "--mode", "positional", "--no-record", "--no-plots", "--json", "--out", out],
                       capture_output=True, text=True, check=True)
    wall = time.perf_counter() - w0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, wall, json.loads(p.stdout)


def machine():
    model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} cores ({model}), Python {platform.python_version()}"


def main(reps):
    s = g.Scenario.builtin("positional")
    eps = s.get("correction.epsilon_per_s")
    times = {k: [] for k in ("rust law", "python law", "gyro_rig.run", "rig run")}
    drifts = {}
    with tempfile.TemporaryDirectory() as out:
        for _ in range(reps):
            for name, f in (
                ("rust law", lambda: in_process(s)),
                ("python law", lambda: in_process(s, Positional(eps))),
                ("gyro_rig.run", lambda: in_process(s)),
                ("rig run", lambda: cli(out)),
            ):
                cpu, wall, summary = f()
                times[name].append((cpu, wall, summary["wall_time_s"]))
                drifts[name] = summary["drift_deg_per_h"]
    load = os.getloadavg()
    print(f"machine: {machine()}; load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}")
    print(f"paper positional case: {s.get('sim.duration_s')} s simulated, dt = {s.get('sim.timestep_s')} s; {reps} alternating repetitions, medians")
    print(f"{'variant':<14} {'CPU (s)':>8} {'wall (s)':>9} {'run wall (s)':>13}  drift (deg/h)")
    med = {}
    for name, rows in times.items():
        cpu, wall, inner = (statistics.median(r[k] for r in rows) for k in range(3))
        med[name] = (cpu, wall, inner)
        print(f"{name:<14} {cpu:8.3f} {wall:9.3f} {inner:13.3f}  {drifts[name]}")
    ratio = lambda a, b, k: med[a][k] / med[b][k]
    print(f"python law / rust law: CPU {ratio('python law', 'rust law', 0):.3f}×, wall {ratio('python law', 'rust law', 1):.3f}× (target ≤ 1.5×)")
    print(f"gyro_rig.run / rig run: CPU {ratio('gyro_rig.run', 'rig run', 0):.3f}×, wall {ratio('gyro_rig.run', 'rig run', 1):.3f}×, "
          f"inside the run {ratio('gyro_rig.run', 'rig run', 2):.3f}× (target within 2%)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
