"""The FMU that `rig fmu` packs, loaded by a real FMI importer (fmpy): its validation, a master
loop applying the positional law through it against `rig run --mode positional`, the whole
step rule, two instances in one process, reset, the logger, and MuJoCo found inside the FMU."""

import ctypes
import json
import pathlib
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2StepFinishedTYPE
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RIG = ROOT / "target" / "release" / "rig"
# 60 s of the paper's positional case: four rolling periods in the 30-60 s estimation window,
# a real drift estimate at a fifth of the default run's cost.
SHORT = "sim.duration_s=60"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmu")
    path = d / "positional.fmu"
    r = subprocess.run([RIG, "fmu", "--mode", "positional", "--set", SHORT, "--out", path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    unzipped = d / "unzipped"
    with zipfile.ZipFile(path) as z:
        z.extractall(unzipped)
    # zipfile drops the permission bits; the library needs none to be loaded.
    return path, unzipped, read_model_description(path)


def reference(*sets):
    args = [RIG, "run", "--mode", "positional", "--set", SHORT, "--json", "--no-record", "--no-plots", "--force", "--out", ROOT / "target" / "test-out" / "fmu-reference"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


class Log:
    """An fmi2CallbackFunctions whose logger keeps the messages."""

    def __init__(self):
        self.messages = []

        def logger(env, name, status, category, message):
            self.messages.append((status, message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, size: None)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        self.callbacks.stepFinished = fmi2StepFinishedTYPE()
        self.callbacks.componentEnvironment = None


def slave(fmu, name="rig", log=None):
    _, unzipped, md = fmu
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate(callbacks=log.callbacks if log else None)
    return s


def vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def start(md, name):
    return float(next(v for v in md.modelVariables if v.name == name).start)


def test_fmpy_validation_reports_nothing(fmu):
    path, _, _ = fmu
    assert validate_fmu(str(path)) == []


def test_mujoco_is_found_inside_the_unzipped_fmu(fmu):
    _, unzipped, _ = fmu
    lib = unzipped / "binaries" / "linux64"
    out = subprocess.run(["ldd", lib / "gyro_rig.so"], capture_output=True, text=True).stdout
    line = next(l for l in out.splitlines() if "libmujoco" in l)
    assert str(lib.resolve()) in line, out


def run_positional(fmu, sets=(), log=None, steps=None, points=None):
    """A master loop: the positional law M = -eps*H*s on the FMU's outputs, one rig step per
    fmi2DoStep (no correction.sample_hz: every step is a control instant), or from one
    communication point to the next of `points(n)` (the master's times, s, from 0)."""
    _, _, md = fmu
    v = vrs(md)
    s = slave(fmu, log=log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for key, value in sets:
        s.setReal([v[key]], [value])
    s.exitInitializationMode()
    eps = start(md, "correction.epsilon_per_s")
    dt = start(md, "sim.timestep_s")
    n = round(start(md, "sim.duration_s") / dt) if steps is None else steps
    times = points(n) if points else [i * dt for i in range(n + 1)]
    sensor, h, outer = v["sensor_rad"], v["h_n_m_s"], v["outer_torque_n_m"]
    for t, t_next in zip(times, times[1:]):
        reading, hh = s.getReal([sensor, h])
        s.setReal([outer], [-(eps * hh * reading)])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
    return s, v


def test_master_loop_reproduces_rig_run(fmu):
    ref = reference()["drift_deg_per_h"]
    s, v = run_positional(fmu)
    assert s.getBoolean([v["run_complete"]]) == [True]
    drift = s.getReal([v["drift_deg_per_h"]])[0]
    # The same law on the same readings, computed with the same operations: equal to rounding.
    assert abs(drift - ref) <= 1e-9 * abs(ref), (drift, ref)
    s.terminate()
    s.freeInstance()


def nanoseconds(dt, steps_per_point):
    """A master whose clock counts whole nanoseconds (as several co-simulation engines do): its
    communication points are the rig's steps rounded to the nanosecond, and it hands the FMU
    t and h as the differences of those integers, in seconds."""

    def points(n):
        ks = [0]
        while ks[-1] < n:
            ks.append(min(n, ks[-1] + steps_per_point(len(ks))))
        return [round(k * dt * 1e9) * 1e-9 for k in ks]

    return points


def test_a_whole_nanosecond_master_gets_rig_runs_drift(fmu):
    """The master's h = 0.003333333 s or 0.003333334 s is 0.9999999 or 1.0000002 rig steps: the
    FMU takes each call to the step nearest t + h, so over the whole run (18 000 calls) no
    rounding accumulates and the run is rig run's step for step."""
    _, _, md = fmu
    ref = reference()["drift_deg_per_h"]
    s, v = run_positional(fmu, points=nanoseconds(start(md, "sim.timestep_s"), lambda i: 1))
    assert s.getBoolean([v["run_complete"]]) == [True]
    drift = s.getReal([v["drift_deg_per_h"]])[0]
    # Step for step the same run as rig run's: equal to the bit; 1e-12 relative is the bound asked.
    assert abs(drift - ref) <= 1e-12 * abs(ref), (drift, ref)
    s.freeInstance()


def test_variable_communication_steps_get_rig_runs_drift(tmp_path):
    """A 50-Hz controller (6 rig steps a period) and a master whose steps vary from 1 to 6 rig
    steps, every control instant among its communication points, times in whole nanoseconds:
    the torques the master sets at each control instant are the positional law's on the reading
    it gets there, so the run is rig run's with the same controller."""
    sets = ["correction.sample_hz=50"]
    path = tmp_path / "sampled.fmu"
    r = subprocess.run([RIG, "fmu", "--mode", "positional", "--set", SHORT, "--set", sets[0], "--out", path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path / "u")
    f = (path, tmp_path / "u", read_model_description(path))
    dt = start(f[2], "sim.timestep_s")
    # Each 6-step period cut into pieces of 1, 2, 3 or 6 steps by a fixed pattern.
    pattern = [1, 2, 3, 6, 4, 2, 3, 3, 5, 1]

    def steps_per_point(i):
        return pattern[i % len(pattern)]

    def points(n):
        ks, k, i = [0], 0, 0
        while k < n:
            # Never across a control instant (every 6th step): the master meets each one.
            k = min(n, k + steps_per_point(i), (k // 6 + 1) * 6)
            ks.append(k)
            i += 1
        return [round(k * dt * 1e9) * 1e-9 for k in ks]

    s, v = run_positional(f, points=points)
    assert s.getBoolean([v["run_complete"]]) == [True]
    drift = s.getReal([v["drift_deg_per_h"]])[0]
    ref = reference(*sets)["drift_deg_per_h"]
    assert abs(drift - ref) <= 1e-12 * abs(ref), (drift, ref)
    s.freeInstance()


def test_the_digital_layer_and_sensor_chain_through_the_fmu(tmp_path):
    """With a 50-Hz controller on the 300-Hz plant, a torque limit, the pendulum sensor with
    noise, Delta = 90 deg and a coordinated turn, the master loop (still one rig step per
    fmi2DoStep: the rig reads the input at its control instants) gives rig run's drift."""
    sets = [
        "correction.sample_hz=50",
        "correction.max_torque_n_m=2e-6",
        "sensor.kind=pendulum",
        "sensor.noise_deg_rms=0.01",
        "motion.roll_phase_deg=90",
        "vehicle.speed_m_s=10",
        "vehicle.profile=[{t_s = 0, turn_rate_deg_s = 1}]",
    ]
    path = tmp_path / "everything.fmu"
    args = [RIG, "fmu", "--mode", "positional", "--set", SHORT, "--out", path]
    for x in sets:
        args += ["--set", x]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path / "u")
    f = (path, tmp_path / "u", read_model_description(path))
    ref = reference(*sets)["drift_deg_per_h"]
    s, v = run_positional(f)
    drift = s.getReal([v["drift_deg_per_h"]])[0]
    assert abs(drift - ref) <= 1e-9 * abs(ref), (drift, ref)
    s.freeInstance()


def test_a_point_between_rig_steps_is_an_error_naming_it_and_its_neighbours(fmu, capfd):
    _, _, md = fmu
    log = Log()
    s = slave(fmu, log=log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    dt = start(md, "sim.timestep_s")
    with pytest.raises(Exception):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.5 * dt)
    text = " ".join(m for _, m in log.messages)
    # What was asked, how many steps that is, the nearest steps and the tolerance.
    assert repr(1.5 * dt) in text and "1.5 rig steps" in text and repr(dt) in text, text
    assert f"step 1 ({dt!r} s)" in text and "step 2 (" in text and "0.001 of a step" in text, text
    # Whole steps go on working; two at once advance two steps.
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=2 * dt)
    assert s.getRealStatus(2) == 2 * dt  # fmi2LastSuccessfulTime
    assert capfd.readouterr().out == "", "the FMU wrote to stdout"
    s.freeInstance()


def test_two_instances_in_one_process_are_independent(fmu):
    _, _, md = fmu
    v = vrs(md)
    dt = start(md, "sim.timestep_s")
    n = 600

    def alone(phase):
        s, _ = run_positional(fmu, sets=[("motion.roll_phase_deg", phase)], steps=n)
        out = s.getReal([v["alpha_rad"], v["beta_rad"], v["deck_roll_rad"]])
        s.freeInstance()
        return out

    a0, a90 = alone(0.0), alone(90.0)
    assert a0 != a90
    # Both at once, stepped in turn.
    pair = [slave(fmu, name=f"i{k}") for k in range(2)]
    eps = start(md, "correction.epsilon_per_s")
    for s, phase in zip(pair, (0.0, 90.0)):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([v["motion.roll_phase_deg"]], [phase])
        s.exitInitializationMode()
    for i in range(n):
        for s in pair:
            reading, hh = s.getReal([v["sensor_rad"], v["h_n_m_s"]])
            s.setReal([v["outer_torque_n_m"]], [-(eps * hh * reading)])
            s.doStep(currentCommunicationPoint=i * dt, communicationStepSize=dt)
    got = [s.getReal([v["alpha_rad"], v["beta_rad"], v["deck_roll_rad"]]) for s in pair]
    assert got == [a0, a90]
    for s in pair:
        s.freeInstance()


def test_reset_starts_a_fresh_run(fmu):
    _, _, md = fmu
    v = vrs(md)
    s, _ = run_positional(fmu, steps=300)
    first = s.getReal([v["alpha_rad"], v["beta_rad"]])
    s.reset()
    dt = start(md, "sim.timestep_s")
    eps = start(md, "correction.epsilon_per_s")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert s.getReal([v["alpha_rad"]]) != first[:1]
    for i in range(300):
        reading, hh = s.getReal([v["sensor_rad"], v["h_n_m_s"]])
        s.setReal([v["outer_torque_n_m"]], [-(eps * hh * reading)])
        s.doStep(currentCommunicationPoint=i * dt, communicationStepSize=dt)
    assert s.getReal([v["alpha_rad"], v["beta_rad"]]) == first
    s.freeInstance()


def test_parameters_reach_the_run_and_bad_ones_are_logged(fmu):
    _, _, md = fmu
    v = vrs(md)
    dt = start(md, "sim.timestep_s")
    # The deck follows its law: roll amplitude 1 deg at sigma = 1 rad/s, phase 90 deg, so
    # roll(t) = 1 deg * sin(t + 90 deg); tracked to < 1e-9 rad (the deck drive's error).
    s, _ = run_positional(fmu, sets=[("motion.roll_amplitude_deg", 1.0), ("motion.roll_phase_deg", 90.0)], steps=300)
    import math

    t = 300 * dt
    roll = s.getReal([v["deck_roll_rad"]])[0]
    assert abs(roll - math.radians(1.0) * math.sin(t + math.pi / 2)) < 1e-8, roll
    s.freeInstance()
    log = Log()
    s = slave(fmu, log=log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([v["sim.timestep_s"]], [0.02])
    with pytest.raises(Exception):
        s.exitInitializationMode()
    assert any("timestep" in m for _, m in log.messages), log.messages
    s.freeInstance()


def test_integer_and_boolean_parameters_reach_the_run_and_wrong_types_are_logged(fmu):
    """sensor.seed (Integer) and correction.latitude_compensation (Boolean) read back as set, and
    reach the run: another noise seed gives another reading after a few steps. Setting a Real
    parameter through fmi2SetInteger, or any parameter after initialization, is an error the
    logger names."""
    _, _, md = fmu
    v = vrs(md)
    dt = start(md, "sim.timestep_s")

    def reading(seed):
        log = Log()
        s = slave(fmu, log=log)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([v["sensor.noise_deg_rms"]], [0.01])
        s.setInteger([v["sensor.seed"]], [seed])
        s.setBoolean([v["correction.latitude_compensation"]], [True])
        assert s.getInteger([v["sensor.seed"]]) == [seed]
        assert s.getBoolean([v["correction.latitude_compensation"]]) == [True]
        with pytest.raises(Exception):
            s.setInteger([v["correction.epsilon_per_s"]], [1])
        assert any("fmi2SetInteger: no settable Integer parameter" in m for _, m in log.messages), log.messages
        s.exitInitializationMode()
        with pytest.raises(Exception):
            s.setBoolean([v["correction.latitude_compensation"]], [False])
        assert any("fixed once the run is set up" in m for _, m in log.messages), log.messages
        for i in range(3):
            s.doStep(currentCommunicationPoint=i * dt, communicationStepSize=dt)
        r = s.getReal([v["sensor_rad"]])[0]
        s.freeInstance()
        return r

    assert reading(7) != reading(8)


def test_a_saved_state_restored_gives_the_same_outputs_bit_for_bit(fmu):
    """fmi2GetFMUstate after 300 steps of the positional loop, 300 more steps, fmi2SetFMUstate:
    the outputs are those of the saved instant again, and the same 300 steps give every output
    at every step exactly as the first time (the rig is deterministic; the state is replayed).
    A state given back to fmi2GetFMUstate is updated in place, and one freed is NULL."""
    _, _, md = fmu
    v = vrs(md)
    outs = [x.valueReference for x in md.modelVariables if x.causality == "output" and x.type == "Real"]
    dt = start(md, "sim.timestep_s")
    eps = start(md, "correction.epsilon_per_s")
    s, _ = run_positional(fmu, sets=[("sensor.noise_deg_rms", 0.01)], steps=300)

    def steps(first, n):
        seen = []
        for i in range(first, first + n):
            reading, hh = s.getReal([v["sensor_rad"], v["h_n_m_s"]])
            s.setReal([v["outer_torque_n_m"]], [-(eps * hh * reading)])
            s.doStep(currentCommunicationPoint=i * dt, communicationStepSize=dt)
            seen.append(s.getReal(outs))
        return seen

    at_save = s.getReal(outs)
    state = s.getFMUstate()
    first = steps(300, 300)
    assert first[-1] != at_save
    s.setFMUstate(state)
    assert s.getReal(outs) == at_save
    assert steps(300, 300) == first
    # Given back to fmi2GetFMUstate (fmpy's wrapper always asks for a new one: the C call),
    # the state is updated in place: it now holds step 600.
    assert s.fmi2GetFMUstate(s.component, ctypes.byref(state)) == 0
    s.setFMUstate(state)
    assert s.getReal(outs) == first[-1]
    s.freeFMUstate(state)
    assert not state, "a freed state is NULL"
    s.freeInstance()
