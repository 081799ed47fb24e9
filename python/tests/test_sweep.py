"""sweep, compare and analytic: the command line's numbers, as NumPy columns and dicts."""

import json
import sys

import numpy as np
import pytest

import gyro_rig as g

from conftest import ROOT, rig, rig_json

SHORT = {"sim.duration_s": 20, "sim.settle_s": 5}
FILE = ROOT / "scenarios" / "paper-positional-phase0.toml"


def base():
    return g.Scenario.load(FILE).set(SHORT)


def cli_sets():
    return sum((["--set", f"{k}={v}"] for k, v in SHORT.items()), [])


def test_sweep_equals_rig_sweep(tmp_path):
    sw = g.sweep(base(), {"motion.roll_phase_deg": [0, 90]}, jobs=2, out=tmp_path / "py")
    rig("sweep", "--scenario", FILE, *cli_sets(), "--param", "motion.roll_phase_deg", "--values", "0,90",
        "--jobs", "2", "--out", tmp_path / "cli", "--json")
    cli = json.loads((tmp_path / "cli" / "sweep.json").read_text())
    mine = json.loads((tmp_path / "py" / "sweep.json").read_text())
    for r in cli["rows"] + mine["rows"] + sw.result["rows"]:
        r.pop("wall_time_s")
    assert mine["rows"] == cli["rows"] and sw.result["rows"] == cli["rows"]
    assert sw.statistics == cli["statistics"]
    c = sw.columns
    assert np.array_equal(c["motion.roll_phase_deg"], [0.0, 90.0])
    assert np.array_equal(c["drift_deg_per_h"], [r["drift_deg_per_h"] for r in cli["rows"]])
    assert list(c["status"]) == ["ok", "ok"]
    # pandas is installed in the test environment: a DataFrame of the same columns.
    assert list(sw.table.columns) == list(c) and sw.table["analytic.drift_deg_per_h"].tolist() == c["analytic.drift_deg_per_h"].tolist()
    # The gyro's old column names still index the same arrays and statistics for one release,
    # each with a FutureWarning naming the new name; an unknown name is still a KeyError.
    with pytest.warns(FutureWarning, match="'drift_multibody_deg_per_h' is now 'drift_deg_per_h'"):
        assert c["drift_multibody_deg_per_h"] is c["drift_deg_per_h"]
    with pytest.warns(FutureWarning, match="analytic.tilt_amplitude_deg"):
        assert sw.statistics["tilt_closed_form_deg"] == cli["statistics"]["analytic.tilt_amplitude_deg"]
    with pytest.raises(KeyError):
        c["drift_deg_per_hour"]


def test_sweep_without_pandas_and_with_cli_values(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    sw = g.sweep(base().set("sim.duration_s", 10), {"motion.roll_phase_deg": "0:90:90", "sensor.kind": ["ideal", "pendulum"]}, jobs=1)
    assert isinstance(sw.table, dict) and sw.table is sw.columns
    assert list(sw.columns["sensor.kind"]) == ["ideal", "pendulum", "ideal", "pendulum"]
    assert np.array_equal(sw.columns["motion.roll_phase_deg"], [0, 0, 90, 90])
    assert sw.statistics["drift_deg_per_h"]["n"] == 4


def test_a_bad_sweep_value_is_named_before_any_point_runs():
    with pytest.raises(g.ScenarioError, match="sweep point 1"):
        g.sweep(base(), {"motion.pitch_amplitude_deg": [1, 85]})


def test_compare_and_analytic_equal_the_cli():
    s = base()
    cli = rig_json("compare", "--scenario", FILE, *cli_sets(), "--json")
    assert g.compare(s) == cli
    p = rig("analytic", "--scenario", FILE, *cli_sets()).stdout
    assert g.analytic(s) == json.loads(p)
