"""gyro_rig: the MuJoCo test rig for a directional gyroscope with horizontal correction on a
rolling deck, driven from Python.

The calls are named as the command line's commands and take the same scenario keys::

    import gyro_rig as g
    s = g.Scenario.builtin("positional")          # rig run --mode positional
    s.set("motion.roll_phase_deg", 90)            # --set motion.roll_phase_deg=90
    run = g.run(s)                                # the multibody run
    run.summary["drift_deg_per_h"]                # the summary `rig run --json` prints
    run.samples["beta_rad"]                       # NumPy arrays of the observed series
    g.compare(s); g.analytic(s)                   # rig compare --json, rig analytic
    g.sweep(s, {"motion.roll_phase_deg": [0, 45, 90]}, jobs=2)   # rig sweep
    g.load("out/paper-integral/latest").samples   # a finished run read back (rig export)

A correction law in Python is a class with ``torques(self, i) -> (outer_n_m, inner_n_m)``,
passed as ``g.run(s, law=MyLaw())`` (see :class:`LawInput` for ``i``); another instrument's law
(the electric gyro-compass's torquers, the vertical gyro's erection) is a class with
``actuate(self, o)`` over the signals :func:`interface` lists. A deck that moves as
another tool says (``motion.source = "inputs"``) takes the ship's state from a callable,
``g.run(s, motion=lambda t: {"roll_rad": ..., "roll_rate_rad_s": ...})``.
"""

from . import _native
from ._native import (
    DeckState,
    LawInput,
    RigError,
    Scenario,
    ScenarioError,
    deck_angular_velocity,
    interface,
)
from ._api import Interrupted, LawError, Loaded, MotionError, Run, Sweep, analytic, compare, load, run, sweep

__version__ = _native.rig_version

__all__ = [
    "DeckState",
    "Interrupted",
    "LawError",
    "LawInput",
    "Loaded",
    "MotionError",
    "RigError",
    "Run",
    "Scenario",
    "ScenarioError",
    "Sweep",
    "analytic",
    "compare",
    "deck_angular_velocity",
    "interface",
    "load",
    "run",
    "sweep",
]
