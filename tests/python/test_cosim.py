"""The rig inside a ship simulator: examples/cosim's seakeeping FMU (PythonFMU) rolls the rig's
deck through the rig's FMU (motion.source = "inputs"), the positional law's FMU (PythonFMU) closes
the loop, under SystemStructure.ssd (SSP 1.0, validated against fmpy's copy of the SSP 1.0
schema), stepped by examples/cosim/master.py on fmpy. The coupled run equals `rig run` with the
same motion prescribed, within the Hermite interpolation's measured error. The electric
gyro-compass (its built-in law) in the same coupling under SystemStructure-compass.ssd, without a
law FMU, equals `rig run` of its prescribed rolling scenario the same way."""

import json
import math
import pathlib
import subprocess
import sys

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
RIG = ROOT / "target" / "release" / "rig"
sys.path.insert(0, str(ROOT / "examples" / "cosim"))

import build_ssp  # noqa: E402
import master  # noqa: E402

STEP = 0.02  # the master's communication step: the scenario's 50-Hz controller


def RIG_FMU(tmp_path):
    path = tmp_path / "rig.fmu"
    r = subprocess.run([RIG, "fmu", "--scenario", ROOT / "examples" / "cosim" / "ship-inputs-positional.toml", "--out", path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return path


def reference():
    args = [RIG, "run", "--mode", "positional", "--set", "sim.duration_s=60", "--set", "correction.sample_hz=50",
            "--json", "--no-record", "--no-plots", "--force", "--out", ROOT / "target" / "test-out" / "cosim-reference"]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def coupled(tmp_path, jacobi):
    """The coupled run (Gauss-Seidel, or Jacobi with motion.inputs_at = "start"): the end values
    of every output connector and the rig's deck roll after each step."""
    sets = ["motion.inputs_at=start"] if jacobi else []
    ssp = build_ssp.build(tmp_path / "ship-rig.ssp", RIG, sets)
    return master.run(str(ssp), STEP, jacobi=jacobi, record=["rig.deck_roll_rad"])


@pytest.fixture(scope="module")
def gauss_seidel(tmp_path_factory):
    """The Gauss-Seidel run, once for the tests that hold other runs against it."""
    return coupled(tmp_path_factory.mktemp("gauss-seidel"), False)


@pytest.mark.parametrize("jacobi", [False, True], ids=["gauss-seidel", "jacobi"])
def test_the_coupled_run_equals_the_prescribed_run(tmp_path, jacobi, gauss_seidel):
    """Gauss-Seidel with the ship's state at the end of each step (motion.inputs_at = "end"):
    rig run's drift and tilt within the interpolation's error. Jacobi with it at the start
    (motion.inputs_at = "start"): the deck follows the ship one 20-ms step late."""
    out, series = coupled(tmp_path, True) if jacobi else gauss_seidel
    ref = reference()
    drift, tilt = out["rig"]["drift_deg_per_h"], out["rig"]["tilt_amplitude_deg"]
    d0, t0 = ref["drift_deg_per_h"], ref["tilt_amplitude_deg"]
    # The deck follows the ship: its roll after each step is the ship's at that time (or one
    # step before, Jacobi) to the deck drive's tracking (~1e-9 rad) and the Hermite's value
    # error h^4*phi_m*sigma^4/384 = 2e-11 rad.
    a = math.radians(2.864789)
    lag = STEP if jacobi else 0.0
    worst = max(abs(r - a * math.sin(t - lag)) for t, r in zip(series["t_s"], series["rig.deck_roll_rad"]) if t > STEP)
    assert worst < 3e-9, worst
    if jacobi:
        # A Jacobi master delays the law in the loop too: its torque, computed on the reading at
        # t, reaches the rig a step later (measured: the drift 3.3e-3 from rig run's). No rig
        # run has that loop; the motion's part is the deck's lag above.
        return
    # Measured: 4.70e-5 relative in drift and tilt amplitude alike: the cubic Hermite's
    # acceleration is off by up to h^2*sigma^2/12 = 3.3e-5 of the rolling's at h = 20 ms, and
    # the ideal sensor reads the deck's acceleration at z_c. About 3x that.
    assert abs(drift - d0) <= 1.5e-4 * abs(d0), (drift, d0)
    assert abs(tilt - t0) <= 1.5e-4 * abs(t0), (tilt, t0)


def test_the_ssd_is_valid_ssp_1_0_and_names_every_motion_input(tmp_path):
    """fmpy's read_ssd validates the SSD against the SSP 1.0 schema; every motion input of the
    rig's FMU is connected to the ship's output of the same name."""
    from fmpy.ssp.ssd import find_components, read_ssd
    import zipfile

    ssp = tmp_path / "ssd-only.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.write(ROOT / "examples" / "cosim" / "SystemStructure.ssd", "SystemStructure.ssd")
    ssd = read_ssd(str(ssp))
    assert ssd.version == "1.0"
    assert [c.name for c in find_components(ssd.system)] == ["ship", "law", "rig"]
    links = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    names = [v.name[len("motion_"):] for v in read_model_description(str(RIG_FMU(tmp_path))).modelVariables if v.name.startswith("motion_")]
    assert len(names) == 12, names
    for n in names:
        assert ("ship", n, "rig", "motion_" + n) in links, n


def test_the_lockstep_link_carries_the_motion_as_the_fmu_does(tmp_path, gauss_seidel):
    """rig serve on the same scenario (protocol version 3; its motion frames are version 2's): before each control instant the rig
    asks its client for the ship's state at the step's end, and examples/lockstep_positional.py
    --rolling answers with the seakeeping model's rolling, then with the positional law's
    torques for the observation. The same exchange as the FMU path's Gauss-Seidel master: the
    same motion samples at the same times, the same law on the same readings."""
    serve = subprocess.Popen(
        [RIG, "serve", "--scenario", ROOT / "examples" / "cosim" / "ship-inputs-positional.toml", "--listen", "127.0.0.1:0",
         "--json", "--no-record", "--no-plots", "--out", tmp_path / "served"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = serve.stderr.readline()
    assert "protocol 3" in first, first
    address = first.split("listening on ")[1].split()[0]
    # The amplitude the SSD binds to the seakeeping FMU (make_ssd.py: math.radians(2.864789)).
    client = subprocess.run([sys.executable, ROOT / "examples" / "lockstep_positional.py", address, "--quiet",
                             "--rolling", repr(math.radians(2.864789))], capture_output=True, text=True, timeout=120)
    stdout, stderr = serve.communicate(timeout=120)
    assert client.returncode == 0 and serve.returncode == 0, (client.stderr, stderr)
    served = json.loads(stdout)
    out, _ = gauss_seidel
    drift, tilt = out["rig"]["drift_deg_per_h"], out["rig"]["tilt_amplitude_deg"]
    assert float(client.stdout.split()[-1]) == served["drift_deg_per_h"]
    # Measured: 4.2e-8 relative from the FMU path's in drift (1.40e-7 before the level frame's
    # and the deck chain's rounding changed). The lock-step run is the rig's in-process feed
    # path to the last bit (tests/motion_inputs.rs's drift at "end", -5.22222869496763); the
    # FMU path differs from that by the same 4.2e-8: the master's
    # times (k*0.02 + h, a few ulps from the rig's 6(k+1)/300) at which the ship's state is
    # computed, at the drift's floor against last-bit changes of the motion (1e-8 to 1.4e-7;
    # the FMU's call sequence in-process is the in-process run bit for bit: tests/motion_inputs.rs).
    # About 3x the largest seen, 1.4e-7: far below the interpolation's error (4.7e-5) and the Jacobi master's delay
    # (3.3e-3).
    assert abs(served["drift_deg_per_h"] - drift) <= 5e-7 * abs(drift), (served["drift_deg_per_h"], drift)
    assert abs(served["tilt_amplitude_deg"] - tilt) <= 5e-7 * abs(tilt), (served["tilt_amplitude_deg"], tilt)
    m = served["motion_inputs"]
    assert m["feed"].startswith("lock-step client") and m["inputs_at"] == "end" and m["samples"] == 3001, m
    # One request per sample received, the first at t = 0 before the run starts.
    assert served["controller"]["motion_requests"] == 3001 and served["controller"]["protocol_version"] == 3


COMPASS = "gyrocompass-rolling-intercardinal-electric"
COMPASS_SETS = ["sim.duration_s=120", "sim.settle_s=60", "sim.record_hz=2"]
COMPASS_STEP = 0.05  # ten of the compass's 5-ms rig steps per communication step


def test_the_coupled_compass_equals_the_prescribed_run(tmp_path):
    """The electric gyro-compass (its built-in law) under SystemStructure-compass.ssd: the
    seakeeping FMU rolls the deck of the rig's FMU of ship-inputs-compass.toml, Gauss-Seidel at
    50 ms; its summary outputs equal `rig run` of gyrocompass-rolling-intercardinal-electric,
    the same rolling prescribed, within the interpolation's measured error."""
    import tomllib

    import make_ssd

    prescribed = tomllib.loads((ROOT / "scenarios" / f"{COMPASS}.toml").read_text())
    inputs = tomllib.loads((ROOT / "examples" / "cosim" / "ship-inputs-compass.toml").read_text())
    # One compass, one deck: the inputs scenario is the prescribed one but for its motion's
    # source, and the SSD binds the ship to the prescribed rolling.
    for section in ("vehicle", "compass"):
        assert inputs[section] == prescribed[section], section
    for key in ("timestep_s", "integrator", "max_tilt_deg"):
        assert inputs["sim"][key] == prescribed["sim"][key], key
    m = prescribed["motion"]
    assert inputs["motion"]["offset_m"] == m["offset_m"] and m["pitch_amplitude_deg"] == 0.0
    ship = make_ssd.COMPASS_SHIP
    assert ship["p_roll_amplitude_rad"] == math.radians(m["roll_amplitude_deg"])
    assert ship["p_frequency_rad_s"] == m["frequency_rad_s"] and ship["p_heading_rad"] == math.radians(m["heading_deg"])
    assert ship["p_pitch_amplitude_rad"] == 0.0 and ship["p_heave_amplitude_m"] == 0.0 and ship["p_roll_phase_rad"] == 0.0
    sets = dict(s.split("=") for s in COMPASS_SETS)
    assert {k: inputs["sim"][k.split(".")[1]] for k in sets} == {k: float(v) for k, v in sets.items()}

    ssp = build_ssp.build(tmp_path / "ship-compass.ssp", RIG, variant="compass")
    out, _ = master.run(str(ssp), COMPASS_STEP)
    rig = out["rig"]
    args = [RIG, "run", "--scenario", COMPASS, "--json", "--no-record", "--no-plots", "--force", "--out", tmp_path / "ref"]
    r = subprocess.run(args + [a for s in COMPASS_SETS for a in ("--set", s)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ref = json.loads(r.stdout)
    assert rig["summary.sim_time_s"] == ref["sim_time_s"] == 120.0
    # Measured at 50-ms communication steps: heading error 8.0e-6 and settle tilt 2.6e-4
    # relative (7.7e-8 and 2.5e-6 at 5 ms, the rig's step) — what fmpy driving the FMU directly
    # gives (tests/python/test_fmu_instruments.py): the cubic Hermite's acceleration between the
    # ship's samples is off by up to h^2*w^2/12 = 1.3e-4 of the rolling's, which the compass's
    # level sensor reads in its specific force; the mean heading error averages most of it out.
    # About 3x.
    for f, rel in (("heading_error_deg", 2.5e-5), ("settle_tilt_deg", 8e-4)):
        got, want = rig["summary." + f], ref[f]
        assert abs(got - want) <= rel * abs(want), (f, got, want)
