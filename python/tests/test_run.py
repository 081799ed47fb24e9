"""run(): the summary, the samples, recordings, Python correction laws through the same
pipeline, exceptions in them, Ctrl-C, the GIL and the progress bar."""

import json
import math
import os
import signal
import threading
import time
import traceback

import numpy as np
import pytest

import gyro_rig as g

from conftest import rig_json, without_wall_time


def short(name="positional", *sets):
    s = g.Scenario.builtin(name).set({"sim.duration_s": 20, "sim.settle_s": 5})
    for kv in sets:
        s.set(kv)
    return s


class Positional:
    """The built-in positional law M = −ε·H·s written in Python (k = ε·H first, as LinearLaw)."""

    name = "positional"

    def __init__(self, eps_per_s):
        self.eps_per_s = eps_per_s

    def torques(self, i):
        k = self.eps_per_s * i.h_n_m_s
        return (-(0.0 * 0.0 + k * i.reading_rad), 0.0)


def test_samples_are_numpy_series_of_the_run():
    s = short()
    run = g.run(s)
    smp = run.samples
    n = len(smp["t_s"])
    # One observation at t = 0 and one per 1/record_hz after it.
    assert n == round(20 * s.get("sim.record_hz")) + 1
    assert smp["t_s"][0] == 0.0 and math.isclose(smp["t_s"][-1], 20.0)
    for name in ("alpha_rad", "beta_rad", "sensor_rad", "torque_n_m", "inner_torque_n_m", "pitch_rad", "gimbal_error_rad"):
        assert smp[name].dtype == np.float64 and smp[name].shape == (n,), name
    assert smp["deck_q"].shape == (n, 6) and smp["deck_qd"].shape == (n, 6) and smp["h_level"].shape == (n, 3)
    # The deck's pitch column is the pitch series; its rate is the derivative of its angle
    # (central differences at 50 Hz of a 1 rad/s sinusoid: error ≈ (σ·dt)²/6 ≈ 7e-5 relative;
    # bound 3e-4 of the amplitude).
    assert np.array_equal(smp["deck_q"][:, 4], smp["pitch_rad"])
    dt = smp["t_s"][1] - smp["t_s"][0]
    rate = (smp["pitch_rad"][2:] - smp["pitch_rad"][:-2]) / (2 * dt)
    amp = math.radians(s.get("motion.pitch_amplitude_deg"))
    assert np.max(np.abs(rate - smp["deck_qd"][1:-1, 4])) < 3e-4 * amp
    # H is a unit vector and β is its elevation.
    assert np.allclose(np.linalg.norm(smp["h_level"], axis=1), 1.0, atol=1e-12)
    assert np.allclose(np.arcsin(smp["h_level"][:, 2]), smp["beta_rad"], atol=1e-12)
    # Positional correction: M = −ε·H·s. The torque is the one held over the last step, from
    # the reading at its middle; the observed reading is at its end, half a step (1/600 s) on:
    # at σ = 1 rad/s they differ by at most σ·dt/2 ≈ 1.7e-3 of the amplitude (bound 5e-3).
    h = run.summary["model"]["h_n_m_s"]
    eps = s.get("correction.epsilon_per_s")
    m = -eps * h * smp["sensor_rad"][1:]
    assert np.max(np.abs(smp["torque_n_m"][1:] - m)) < 5e-3 * np.max(np.abs(m))
    assert not np.any(np.isfinite(smp["velocity_estimate_m_s"]))  # no integrator
    assert repr(run).startswith("Run('paper-positional-phase0'")


def test_recording_and_files_as_the_cli(tmp_path):
    s = short()
    run = g.run(s, record=True, out=tmp_path)
    assert run.recording == str(tmp_path / "paper-positional-phase0.rrd")
    assert os.path.getsize(run.recording) > 10_000
    written = json.loads((tmp_path / "paper-positional-phase0.json").read_text())
    assert without_wall_time(written) == without_wall_time(run.summary) | {"recording": run.recording}
    assert (tmp_path / "paper-positional-phase0-azimuth.png").is_file()
    # A different run under the same name is refused as on the command line, unless forced.
    other = short().set("motion.roll_phase_deg", 90)
    with pytest.raises(g.ScenarioError, match="--force"):
        g.run(other, out=tmp_path)
    g.run(other, out=tmp_path, force=True)


SAME_PIPELINE = {
    # The digital layer's sample-and-hold, the sensor's bias, noise and resolution, a torque limit.
    "digital layer": ("positional", {"correction.sample_hz": 50, "sensor.bias_deg": 0.01, "sensor.noise_deg_rms": 0.02,
                                     "sensor.resolution_deg": 0.001, "correction.max_torque_n_m": 2e-4}),
    # A coordinated turn of a moving vehicle on the rotating Earth at 40° N.
    "turn": ("turn-coordinated-positional", {"vehicle.profile": [{"t_s": 5.0, "turn_rate_deg_s": 3.0}],
                                             "vehicle.latitude_deg": 40, "vehicle.earth_rotation": True}),
    # An irregular sea read by the pendulum.
    "sea, pendulum": ("sea-state-moderate", {"sensor.kind": "pendulum"}),
}


