"""Type stubs of gyro_rig._native, the Rust extension (python/src/). The public names are
re-exported by gyro_rig."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

_Path = Union[str, PathLike]
_Value = Union[bool, int, float, str, Sequence[Any], Dict[str, Any]]

rig_version: str

class ScenarioError(ValueError):
    """Bad input: a scenario key, value, file or model, with the command line's message
    (what `rig` prints after ``rig: bad input: ``)."""

class RigError(RuntimeError):
    """An error that stopped the rig (I/O while writing results, …)."""

class Scenario:
    """A scenario: what to simulate, with the keys, defaults and checks of the command line's
    scenario files and ``--set`` (docs/scenario.md)."""

    @staticmethod
    def builtin(name: str) -> "Scenario":
        """The paper's scenario for a correction mode, as ``rig run --mode NAME`` (``none``,
        ``positional``, ``integral-positional``, ``integral``), or a shipped scenario by its
        name, as ``rig run --scenario NAME`` (``Scenario.builtins()``), e.g.
        ``"sea-state-moderate"``."""
    @staticmethod
    def builtins() -> List[str]:
        """The names ``builtin`` takes: the modes, then the built-in scenarios."""
    @staticmethod
    def load(path: _Path) -> "Scenario":
        """Reads a scenario file (TOML), as ``rig run --scenario PATH``; a relative
        ``sim.model_path`` or ``motion.file`` in it is relative to the file."""
    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> "Scenario":
        """A scenario from TOML text; ``origin`` names it in messages."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Scenario":
        """A scenario from a dict of sections (``{"motion": {"heading_deg": 90}}``); a dotted
        key (``{"motion.heading_deg": 90}``) is an override as ``set`` makes it."""
    def set(self, key: Union[str, Dict[str, _Value], List[str]], value: Optional[_Value] = None) -> "Scenario":
        """Overrides a key as ``--set KEY=VALUE`` does and returns the scenario:
        ``s.set("motion.heading_deg", 90)`` or ``s.set("motion.heading_deg=90")``; a dict sets
        several keys at once, checked together as several ``--set`` are
        (``s.set({"sim.duration_s": 20, "sim.settle_s": 5})``), and so does a list of
        ``KEY=VALUE`` strings. A bad key or value raises
        ScenarioError with the command line's message and leaves ``s`` as it was."""
    def copy(self) -> "Scenario":
        """An independent copy."""
    def to_toml(self) -> str:
        """The resolved scenario (every key, after overrides and defaults) as TOML, as
        ``rig check FILE --print`` prints it."""
    def to_dict(self) -> Dict[str, Any]:
        """The resolved scenario as a dict of sections."""
    def get(self, key: str) -> Any:
        """The value of one key of the resolved scenario (``"motion.heading_deg"``); KeyError
        for an unknown key."""
    @property
    def instrument(self) -> str:
        """The instrument on the deck (``instrument``; the default when the scenario names
        none)."""
    @property
    def name(self) -> str:
        """The scenario's name (the stem of its output files)."""
    @property
    def origin(self) -> str:
        """Where it came from, as the command line names it (a file path, ``built-in scenario
        …``)."""
    @property
    def overrides(self) -> List[str]:
        """The overrides applied, as ``KEY=VALUE`` strings (the summary's
        ``provenance.overrides``)."""
    @property
    def duration_s(self) -> float:
        """Simulated time (s), ``sim.duration_s``."""

class DeckState:
    """The deck's joint state at the middle of the coming step: positions ``q``, rates ``qd``
    and accelerations ``qdd`` of the six deck joints in the order east, north, up (m, m/s,
    m/s²), yaw, pitch, roll (rad, rad/s, rad/s²)."""

    @property
    def q(self) -> Tuple[float, float, float, float, float, float]:
        """Positions: east, north, up (m), yaw, pitch, roll (rad)."""
    @property
    def qd(self) -> Tuple[float, float, float, float, float, float]:
        """Rates: east, north, up (m/s), yaw, pitch, roll (rad/s)."""
    @property
    def qdd(self) -> Tuple[float, float, float, float, float, float]:
        """Accelerations: east, north, up (m/s²), yaw, pitch, roll (rad/s²)."""
    def angular_velocity_rad_s(self) -> Tuple[float, float, float]:
        """The deck's angular velocity in the level frame (rad/s; east, north, up)."""

