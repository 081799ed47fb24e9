"""The deck's motion from a Python callable (`run(scenario, motion=…)`, motion.source = "inputs"):
the same run as the lock-step link's motion frames with the same motion, and every way the
callable can fail or be refused."""

import json
import math
import subprocess
import sys

import pytest

import gyro_rig as g

from conftest import ROOT, rig_binary

SHIP = ROOT / "examples" / "cosim" / "ship-inputs-positional.toml"
A = math.radians(2.864789)  # the paper's rolling, as examples/lockstep_positional.py --rolling


def rolling(t):
    """The paper's rolling as examples/lockstep_positional.py --rolling gives it (its formulas)."""
    p, r = A * math.sin(t), A * 1.0 * math.cos(t)
    return {"pitch_rad": p, "pitch_rate_rad_s": r, "roll_rad": p, "roll_rate_rad_s": r}


def short(*sets):
    s = g.Scenario.load(SHIP).set({"sim.duration_s": 2, "sim.settle_s": 1})
    for kv in sets:
        s.set(kv)
    return s


def test_a_callable_gives_the_lockstep_links_run_bit_for_bit(tmp_path):
    """The callable and a lock-step client answering the rig's motion requests with the same
    rolling (and the positional law, which equals the built-in one to the bit) feed the deck the
    same samples at the same times: the summaries are equal in every measured number."""
    ran = g.run(g.Scenario.load(SHIP), motion=rolling).summary
    serve = subprocess.Popen([rig_binary(), "serve", "--scenario", SHIP, "--listen", "127.0.0.1:0", "--json", "--no-record",
                              "--no-plots", "--out", tmp_path / "served"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    address = serve.stderr.readline().split("listening on ")[1].split()[0]
    client = subprocess.run([sys.executable, ROOT / "examples" / "lockstep_positional.py", address, "--quiet", "--rolling"],
                            capture_output=True, text=True, timeout=120)
    stdout, stderr = serve.communicate(timeout=120)
    assert client.returncode == 0 and serve.returncode == 0, (client.stderr, stderr)
    served = json.loads(stdout)
    for key in ("drift_deg_per_h", "tilt_amplitude_deg", "azimuth_swing_deg", "tilt_mean_deg", "gimbal_error_amplitude_deg",
                "deck_tracking_error_rad", "steps", "estimation_window_s", "analytic"):
        assert ran[key] == served[key], key
    m, n = ran["motion_inputs"], served["motion_inputs"]
    assert m["feed"] == "Python callable rolling" and n["feed"].startswith("lock-step client"), (m, n)
    assert {k: v for k, v in m.items() if k != "feed"} == {k: v for k, v in n.items() if k != "feed"}
    assert m["samples"] == 3001 and m["inputs_at"] == "end"


def test_a_sequence_of_all_twelve_is_the_same_as_the_dict():
    names = ["pitch_rad", "pitch_rate_rad_s", "roll_rad", "roll_rate_rad_s", "heading_rad", "heading_rate_rad_s",
             "heave_m", "heave_rate_m_s", "north_m", "north_velocity_m_s", "east_m", "east_velocity_m_s"]
    as_list = g.run(short(), motion=lambda t: [rolling(t).get(n, 0.0) for n in names]).summary
    as_dict = g.run(short(), motion=rolling).summary
    assert as_list["tilt_amplitude_deg"] == as_dict["tilt_amplitude_deg"] and as_list["steps"] == as_dict["steps"]


def test_an_exception_in_the_callable_stops_the_run_with_it():
    def failing(t):
        if t > 0.5:
            raise ZeroDivisionError("the ship sank")
        return rolling(t)

    with pytest.raises(g.MotionError) as e:
        g.run(short(), motion=failing)
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    partial = e.value.run.summary
    # Stopped at the control instant whose motion it could not give (50 Hz: the one after 0.5 s
    # asks for the state at its step's end), what ran kept.
    assert 0.48 < partial["sim_time_s"] <= 0.5 + 1e-9, partial["sim_time_s"]
    assert "the ship sank" in partial["stopped_by_controller"]
    # At t = 0, before the run: the exception itself.
    with pytest.raises(ZeroDivisionError):
        g.run(short(), motion=lambda t: 1 / 0)


def test_what_is_not_a_state_is_named():
    with pytest.raises(g.MotionError) as e:
        g.run(short(), motion=lambda t: {**rolling(t), "yaw_rad": 0.0} if t > 0 else rolling(t))
    assert isinstance(e.value.__cause__, ValueError) and "yaw_rad" in str(e.value.__cause__)
    with pytest.raises(ValueError, match="returned 3 floats; the motion inputs are 12"):
        g.run(short(), motion=lambda t: [0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="a dict of the motion inputs by name"):
        g.run(short(), motion=lambda t: "calm")
    with pytest.raises(TypeError, match="callable"):
        g.run(short(), motion=3.0)


def test_a_motion_where_none_is_taken_is_refused():
    # A prescribed motion refuses a feed, the compass's as the gyro's; an inputs scenario
    # refuses a run without one.
    with pytest.raises(g.ScenarioError, match="prescribes the deck's motion"):
        g.run(g.Scenario.builtin("positional").set({"sim.duration_s": 2, "sim.settle_s": 1}), motion=rolling)
    with pytest.raises(g.ScenarioError, match="this command has none"):
        g.run(short())
    with pytest.raises(g.ScenarioError, match="prescribes the deck's motion"):
        g.run(g.Scenario.builtin("gyrocompass-settle-45N"), motion=rolling)


def test_the_compass_steams_through_a_speed_change_from_a_python_callable(tmp_path):
    """The compass of gyrocompass-speed-change, its ship's track from a Python callable (the
    velocity North and its integral), deflects as on the built-in manoeuvre: its heading error
    at every sample equals the prescribed run's within the interpolation's error, and the
    summary says the motion was received."""
    sets = {"sim.duration_s": 300, "sim.settle_s": 250}
    prescribed = g.run(g.Scenario.builtin("gyrocompass-speed-change").set(sets))
    text = (ROOT / "scenarios" / "gyrocompass-speed-change.toml").read_text()
    kept = text.split("[motion]")[0] + "[compass]" + text.split("[compass]")[1]
    path = tmp_path / "speed-change-inputs.toml"
    path.write_text(kept + '[motion]\nsource = "inputs"\noffset_m = 2.0\n'
                    "[vehicle]\nlatitude_deg = 45.0\nearth_rotation = true\n")
    a, t0, t1 = 0.10289, 100.0, 200.0

    def ship(t):
        if t <= t0:
            north, v = 0.0, 0.0
        elif t <= t1:
            north, v = 0.5 * a * (t - t0) ** 2, a * (t - t0)
        else:
            north, v = 0.5 * a * (t1 - t0) ** 2 + a * (t1 - t0) * (t - t1), a * (t1 - t0)
        return {"north_m": north, "north_velocity_m_s": v}

    fed = g.run(g.Scenario.load(path).set(sets), motion=ship)
    assert fed.summary["motion_inputs"]["interpolation"].startswith("piecewise-cubic Hermite")
    he, he0 = fed.samples["heading_error_rad"], prescribed.samples["heading_error_rad"]
    assert len(he) == len(he0)
    worst = max(abs(x - y) for x, y in zip(he, he0))
    # Measured 3.9e-9° (6.9e-11 rad) in tests/motion_inputs.rs with the same track fed in Rust:
    # the Hermite is exact on the piecewise-quadratic track but over the steps holding the
    # acceleration's jumps. About 3× that.
    assert worst < 2e-10, worst
