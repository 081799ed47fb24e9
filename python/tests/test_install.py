"""The package as installed: imported from outside the checkout, MuJoCo and the shipped data
carried in the wheel, and the command line's numbers from Python."""

import json
import pathlib
import subprocess

import gyro_rig as g

from conftest import ROOT, python, rig_json, without_wall_time


def test_imports_from_outside_the_checkout_with_mujoco_in_the_package(tmp_path):
    out = python(
        "import gyro_rig, gyro_rig._native as n, os; print(gyro_rig.__file__); print(n.__file__)",
        cwd=tmp_path,
    )
    init, native = out.split()
    package = pathlib.Path(init).parent
    # The installed package, not python/gyro_rig/ of the checkout.
    assert ROOT / "python" not in package.parents and package != ROOT / "python" / "gyro_rig", package
    # The extension finds MuJoCo in its own folder (its rpath is $ORIGIN), not in third_party/.
    ldd = subprocess.run(["ldd", native], capture_output=True, text=True, check=True).stdout
    line = next(l for l in ldd.splitlines() if "libmujoco" in l)
    assert str(package) in line and "third_party" not in line, line
    # The built-in scenarios and models are carried inside the extension, as inside `rig`.
    assert "relay-erection" in g.Scenario.builtins() and "sea-state-moderate" in g.Scenario.builtins()


def test_the_paper_positional_case_from_python_equals_rig_run(tmp_path):
    """docs/install.md's check: the drift printed from Python is `rig run --mode positional`'s,
    and the summary equals the command line's field by field (wall time aside)."""
    code = "import gyro_rig as g; print(g.run(g.Scenario.builtin('positional')).summary['drift_deg_per_h'])"
    printed = python(code, cwd=tmp_path).strip()
    cli = rig_json("run", "--mode", "positional", "--json", "--no-record", "--no-plots", "--out", tmp_path / "cli")
    assert printed == repr(cli["drift_deg_per_h"]), (printed, cli["drift_deg_per_h"])
    mine = g.run(g.Scenario.builtin("positional")).summary
    assert without_wall_time(mine) == without_wall_time(cli)


def test_a_shipped_scenario_with_a_model_beside_it_runs_from_anywhere(tmp_path):
    """marine-positional-phase0 runs the marine model, which the package carries."""
    s = g.Scenario.builtin("marine-positional-phase0").set({"sim.settle_s": 1, "sim.duration_s": 2})
    assert s.origin == "built-in scenario marine-positional-phase0"
    out = python(
        "import gyro_rig as g; s = g.Scenario.builtin('marine-positional-phase0')"
        ".set({'sim.settle_s': 1, 'sim.duration_s': 2}); print(g.run(s).summary['steps'])",
        cwd=tmp_path,
    )
    assert int(out) == round(2 / s.get("sim.timestep_s"))
