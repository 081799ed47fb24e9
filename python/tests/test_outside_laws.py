"""Every instrument's law in Python: a law over the instrument's own controller interface
(``gyro_rig.interface``) that re-implements its built-in law gives the built-in run's
summary numbers to 1e-9 relative — the electric gyro-compass's filter and torquers, the
vertical gyro's constant-rate law (with fast erection) and proportional law (with the turn
cut-out) — and a law an instrument cannot take is refused with the reason.

The laws' arithmetic is the built-in's in the same order (the same libm's exp and hypot), so
the runs agree bit for bit; 1e-9 is the bound the rig promises a re-implemented law.

What it costs: six runs of 60–120 s of simulated time, about 8 s of CPU on the 2-core VM.
"""

import pathlib
import sys

import pytest

import gyro_rig as g

# The laws of the shipped lock-step client (its Erection reads the resolved scenario's
# [vertical] table, as the client gets it in the rig's hello): one re-implementation, run here
# in-process and in tests/python/test_lockstep_instruments.py over the socket.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "examples"))
from lockstep_interface import Electric, Erection  # noqa: E402

REL = 1e-9


def numbers(a, b, path="summary"):
    """Every number of two summaries, walked side by side, equal to REL relative (wall times,
    provenance and the controller's report aside: they say how the run was made)."""
    if isinstance(a, dict):
        for k, v in a.items():
            if k in ("wall_time_s", "provenance", "controller"):
                continue
            assert k in b, f"{path}.{k} missing"
            numbers(v, b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (v, w) in enumerate(zip(a, b)):
            numbers(v, w, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert abs(a - b) <= REL * max(abs(a), abs(b)), f"{path}: {a} vs {b}"
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


def same_as_built_in(s, law):
    built_in, outside = g.run(s), g.run(s, law=law)
    numbers(built_in.summary, outside.summary)
    return outside


def electric_compass(**sets):
    s = g.Scenario.builtin("gyrocompass-rolling-intercardinal-electric")
    return s.set({"sim.duration_s": 120, "sim.settle_s": 60, "sim.record_hz": 2, **sets})


def test_the_electric_compass_runs_its_law_in_python():
    s = electric_compass()
    name, observations, actuations = g.interface(s)
    assert [o[0] for o in observations][:4] == ["t_s", "dt_s", "apparent_tilt_rad", "tilt_rad"]
    assert [a[0] for a in actuations] == ["across_torque_n_m", "vertical_torque_n_m"]
    run = same_as_built_in(s, Electric())
    assert run.summary["provenance"]["scenario"]["compass"]["design"] == "electric"


def test_a_pendulous_compass_and_a_wrong_law_are_refused():
    with pytest.raises(g.ScenarioError, match=r'compass.design = "pendulous".*electric'):
        g.run(electric_compass(**{"compass.design": "pendulous"}), law=Electric())

    class Torques:
        def torques(self, i):
            return (0.0, 0.0)

    with pytest.raises(TypeError, match="actuate"):
        g.run(electric_compass(), law=Torques())


def test_an_exception_in_the_law_stops_the_run_and_is_handed_back():
    class Broken(Electric):
        def actuate(self, o):
            if o["t_s"] > 1.0:
                raise ZeroDivisionError("designed to fail")
            return super().actuate(o)

    with pytest.raises(g.LawError) as e:
        g.run(electric_compass(), law=Broken())
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert e.value.run.summary["sim_time_s"] < 120


def test_the_vertical_gyros_erection_laws_run_in_python():
    s = g.Scenario.builtin("vertical-erection-5deg").set({"sim.duration_s": 60, "sim.settle_s": 40})
    name, observations, actuations = g.interface(s)
    assert [a[0] for a in actuations] == ["rate_x_rad_s", "rate_y_rad_s"]
    same_as_built_in(s, Erection(s.to_dict()))
    for law in ["constant-rate", "proportional"]:
        s = g.Scenario.builtin("vertical-turn-360-3dps-cutout").set({"sim.duration_s": 60, "vertical.erection": law})
        same_as_built_in(s, Erection(s.to_dict()))