class LawInput:
    """What a correction law's ``torques(self, i)`` sees at one control instant: the fields of
    the Rust ``LawInput`` under the same names."""

    @property
    def t_s(self) -> float:
        """Time of the sample (s)."""
    @property
    def dt_s(self) -> float:
        """Time since the previous call (s): the timestep, or the sample period of a sampled
        controller (``correction.sample_hz``; the first call gets the same value)."""
    @property
    def reading_rad(self) -> float:
        """The configured sensor's reading after its bias, noise and resolution (rad): the
        tilt s of H above the apparent horizontal."""
    @property
    def raw_rad(self) -> float:
        """The same sensor's raw reading (rad), before bias, noise and resolution."""
    @property
    def deck(self) -> DeckState:
        """The deck's joint state at the middle of the coming step."""
    @property
    def h_n_m_s(self) -> float:
        """H = J·Ω of the instrument (N·m·s), for laws written per unit H."""

class Monitor:
    """A stop request and a progress count shared with a running call."""

    def __init__(self) -> None: ...
    def stop(self, reason: str) -> None:
        """Asks the call to stop at its next observation, keeping what ran."""
    @property
    def progress(self) -> int:
        """Whole simulated seconds of a run, finished points of a sweep."""

def deck_angular_velocity(q: Sequence[float], qd: Sequence[float]) -> Tuple[float, float, float]:
    """The deck's angular velocity in the level frame (rad/s; east, north, up) from the deck
    joints' positions ``q`` and rates ``qd`` (6 each, DeckState order)."""

def interface(
    scenario: Scenario,
) -> Tuple[str, List[Tuple[str, str, str]], List[Tuple[str, str, str]]]:
    """The controller interface of the scenario's instrument, what a law passed as
    ``run(s, law=…)`` reads and writes: its name, its observations and its actuations, each a
    list of (name, unit, description) in the order the law gets and gives them. For the
    directional gyro's correction torques a law is a class with ``torques(self, i) ->
    (outer_n_m, inner_n_m)`` (``i`` a :class:`LawInput`); for any other interface (the electric
    gyro-compass's torquers, the vertical gyro's erection rates) a class with ``actuate(self,
    o)``: ``o`` is a dict of the observations by name, and it returns the actuations, a
    sequence of floats in this order or a dict by name (a name left out holds its last value).
    Raises :class:`ScenarioError` with the reason for an instrument that has none."""

def run(
    scenario: Scenario,
    record: bool,
    out: Optional[str],
    plots: bool,
    force: bool,
    law: Optional[Any],
    monitor: Monitor,
    motion: Optional[Callable[[float], Any]] = None,
) -> Dict[str, Any]:
    """One run (``gyro_rig.run``): ``summary`` (JSON text), ``samples``, ``headline``,
    ``law_error`` and ``motion_error`` (the exception that stopped the run, or None)."""
def compare(scenario: Scenario, monitor: Monitor) -> str: ...
def analytic(scenario: Scenario) -> str: ...
def sweep(
    scenario: Scenario, params: List[Tuple[str, List[str]]], jobs: int, out: Optional[str], record: bool, monitor: Monitor
) -> Tuple[str, str]: ...
def parse_values(key: str, spec: str) -> List[str]: ...
def load(run: str, runs_dir: str) -> Dict[str, Any]:
    """A finished run read back (``gyro_rig.load``): ``summary`` (JSON text), ``samples`` (per
    series: its values as little-endian float64 bytes and its columns per row), ``columns``
    (name, series, unit per column) and ``directory``."""
def renamed_columns(instrument: Optional[str]) -> List[Tuple[str, str]]: ...
def _literal(value: Any) -> str: ...