@pytest.mark.parametrize("case", list(SAME_PIPELINE))
def test_a_python_law_runs_through_the_same_pipeline(case):
    """The built-in positional law written in Python gives the built-in law's summary and
    samples bit for bit, so every stage between reading and torque is the pipeline's."""
    name, sets = SAME_PIPELINE[case]
    s = g.Scenario.builtin(name).set({"sim.duration_s": 20, "sim.settle_s": 5, **sets})
    builtin = g.run(s)
    mine = g.run(s, law=Positional(s.get("correction.epsilon_per_s")))
    assert without_wall_time(mine.summary) == without_wall_time(builtin.summary)
    for k in builtin.samples:
        assert np.array_equal(mine.samples[k], builtin.samples[k], equal_nan=True), k


class Integrating:
    """An integrating law with the optional methods: starts aligned, reports its state."""

    def __init__(self):
        self.integral = 0.0
        self.aligned = None

    def align_velocity(self, v):
        self.aligned = v

    def integral_rad_s(self):
        return self.integral

    def velocity_estimate_m_s(self):
        return 1000.0 * self.integral

    def torques(self, i):
        self.integral += i.reading_rad * i.dt_s
        return (-i.h_n_m_s * (0.1 * i.reading_rad + 1e-6 * self.integral), 1e-7)


def test_optional_methods_and_inner_torque():
    law = Integrating()
    run = g.run(short("none"), law=law)
    assert run.summary["mode"] == "Integrating"  # the class name when there is no `name`
    assert law.aligned == 0.0
    assert run.summary["velocity_estimate_m_s"] == 1000.0 * law.integral
    assert np.array_equal(run.samples["integral_rad_s"][1:] * 1000.0, run.samples["velocity_estimate_m_s"][1:])
    assert np.all(run.samples["inner_torque_n_m"][1:] == 1e-7)


class Failing:
    def torques(self, i):
        if i.t_s > 2.0:
            return 1.0 / 0.0
        return (0.0, 0.0)


def test_an_exception_in_the_law_stops_the_run_with_its_traceback(tmp_path):
    with pytest.raises(g.LawError) as e:
        g.run(short(), law=Failing(), out=tmp_path)
    cause = e.value.__cause__
    assert isinstance(cause, ZeroDivisionError)
    assert "return 1.0 / 0.0" in "".join(traceback.format_exception(type(cause), cause, cause.__traceback__))
    partial = e.value.run.summary
    # Stopped at the next observation after t = 2 s (50 Hz), partial results kept and marked.
    assert partial["interrupted"] and 2.0 < partial["sim_time_s"] <= 2.0 + 0.02 + 1e-9
    assert any("ZeroDivisionError" in w for w in partial["warnings"])
    assert json.loads((tmp_path / "paper-positional-phase0.json").read_text())["interrupted"]


def test_a_law_returning_something_else_is_a_type_error():
    class Bad:
        def torques(self, i):
            return 1.0

    with pytest.raises(g.LawError) as e:
        g.run(short(), law=Bad())
    assert isinstance(e.value.__cause__, TypeError) and "two floats" in str(e.value.__cause__)
    with pytest.raises(TypeError, match="torques"):
        g.run(short(), law=object())


@pytest.mark.parametrize("law", [None, Positional(0.1)], ids=["built-in law", "python law"])
def test_ctrl_c_stops_promptly_and_keeps_the_partial_run(tmp_path, law):
    s = g.Scenario.builtin("positional").set("sim.duration_s", 3000)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(g.Interrupted) as e:
        g.run(s, out=tmp_path, law=law)
    elapsed = time.perf_counter() - t0
    partial = e.value.run.summary
    assert isinstance(e.value, KeyboardInterrupt)
    assert partial["interrupted"] and 0 < partial["sim_time_s"] < 3000
    # Promptly: within the poll slice and one observation of SIGINT (1 s + 0.1 s + 0.02 s
    # simulated); 2 s of slack for a busy machine.
    assert elapsed < 3.0, elapsed
    assert json.loads((tmp_path / "paper-positional-phase0.json").read_text())["interrupted"]
    assert len(e.value.run.samples["t_s"]) == round(partial["sim_time_s"] * 50) + 1


def test_ctrl_c_in_a_sweep_keeps_the_finished_points():
    s = g.Scenario.builtin("positional").set("sim.duration_s", 3000)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(g.Interrupted) as e:
        g.sweep(s, {"motion.roll_phase_deg": [0, 90, 180]}, jobs=1)
    sw = e.value.result
    assert sw.partial
    assert sw.columns["status"][0].startswith("interrupted at") and len(sw.columns["index"]) == 1


def test_two_runs_in_two_threads_overlap():
    """The GIL is released while MuJoCo steps: two runs in two threads run at once, so the sum
    of their wall times exceeds the time both took (serialised runs: sum ≤ elapsed)."""
    s = g.Scenario.builtin("positional").set("sim.duration_s", 60)
    walls = []

    def one():
        walls.append(g.run(s).summary["wall_time_s"])

    threads = [threading.Thread(target=one) for _ in range(2)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    elapsed = time.perf_counter() - t0
    print(f"two threads: walls {walls}, elapsed {elapsed:.2f} s")
    # Fully overlapped the sum is 2× elapsed; 1.3× leaves room for the ends not overlapping.
    assert sum(walls) > 1.3 * elapsed, (walls, elapsed)


def test_progress_bar(capsys):
    g.run(short(), progress=True)
    err = capsys.readouterr().err
    assert "20/20" in err and "paper-positional-phase0" in err, err
