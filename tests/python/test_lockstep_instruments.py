"""`rig serve` of the electric gyro-compass and of the vertical gyro (protocol version 3):
examples/lockstep_interface.py, re-implementing each built-in law over the instrument's
controller interface, gives `rig run`'s summary numbers to 1e-9 relative (the same arithmetic
on the same observations, which cross the socket bit for bit: the runs agree exactly).

What it costs: three served runs and three reference runs of 60–120 s of simulated time (a
socket round trip per step: ~24 000 exchanges for the compass), about 15 s of CPU.
"""

import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from test_outside_laws import numbers  # noqa: E402  (every summary number to 1e-9 relative)
RIG = ROOT / "target" / "release" / "rig"
CLIENT = ROOT / "examples" / "lockstep_interface.py"


CASES = {
    "electric-compass": ("gyrocompass-rolling-intercardinal-electric", ["sim.duration_s=120", "sim.settle_s=60", "sim.record_hz=2"]),
    "vertical-constant-rate": ("vertical-erection-5deg", ["sim.duration_s=60", "sim.settle_s=40"]),
    "vertical-proportional-cutout": ("vertical-turn-360-3dps-cutout", ["sim.duration_s=60", 'vertical.erection="proportional"']),
}


@pytest.mark.parametrize("case", CASES)
def test_a_lockstep_client_runs_the_instruments_law(tmp_path, case):
    name, sets = CASES[case]
    args = ["--scenario", name] + [a for s in sets for a in ("--set", s)]
    common = ["--json", "--no-record", "--no-plots", "--force"]
    ref = subprocess.run([RIG, "run", *args, *common, "--out", tmp_path / "ref"], capture_output=True, text=True)
    assert ref.returncode == 0, ref.stderr
    rig = subprocess.Popen([RIG, "serve", *args, *common, "--out", tmp_path / "served", "--listen", "127.0.0.1:0"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = rig.stderr.readline()
    address = line.split("listening on ")[1].split()[0]
    client = subprocess.run([sys.executable, CLIENT, address, "--quiet"], capture_output=True, text=True, timeout=300)
    out, err = rig.communicate(timeout=300)
    assert rig.returncode == 0 and client.returncode == 0, (err, client.stderr)
    served, via_client = json.loads(out), json.loads(client.stdout.strip().splitlines()[-1])
    numbers(json.loads(ref.stdout), served)
    numbers(served, via_client)
    assert "lockstep_interface.py" in served["provenance"]["controller"]
    assert served["controller"]["protocol_version"] == 3 and served["controller"]["overruns"] == 0


def test_a_lockstep_client_moves_the_compass_deck(tmp_path):
    """rig serve of examples/cosim/ship-inputs-compass.toml (motion.source = "inputs"): before
    each step the rig asks its client for the ship's state at the step's end, and
    lockstep_interface.py --roll answers with the rolling the prescribed scenario has (5° at
    8 s on course 045°), then with the electric law's torques for the observations. Its summary
    equals `rig run` of gyrocompass-rolling-intercardinal-electric, the same rolling prescribed,
    within the interpolation's error, as the FMU's at the rig's step."""
    import math

    sets = ["sim.duration_s=120", "sim.settle_s=60", "sim.record_hz=2"]
    common = ["--json", "--no-record", "--no-plots", "--force"] + [a for s in sets for a in ("--set", s)]
    rig = subprocess.Popen([RIG, "serve", "--scenario", ROOT / "examples" / "cosim" / "ship-inputs-compass.toml", *common,
                            "--out", tmp_path / "served", "--listen", "127.0.0.1:0"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    address = rig.stderr.readline().split("listening on ")[1].split()[0]
    roll = f"{math.radians(5.0)!r},0.7853981634,{math.radians(45.0)!r}"
    client = subprocess.run([sys.executable, CLIENT, address, "--quiet", "--roll", roll],
                            capture_output=True, text=True, timeout=300)
    out, err = rig.communicate(timeout=300)
    assert rig.returncode == 0 and client.returncode == 0, (err, client.stderr)
    served = json.loads(out)
    ref = subprocess.run([RIG, "run", "--scenario", "gyrocompass-rolling-intercardinal-electric", *common,
                          "--out", tmp_path / "ref"], capture_output=True, text=True)
    assert ref.returncode == 0, ref.stderr
    ref = json.loads(ref.stdout)
    # Measured: heading error 7.8e-8 and settle tilt 2.5e-6 relative, as the FMU gives at the
    # rig's 5-ms step (tests/python/test_cosim.py): the cubic Hermite's acceleration between
    # the samples, which the level sensor reads in its specific force. About 3x.
    for f, rel in (("heading_error_deg", 2.5e-7), ("settle_tilt_deg", 8e-6)):
        assert abs(served[f] - ref[f]) <= rel * abs(ref[f]), (f, served[f], ref[f])
    m = served["motion_inputs"]
    assert m["feed"].startswith("lock-step client") and m["inputs_at"] == "end", m
    # One request per step, the first at t = 0 before the run starts.
    assert m["samples"] == served["controller"]["motion_requests"] == 24001, (m, served["controller"])
