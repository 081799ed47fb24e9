"""Scenario: the command line's keys, defaults, checks and messages."""

import pytest

import gyro_rig as g

from conftest import ROOT, rig


def cli_message(*args):
    """The message `rig` prints for bad input (after `rig: bad input: `), exit code 2."""
    p = rig(*args, check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("rig: bad input: "), line
    return line[len("rig: bad input: ") :]


def test_builtin_modes_and_files():
    s = g.Scenario.builtin("positional")
    assert s.name == "paper-positional-phase0"
    assert s.origin == "built-in scenario paper-positional-phase0"
    assert g.Scenario.builtin("none").name == "paper-none-phase0"
    assert g.Scenario.builtin("none").get("correction.mode") == "none"
    names = g.Scenario.builtins()
    assert names[:4] == ["none", "positional", "integral-positional", "integral"]
    assert "sea-state-moderate" in names and "relay-erection" in names
    with pytest.raises(g.ScenarioError, match='no built-in scenario named "nope"'):
        g.Scenario.builtin("nope")


def test_set_takes_the_cli_keys_and_values():
    s = g.Scenario.builtin("positional")
    assert s.set("motion.heading_deg", 90) is s
    s.set("sensor.kind", "pendulum").set("correction.sample_hz", 50.0).set("motion.roll_phase_deg=45")
    assert s.get("motion.heading_deg") == 90
    assert s.get("sensor.kind") == "pendulum"
    assert s.get("correction.sample_hz") == 50.0
    assert s.get("motion.roll_phase_deg") == 45
    assert s.overrides == ["motion.heading_deg=90", "sensor.kind=pendulum", "correction.sample_hz=50.0", "motion.roll_phase_deg=45"]
    # The same as the command line's resolved scenario for the same overrides.
    cli = rig("check", ROOT / "scenarios/paper-positional-phase0.toml", "--print", *sum((["--set", o] for o in s.overrides), [])).stdout
    assert s.to_toml() in cli


@pytest.mark.parametrize(
    "key,value",
    [
        ("motion.pitch_amplitude_deg", 85),  # out of range
        ("motion.headng_deg", 90),  # unknown key
        ("sensor.kind", "laser"),  # not an allowed word
        ("sim.duration_s", "long"),  # wrong type
    ],
)
def test_a_bad_value_raises_the_cli_message_and_leaves_the_scenario(key, value):
    path = ROOT / "scenarios/paper-positional-phase0.toml"
    s = g.Scenario.load(path)
    before = s.to_toml()
    with pytest.raises(g.ScenarioError) as e:
        s.set(key, value)
    assert str(e.value) == cli_message("check", path, "--set", f"{key}={value}")
    assert s.to_toml() == before and s.overrides == []


def test_a_dict_sets_several_keys_checked_together():
    s = g.Scenario.builtin("positional")
    with pytest.raises(g.ScenarioError, match="sim.settle_s = 30 must be < sim.duration_s = 2"):
        s.set("sim.duration_s", 2)
    s.set({"sim.duration_s": 2, "sim.settle_s": 1})
    assert (s.get("sim.duration_s"), s.get("sim.settle_s")) == (2, 1)
    assert s.overrides == ["sim.duration_s=2", "sim.settle_s=1"]


def test_load_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle]\nlatitude_deg = 95\n")
    with pytest.raises(g.ScenarioError) as e:
        g.Scenario.load(bad)
    assert str(e.value) == cli_message("check", bad)
    assert "[-90, 90]" in str(e.value)
    with pytest.raises(g.ScenarioError, match="cannot read scenario"):
        g.Scenario.load(tmp_path / "missing.toml")


def test_from_dict_and_toml_round_trip():
    s = g.Scenario.from_dict({"name": "mine", "motion": {"heading_deg": 30.0}, "sim.duration_s": 100})
    assert s.name == "mine" and s.get("motion.heading_deg") == 30.0 and s.get("sim.duration_s") == 100
    # Defaults for what is left out: those of an empty file.
    empty = g.Scenario.from_toml("")
    assert s.get("gyro") == empty.get("gyro")
    again = g.Scenario.from_toml(s.to_toml())
    assert again.to_toml() == s.to_toml()
    assert again.to_dict() == s.to_dict()
    with pytest.raises(TypeError):
        g.Scenario.from_dict({"sim": {"duration_s": None}})
