"""Every Python call takes every instrument, through its trait: analytic, compare, run (its
summary and its own samples), sweep (its own columns), and a law the instrument cannot take
refused with ScenarioError, never dropped. The directional gyro's calls are held to the
command line in test_run.py and test_sweep.py; the gyro-compass's here.

What it costs: two runs of the reference compass (16 200 s, 3.24 M steps of 5 ms, about 36 s
each on the 2-core VM) for compare against the command line, and 1 200-s runs of the
short-period design for the others."""

import json
import math

import numpy as np
import pytest

import gyro_rig as g

from conftest import rig, rig_json

COMPASS = "gyrocompass-settle-45N"

#: The short-period design of tests/gyrocompass.rs (undamped period 600 s at 45° N, the
#: liquid's drag 2e-3 N·m·s/rad so that the nutation decays), sampled every 2 s, the window the
#: last 300 s.
SHORT = {
    "compass.design_period_s": 600,
    "compass.sphere_damping_n_m_s_rad": 0.002,
    "sim.duration_s": 1200,
    "sim.settle_s": 900,
    "sim.record_hz": 0.5,
}

#: What every instrument's summary says (the shared head).
HEAD = {
    "scenario", "instrument", "sim_time_s", "steps", "wall_time_s", "timestep_s", "true_speed_m_s",
    "deck_tracking_error_rad", "deck_tracking_error_m", "estimation_window_s", "diverged",
    "diverged_at_s", "divergence_reason", "interrupted", "stopped_by_controller", "controller",
    "recording", "warnings", "provenance",
}


def short_compass():
    return g.Scenario.builtin(COMPASS).set(SHORT)


def short_gyro():
    return g.Scenario.builtin("positional").set({"sim.duration_s": 20, "sim.settle_s": 5})


class Positional:
    """A correction law of the directional gyro's interface."""

    def torques(self, i):
        return (-0.1 * i.h_n_m_s * i.reading_rad, 0.0)


def test_analytic_and_compare_of_the_reference_compass_equal_the_command_line():
    s = g.Scenario.builtin(COMPASS)
    assert s.instrument == "gyrocompass"
    cli = json.loads(rig("analytic", "--scenario", COMPASS).stdout)
    mine = g.analytic(s)
    assert mine == cli
    assert mine["instrument"] == "gyrocompass" and mine["period_s"] > 5000.0
    cli = rig_json("compare", "--scenario", COMPASS, "--json")
    mine = g.compare(s)
    assert mine == cli
    assert mine["instrument"] == "gyrocompass"
    assert set(mine["closed_form"]) == set(mine["multibody"]) >= {"heading_error_deg", "period_s"}


def test_a_compass_run_has_its_own_summary_and_samples():
    run = g.run(short_compass())
    s = run.summary
    assert s["instrument"] == "gyrocompass" and not s["diverged"]
    # No key of the gyro's summary but the shared head's: no gyro field, not even null.
    gyro = g.run(short_gyro()).summary
    assert "instrument" not in gyro
    # Each has its own `analytic` block, whose keys do not meet.
    own = set(gyro) - HEAD - {"analytic"}
    assert not own & set(s), own & set(s)
    assert not set(gyro["analytic"]) & set(s["analytic"])
    # Its own series: the spin axis in the level frame and the heading error, every 2 s.
    assert set(run.samples) == {"t_s", "azimuth_rad", "tilt_rad", "heading_error_rad"}
    t = run.samples["t_s"]
    assert len(t) == 601 and t[-1] == 1200.0
    # The summary's heading error is the window's mean of the series (1e-12: the order of the
    # mean and the conversion to degrees).
    window = t >= 900.0
    mean = np.degrees(run.samples["heading_error_rad"][window]).mean()
    assert math.isclose(mean, s["heading_error_deg"], rel_tol=1e-12), (mean, s["heading_error_deg"])
    assert "instrument gyrocompass" in repr(run) and "heading error" in repr(run)
    assert "instrument directional-gyro" in repr(g.run(short_gyro()))


def test_a_python_law_the_compass_cannot_take_is_refused():
    # The reference compass is pendulous: no torquers for a law (the electric design's law
    # in Python is test_outside_laws.py).
    class Zero:
        def actuate(self, o):
            return (0.0, 0.0)

    with pytest.raises(g.ScenarioError, match='compass.design = "pendulous" takes no law'):
        g.run(short_compass(), law=Zero())
    # A law of the directional gyro's interface is not one of the compass's.
    with pytest.raises(TypeError, match="electric gyro-compass torquers.*actuate"):
        g.run(short_compass(), law=Positional())
    # The gyro takes it.
    assert g.run(short_gyro(), law=Positional()).summary["mode"] == "Positional"


@pytest.mark.parametrize("instrument", ["gyrocompass", "directional-gyro"])
def test_a_sweep_has_its_instruments_columns(tmp_path, instrument):
    s, key = (short_compass(), "motion.heading_deg") if instrument == "gyrocompass" else (short_gyro(), "motion.roll_phase_deg")
    sw = g.sweep(s, {key: [0, 90]}, jobs=2, out=tmp_path)
    header = (tmp_path / "sweep.csv").read_text().splitlines()[0].split(",")
    assert list(sw.columns) == [c for c in header if c != "warnings"]
    measured = "heading_error_deg" if instrument == "gyrocompass" else "drift_deg_per_h"
    other = "drift_deg_per_h" if instrument == "gyrocompass" else "heading_error_deg"
    assert measured in sw.columns and other not in sw.columns
    rows = sw.result["rows"]
    assert all(r["status"] == "ok" for r in rows), rows
    assert np.array_equal(sw.columns[measured], [r[measured] for r in rows])
    assert sw.statistics[measured]["n"] == 2
