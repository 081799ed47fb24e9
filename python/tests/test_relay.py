"""python/examples/relay.py, the relay law of examples/relay.rs written in Python, gives the
Rust example's drift."""

import importlib.util
import json
import subprocess
import sys

from conftest import ROOT, without_wall_time

SETS = ["--set", "sim.duration_s=120", "--set", "sim.settle_s=40"]


def relay_example_binary():
    path = ROOT / "target" / "release" / "examples" / "relay"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--example", "relay"], cwd=ROOT, check=True)
    return path


def test_python_relay_equals_the_rust_relay(tmp_path):
    rust_dir, py_dir = tmp_path / "rust", tmp_path / "py"
    rust_dir.mkdir()
    py_dir.mkdir()
    scenario = ROOT / "scenarios" / "relay-erection.toml"
    args = ["--scenario", str(scenario), *SETS, "--out", "out"]
    subprocess.run([str(relay_example_binary()), *args], cwd=rust_dir, check=True, capture_output=True)
    example = ROOT / "python" / "examples" / "relay.py"
    subprocess.run([sys.executable, str(example), *args], cwd=py_dir, check=True, capture_output=True)
    rust = json.loads((rust_dir / "out" / "relay-erection.json").read_text())
    py = json.loads((py_dir / "out" / "relay-erection.json").read_text())
    assert py["mode"] == rust["mode"] == "relay"
    # The same law in the same pipeline: the drift to 1e-9 relative (it is equal to the bit:
    # the law's arithmetic is the same operations in the same order).
    assert abs(py["drift_deg_per_h"] - rust["drift_deg_per_h"]) <= 1e-9 * abs(rust["drift_deg_per_h"])
    # And everything else but where the recording went and the wall time.
    for s in (rust, py):
        s.pop("recording")
    assert without_wall_time(py) == without_wall_time(rust)


def test_relay_law_cuts_out_on_a_fast_deck():
    """The example's law itself: with the cut-out below the deck rate of quadrature rolling
    (2.9°/s) it never erects; with the typical 5°/s it does."""
    spec = importlib.util.spec_from_file_location("relay", ROOT / "python" / "examples" / "relay.py")
    relay = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(relay)
    import gyro_rig as g
    import math

    s = g.Scenario.builtin("relay-erection").set({"motion.roll_phase_deg": 90, "sim.duration_s": 30, "sim.settle_s": 10})
    cut = relay.RelayLaw(math.radians(2.0 / 60.0), math.radians(0.1), math.radians(2.0))
    r_cut = g.run(s, law=cut)
    r_on = g.run(s, law=relay.RelayLaw.typical())
    assert cut.cut_out_s > 29.0
    # Erecting at 2°/min for 30 s takes 1° down to 0° only partly: at least 0.5° lower than
    # the cut-out run's tilt, which stays near its 1° start.
    b_cut, b_on = r_cut.samples["beta_rad"][-1], r_on.samples["beta_rad"][-1]
    assert math.degrees(b_cut - b_on) > 0.5, (math.degrees(b_cut), math.degrees(b_on))
