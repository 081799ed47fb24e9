"""`rig fmu` of the electric gyro-compass and of the vertical gyro, loaded by fmpy: a master
loop with examples/lockstep_interface.py's Python laws (each re-implements the instrument's
built-in law over its controller interface) gives `rig run`'s summary fields to 1e-9 relative
(the same arithmetic on the same observations, which cross the FMU as doubles: the runs agree
exactly); the compass's and the vertical gyro's FMUs with the ship's motion from the master
follow the prescribed runs within the interpolation's error; the model description lists the interface's signals; reset
and free in the middle of a run; a pendulous compass is refused.

What it costs: five FMU runs and five reference runs of 60–120 s of simulated time (one
fmi2DoStep per rig step: ~24 000 for the compass), 33 s wall for the file (measured, 2-core VM,
while a build ran beside it).
"""

import importlib.util
import json
import math
import pathlib
import subprocess
import tomllib
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RIG = ROOT / "target" / "release" / "rig"
spec = importlib.util.spec_from_file_location("lockstep_interface", ROOT / "examples" / "lockstep_interface.py")
laws = importlib.util.module_from_spec(spec)
spec.loader.exec_module(laws)

CASES = {
    "electric-compass": ("gyrocompass-rolling-intercardinal-electric", ["sim.duration_s=120", "sim.settle_s=60", "sim.record_hz=2"]),
    "vertical-constant-rate": ("vertical-erection-5deg", ["sim.duration_s=60", "sim.settle_s=40"]),
    "vertical-proportional-cutout": ("vertical-turn-360-3dps-cutout", ["sim.duration_s=60", 'vertical.erection="proportional"']),
}
REL = 1e-9


def pack(tmp_path, name, sets):
    path = tmp_path / f"{name}.fmu"
    args = [RIG, "fmu", "--scenario", name, "--out", path] + [a for s in sets for a in ("--set", s)]
    r = subprocess.run(args, capture_output=True, text=True)
    return path, r


def reference(tmp_path, name, sets):
    args = [RIG, "run", "--scenario", name, "--json", "--no-record", "--no-plots", "--force", "--out", tmp_path / "ref"]
    r = subprocess.run(args + [a for s in sets for a in ("--set", s)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def field(summary, path):
    v = summary
    for k in path.split("."):
        if not isinstance(v, dict) or k not in v:
            return math.nan
        v = v[k]
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else math.nan


def simulate(path, law=None, motion=None, every=1):
    """A master loop over the FMU at `every` times its default step (the timestep): the law's
    actuations from the outputs, or the motion inputs from `motion(t)` at each step's end; its
    summary fields."""
    md = read_model_description(path)
    unzipped = path.with_suffix("")
    if not unzipped.exists():  # never over a library this process has loaded
        with zipfile.ZipFile(path) as z:
            z.extractall(unzipped)
    var = {v.name: v for v in md.modelVariables}
    dt, stop = float(md.defaultExperiment.stepSize), float(md.defaultExperiment.stopTime)
    obs = [v for v in md.modelVariables if v.causality == "output" and v.valueReference < 50]
    act = [v for v in md.modelVariables if v.causality == "input" and 50 <= v.valueReference < 100]
    mot = [v for v in md.modelVariables if v.name.startswith("motion_")]
    summary = [v for v in md.modelVariables if v.name.startswith("summary.")]
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="m")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    if motion:
        fmu.setReal([v.valueReference for v in mot], motion(0.0))
    fmu.exitInitializationMode()
    dt *= every
    n = round(stop / dt)
    ovr, avr, mvr = [v.valueReference for v in obs], [v.valueReference for v in act], [v.valueReference for v in mot]
    for k in range(n):
        t = k * dt
        if law:
            o = dict(zip((v.name for v in obs), fmu.getReal(ovr)))
            fmu.setReal(avr, list(law.actuate(o)))
        if motion:
            fmu.setReal(mvr, motion((k + 1) * dt))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)  # raises on an error
    complete = fmu.getBoolean([var["run_complete"].valueReference])[0]
    values = dict(zip((v.name[len("summary."):] for v in summary), fmu.getReal([v.valueReference for v in summary])))
    fmu.terminate()
    fmu.freeInstance()
    return complete, values, md


@pytest.mark.parametrize("case", CASES)
def test_the_fmu_runs_the_instruments_law_from_the_master(tmp_path, case):
    name, sets = CASES[case]
    path, r = pack(tmp_path, name, sets)
    assert r.returncode == 0, r.stderr
    assert validate_fmu(str(path)) == []
    scenario = tomllib.loads(zipfile.ZipFile(path).read("resources/scenario.toml").decode())
    md = read_model_description(path)
    # The interface's name is in the FMU's description: the Python law written for it.
    law = next(L for iface, L in laws.LAWS.items() if f"({iface})" in md.description)(scenario)
    complete, values, md = simulate(path, law=law)
    assert complete
    ref = reference(tmp_path, name, sets)
    finite = 0
    for f, v in values.items():
        want = field(ref, f)
        if math.isnan(want):
            assert math.isnan(v), f"{f}: {v} where rig run has none"
            continue
        finite += 1
        assert abs(v - want) <= REL * max(abs(v), abs(want)), f"{f}: FMU {v} vs rig run {want}"
    assert finite >= 3, values



def test_the_compass_interface_variables(tmp_path):
    path, r = pack(tmp_path, "gyrocompass-rolling-intercardinal-electric", ["sim.duration_s=10", "sim.settle_s=5"])
    assert r.returncode == 0, r.stderr
    md = read_model_description(path)
    v = {x.name: x for x in md.modelVariables}
    assert v["apparent_tilt_rad"].causality == "output" and v["apparent_tilt_rad"].unit == "rad"
    assert v["across_torque_n_m"].causality == "input" and v["across_torque_n_m"].unit == "N·m"
    assert "level sensor" in v["apparent_tilt_rad"].description
    assert v["summary.heading_error_deg"].causality == "output"
    assert v["run_complete"].type == "Boolean"
    assert not any(n.startswith("motion_") for n in v)
    assert md.coSimulation.canGetAndSetFMUstate is False
    assert float(md.defaultExperiment.stepSize) == 0.005


def test_a_pendulous_compass_is_refused(tmp_path):
    path, r = pack(tmp_path, "gyrocompass-rolling-intercardinal-electric", ['compass.design="pendulous"', "sim.duration_s=10", "sim.settle_s=5"])
    assert r.returncode == 2, r.stderr
    assert "compass.design" in r.stderr and not path.exists(), r.stderr


def inputs_fmu(tmp_path, name, sets):
    """The FMU of built-in scenario `name` with its motion from outside (motion.source =
    "inputs", the prescribed motion's keys out), and the master's motion: the prescribed
    harmonic pitch and roll on a steady heading, values and rates at t, in the order of the
    motion_* inputs (pitch, roll, heading, heave, north, east)."""
    packed, r = pack(tmp_path, name, sets)
    assert r.returncode == 0, r.stderr
    text = zipfile.ZipFile(packed).read("resources/scenario.toml").decode()
    m = tomllib.loads(text)["motion"]
    assert m["heave_amplitude_m"] == 0
    w, heading = m["frequency_rad_s"], math.radians(m["heading_deg"])
    pitch = (math.radians(m["pitch_amplitude_deg"]), math.radians(m.get("pitch_phase_deg", 0.0)))
    roll = (math.radians(m["roll_amplitude_deg"]), math.radians(m["roll_phase_deg"]))
    # The same scenario with its motion from outside: the prescribed motion's keys out.
    prescribed = ("pitch_amplitude_deg", "pitch_phase_deg", "roll_amplitude_deg", "frequency_rad_s", "roll_phase_deg",
                  "heading_deg", "heave_amplitude_m", "heave_phase_deg", "seed", "model_path")
    lines = [l for l in text.splitlines() if not any(l.startswith(k + " ") for k in prescribed)]
    lines = [l + '\nsource = "inputs"' if l == "[motion]" else l for l in lines]
    (tmp_path / "inputs.toml").write_text("\n".join(lines) + "\n")
    path = tmp_path / "inputs.fmu"
    r = subprocess.run([RIG, "fmu", "--scenario", tmp_path / "inputs.toml", "--out", path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr

    def harmonic(amplitude_phase, t):
        a, phase = amplitude_phase
        return a * math.sin(w * t + phase), a * w * math.cos(w * t + phase)

    def motion(t):
        return [*harmonic(pitch, t), *harmonic(roll, t), heading, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

    return path, motion


def test_the_compass_fmu_follows_the_ships_motion_from_the_master(tmp_path):
    """The electric compass's FMU with motion.source = "inputs" (its built-in law), the ship's
    rolling set by the master at each 50-ms communication step's end (ten rig steps), equals
    `rig run` with the same rolling prescribed within the interpolation's measured error."""
    name, sets = CASES["electric-compass"]
    path, motion = inputs_fmu(tmp_path, name, sets)
    names = [v.name for v in read_model_description(path).modelVariables]
    assert "motion_roll_rad" in names and "across_torque_n_m" not in names
    complete, values, _ = simulate(path, motion=motion, every=10)
    assert complete
    ref = reference(tmp_path, name, sets)
    # Measured at 50-ms steps: heading error 8.0e-6 and settle tilt 2.6e-4 relative (7.7e-8 and
    # 2.5e-6 at the 5-ms timestep, 6.3e-4 and 2.1e-2 at 200 ms): the cubic Hermite's
    # acceleration is off by up to h^2*w^2/12 = 1.3e-4 of the rolling's, which the level sensor
    # reads in its specific force; the mean heading error averages most of it out. About 3x.
    for f, rel in (("heading_error_deg", 2.5e-5), ("settle_tilt_deg", 8e-4)):
        got, want = values[f], field(ref, f)
        assert abs(got - want) <= rel * abs(want), (f, got, want)
    assert values["sim_time_s"] == ref["sim_time_s"]


def test_the_vertical_gyro_fmu_follows_the_ships_motion_from_the_master(tmp_path):
    """The vertical gyro's FMU with motion.source = "inputs" (its built-in relay erection), the
    paper's rolling (pitch and roll 2.86° in phase at 1 rad/s) set by the master at each 50-ms
    communication step's end (thirteen rig steps), equals `rig run` of vertical-marine-rolling,
    the same rolling prescribed, within the interpolation's measured error."""
    name, sets = "vertical-marine-rolling", ["sim.duration_s=60", "sim.settle_s=30"]
    path, motion = inputs_fmu(tmp_path, name, sets)
    names = [v.name for v in read_model_description(path).modelVariables]
    assert "motion_pitch_rad" in names and "motion_roll_rad" in names
    complete, values, _ = simulate(path, motion=motion, every=13)
    assert complete
    ref = reference(tmp_path, name, sets)
    # Measured at 50-ms steps: steady tilt 4.4e-8, pitch error 1.5e-7, roll error 5.6e-8
    # relative; at the 1/260-s timestep 1.5e-8, 5.0e-7 and 4.6e-8: the relay's switching
    # instants move with the cubic Hermite's last digits, not with the step (the pitch error,
    # the smallest field, 0.024°, shows it most). About 3x the larger of the two.
    for f, rel in (("steady_tilt_deg", 1.5e-7), ("steady_pitch_error_deg", 1.5e-6), ("steady_roll_error_deg", 2e-7)):
        got, want = values[f], field(ref, f)
        assert abs(got - want) <= rel * abs(want), (f, got, want)
    assert values["sim_time_s"] == ref["sim_time_s"]


def test_reset_and_free_in_the_middle_of_a_run(tmp_path):
    """fmi2Reset in the middle of a run ends its worker and starts the next run afresh (the
    same outputs at the same step), fmi2FreeInstance mid-run returns (the worker joined), and
    FMU states are refused with the reason."""
    from fmpy.fmi1 import FMICallException

    path, r = pack(tmp_path, "gyrocompass-rolling-intercardinal-electric", ["sim.duration_s=10", "sim.settle_s=5"])
    assert r.returncode == 0, r.stderr
    md = read_model_description(path)
    unzipped = tmp_path / "unzipped"
    with zipfile.ZipFile(path) as z:
        z.extractall(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="r")
    fmu.instantiate()

    def forty_steps():
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for k in range(40):
            fmu.setReal([vr["across_torque_n_m"]], [1e-3 * math.sin(k)])
            fmu.doStep(currentCommunicationPoint=k * 0.005, communicationStepSize=0.005)
        return fmu.getReal([vr["t_s"], vr["apparent_tilt_rad"], vr["tilt_rad"]])

    first = forty_steps()
    assert first[0] == pytest.approx(0.2) and first[1] != 0.0
    fmu.reset()
    assert forty_steps() == first
    with pytest.raises(FMICallException):
        fmu.getFMUstate()
    fmu.freeInstance()
