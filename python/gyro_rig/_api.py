"""run, compare, analytic and sweep: the command line's commands as Python calls.

Each long call runs the rig on a worker thread (with the GIL released while MuJoCo steps, for
a built-in law) while the calling thread waits in short, interruptible slices: Ctrl-C there
asks the rig to stop at its next observation (``sim.record_hz``), the partial result is kept
exactly as the command line keeps it (``summary["interrupted"]`` true, files written when an
``out`` folder was given) and :class:`Interrupted`, a ``KeyboardInterrupt``, is raised with the
partial result attached. The same slices draw the optional progress bar.
"""

import json
import sys
import threading
import warnings
from os import PathLike
from typing import Any, Callable, Dict, Optional, Sequence, Union

import numpy as np

from . import _native

#: How often the waiting thread wakes to look for Ctrl-C and draw progress (s).
_POLL_S = 0.1


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a call; the partial result is ``.result`` (a :class:`Run` for ``run``,
    a :class:`Sweep` for ``sweep``, the comparison dict for ``compare``), marked interrupted."""

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result

    @property
    def run(self):
        """The partial :class:`Run` (for ``run``)."""
        return self.result


class LawError(RuntimeError):
    """A Python correction law raised an exception: the run stopped at its next observation.
    The law's exception (with its traceback) is ``__cause__``; the partial run is ``.run``."""

    def __init__(self, message, run):
        super().__init__(message)
        self.run = run


class MotionError(RuntimeError):
    """The motion callable of ``run(scenario, motion=…)`` raised, or returned no ship's state:
    the run stopped at that control instant. The exception (with its traceback) is
    ``__cause__``; the partial run is ``.run``."""

    def __init__(self, message, run):
        super().__init__(message)
        self.run = run


class Run:
    """The result of :func:`run`.

    Attributes:
        summary: the run's summary as a dict, the JSON object ``rig run --json`` prints (keys
            in docs/usage.md, "Summary JSON"; ``None`` where the command line prints null).
        samples: the observed series at ``sim.record_hz``, NumPy float64 arrays of one row per
            observation, the instrument's own. The directional gyro's: ``t_s`` (s), ``alpha_rad``
            (azimuth of H, unwrapped), ``beta_rad``
            (its elevation), ``sensor_rad`` (the law's input reading), ``ideal_rad`` (the
            apparent-vertical tilt), ``pendulum_rad``, ``torque_n_m`` (outer axis),
            ``inner_torque_n_m`` (the law's, latitude compensation not included), ``outer_rad``
            and ``inner_rad`` (gimbal angles), ``heading_reading_rad``, ``heading_error_rad``,
            ``gimbal_error_rad``, ``pitch_rad``, ``roll_rad``, ``deck_q`` and ``deck_qd``
            (N×6: east, north, up in m and m/s; yaw, pitch, roll in rad and rad/s),
            ``integral_rad_s``, ``velocity_estimate_m_s`` (NaN without an integrator),
            ``true_speed_m_s``, ``h_level`` (N×3 unit vector of H, level frame ENU) and
            ``specific_force_world`` (N×3, m/s²). The gyro-compass's: ``t_s``, ``azimuth_rad``
            and ``tilt_rad`` (the spin axis in the level frame), ``heading_error_rad``.
        recording: the ``.rrd`` file's path when recorded, else ``None``.
        scenario: the :class:`Scenario` that ran.
    """

    def __init__(self, scenario, summary, samples, headline=None):
        self.scenario = scenario
        self.summary = summary
        self.samples = samples
        self.recording = summary.get("recording")
        self._headline = headline

    def __repr__(self):
        s = self.summary
        state = " INTERRUPTED" if s["interrupted"] else (" DIVERGED" if s["diverged"] else "")
        field, label, unit = self._headline or (None, "", "")
        number = f", {label} {s.get(field)} {unit}" if field else ""
        return f"Run({s['scenario']!r}, {scenario_instrument(self.scenario)}, {s['sim_time_s']} s{number}{state})"


class Sweep:
    """The result of :func:`sweep`.

    Attributes:
        columns: dict of NumPy arrays, one per column of ``sweep.csv``: ``index``, the swept
            keys (floats when every value is a number, else strings), ``status``, the
            instrument's outputs, named as its summary's fields: ``X`` multibody, ``analytic.X``
            closed form, ``simplified.X`` simplified model (the directional gyro's
            ``drift_deg_per_h``, ``simplified.drift_deg_per_h``, ``analytic.drift_deg_per_h``,
            …; the gyro-compass's ``heading_error_deg``, ``analytic.heading_error_deg``, …; NaN
            where a model gives none), ``steps`` and ``wall_time_s``. A column's old name
            (the directional gyro's ``drift_multibody_deg_per_h``, …, docs/results.md) still
            indexes it for one release, with a ``FutureWarning``; the DataFrame has the new
            names only.
        table: the same columns as a pandas DataFrame when pandas is installed, else the dict.
        statistics: per output over the ``ok`` points: ``mean``, ``std``, ``ci95``, ``n`` (an
            old column name indexes it too, as ``columns``).
        partial: not every point finished (interrupted).
        result: the whole ``sweep.json`` object.
    """

    def __init__(self, result, outputs):
        self.result = result
        renamed = dict(_native.renamed_columns(result.get("instrument")))
        self.statistics = _Renamed(result["statistics"], renamed)
        self.partial = result["partial"]
        self.columns = _Renamed(_columns(result, outputs), renamed)
        try:
            import pandas
        except ImportError:
            self.table = self.columns
        else:
            self.table = pandas.DataFrame(dict(self.columns))

    def __repr__(self):
        keys = " × ".join(p["key"] for p in self.result["params"])
        return f"Sweep({self.result['scenario']!r} over {keys}, {len(self.result['rows'])} of {self.result['total_points']} points)"


class _Renamed(dict):
    """A dict of sweep columns (or their statistics) that answers a column's old name
    (``_native.renamed_columns``) with the column, and a ``FutureWarning`` naming the new one."""

    def __init__(self, items, renamed):
        super().__init__(items)
        self._renamed = renamed

    def __missing__(self, key):
        new = self._renamed.get(key)
        if new is None or new not in self:
            raise KeyError(key)
        warnings.warn(
            f"sweep column {key!r} is now {new!r}; the old name is read for one release only (docs/results.md#renamed-fields)",
            FutureWarning,
            stacklevel=2,
        )
        return self[new]


def scenario_instrument(scenario):
    """The instrument of a scenario, for a repr (``instrument NAME``)."""
    return f"instrument {scenario.instrument}"


def _columns(result, outputs):
    """The columns of ``sweep.csv`` as arrays: ``outputs`` are the instrument's (in order)."""
    rows = result["rows"]
    cols = {"index": np.array([r["index"] for r in rows], dtype=np.int64)}
    for k, p in enumerate(result["params"]):
        values = [r["values"][k] for r in rows]
        try:
            cols[p["key"]] = np.array([float(v) for v in values])
        except ValueError:
            cols[p["key"]] = np.array(values, dtype=object)
    cols["status"] = np.array([r["status"] for r in rows], dtype=object)
    for name in outputs:
        cols[name] = np.array([np.nan if r.get(name) is None else r[name] for r in rows])
    cols["steps"] = np.array([r["steps"] for r in rows], dtype=np.int64)
    cols["wall_time_s"] = np.array([r["wall_time_s"] for r in rows])
    return cols


def _bar(progress, total, unit, desc):
    """A tqdm bar (tqdm.auto: a widget in a notebook, text on a terminal) when asked."""
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        warnings.warn("progress=True needs tqdm (pip install tqdm); running without a bar", stacklevel=3)
        return None
    return tqdm(total=total, unit=unit, desc=desc)


def _call(work, monitor, progress, total, unit, desc):
    """Runs ``work()`` on a worker thread, waiting in interruptible slices. Returns (value,
    interrupted)."""
    box = {}
    # An Event, not Thread.join: a join interrupted by KeyboardInterrupt can leave the thread
    # marked finished while it still runs (CPython < 3.13).
    done = threading.Event()

    def target():
        try:
            box["value"] = work()
        except BaseException as e:  # handed to the caller's thread
            box["error"] = e
        finally:
            done.set()

    worker = threading.Thread(target=target, name="gyro_rig", daemon=True)
    bar = _bar(progress, total, unit, desc)
    interrupted = False
    worker.start()
    try:
        try:
            while not done.wait(_POLL_S):
                if bar is not None:
                    bar.update(min(monitor.progress, total) - bar.n)
        except KeyboardInterrupt:
            monitor.stop("interrupted by KeyboardInterrupt (Ctrl-C)")
            interrupted = True
            done.wait()
    finally:
        if bar is not None:
            if not interrupted:
                bar.update(total - bar.n)
            bar.close()
    if "error" in box:
        raise box["error"]
    return box["value"], interrupted


def _samples(raw):
    out = {}
    for name, (buf, cols) in raw.items():
        a = np.frombuffer(buf, dtype="<f8")
        out[name] = a.reshape(-1, cols) if cols > 1 else a
    return out


def run(
    scenario: "_native.Scenario",
    record: bool = False,
    out: Optional[Union[str, PathLike]] = None,
    law: Optional[Any] = None,
    *,
    motion: Optional[Callable[[float], Any]] = None,
    plots: bool = True,
    force: bool = False,
    progress: bool = False,
) -> Run:
    """Runs a scenario through the rig's pipeline, as ``rig run`` does.

    Args:
        scenario: a :class:`Scenario`.
        record: write the rerun recording ``<out>/<name>.rrd`` (``out`` defaults to ``"out"``
            then, as on the command line).
        out: folder for the summary ``<name>.json``, the plots and the recording; ``None``
            (and no ``record``) writes nothing.
        law: a correction law object with ``torques(self, i) -> (outer_n_m, inner_n_m)``
            (see :class:`LawInput`); ``None`` runs the built-in law of ``correction.mode``. An
            instrument without that controller interface (the gyro-compass) refuses it with
            :class:`ScenarioError`.
        motion: for a scenario whose deck moves as outside inputs say
            (``motion.source = "inputs"``): a callable ``motion(t)`` returning the ship's state
            at ``t`` (s), which the rig asks at each control instant for the step's end (or, with
            ``motion.inputs_at = "start"``, its start) and, first, for t = 0: a dict of the motion
            inputs by name (``pitch_rad``, ``pitch_rate_rad_s``, ``roll_rad``,
            ``roll_rate_rad_s``, ``heading_rad``, ``heading_rate_rad_s``, ``heave_m``,
            ``heave_rate_m_s``, ``north_m``, ``north_velocity_m_s``, ``east_m``,
            ``east_velocity_m_s``; a key left out is 0) or a sequence of all twelve in that
            order. The deck follows the piecewise-cubic Hermite of the samples, as from an FMU's
            inputs. A prescribed motion, or an instrument that takes none (the gyro-compass),
            refuses it with :class:`ScenarioError`.
        plots: with ``out``, also write ``<name>-azimuth`` and ``<name>-tilt`` PNG/SVG.
        force: replace the results of a different run of the same name in ``out``
            (``--force``); without it that is a :class:`ScenarioError`.
        progress: draw a progress bar (tqdm) of simulated seconds.

    Returns:
        a :class:`Run`. A run that diverged returns normally with ``summary["diverged"]``.

    Raises:
        ScenarioError: bad input (the model, ``out``), with the command line's message.
        Interrupted: Ctrl-C; the partial run is ``.run``.
        LawError: the Python law raised; its exception is ``__cause__``, the partial run ``.run``.
        MotionError: the motion callable raised or returned no state during the run; its
            exception is ``__cause__``, the partial run ``.run`` (before the run started, at
            t = 0, its exception is raised as it is).
    """
    if record and out is None:
        out = "out"
    monitor = _native.Monitor()

    def work():
        return _native.run(scenario, record, None if out is None else str(out), plots, force, law, monitor, motion)

    raw, interrupted = _call(work, monitor, progress, int(scenario.duration_s + 0.999), "s", scenario.name)
    result = Run(scenario, json.loads(raw["summary"]), _samples(raw["samples"]), tuple(raw["headline"]))
    error = raw["law_error"]
    if error is not None:
        raise LawError(f"the correction law stopped the run at t = {result.summary['sim_time_s']:.3f} s: {error!r}", result) from error
    error = raw["motion_error"]
    if error is not None:
        raise MotionError(f"the motion callable stopped the run at t = {result.summary['sim_time_s']:.3f} s: {error!r}", result) from error
    if interrupted:
        raise Interrupted(f"run {scenario.name} interrupted at t = {result.summary['sim_time_s']:.3f} s; partial results kept", result)
    return result


class Loaded:
    """A finished run read back from its directory by :func:`load`.

    Attributes:
        summary: its summary as a dict, as the run wrote it (``<name>.json``).
        samples: its observed series, as :attr:`Run.samples` gives them: NumPy float64 arrays
            per series name (N×k for a vector), the instrument's own, bit for bit the run's.
        units: the unit of each column (``{"alpha_rad": "rad", "deck_q[3]": "rad", ...}``), the
            columns named as ``rig export`` names them (``h_level.x``, ``deck_q[0]``).
        table: one column per value of a row, as ``rig export`` writes them: a pandas
            DataFrame when pandas is installed, else a dict of NumPy arrays.
        directory: the run's directory.
        recording: the ``.rrd`` file's path when the run recorded one, else ``None``.
    """

    def __init__(self, raw):
        self.summary = json.loads(raw["summary"])
        self.samples = _samples(raw["samples"])
        self.units = {name: unit for name, _, unit in raw["columns"]}
        self.directory = raw["directory"]
        self.recording = self.summary.get("recording")
        columns = {}
        for series, array in self.samples.items():
            names = [c for c, s, _ in raw["columns"] if s == series]
            for k, name in enumerate(names):
                columns[name] = array[:, k] if array.ndim > 1 else array
        try:
            import pandas as pd
        except ImportError:
            self.table = columns
        else:
            self.table = pd.DataFrame(columns)

    def __repr__(self):
        s = self.summary
        n = len(next(iter(self.samples.values()), ()))
        return f"Loaded({s.get('scenario')!r}, {s.get('instrument')!r}, {n} samples, {self.directory!r})"


def load(run: Union[str, PathLike], runs_dir: Union[str, PathLike] = "out") -> Loaded:
    """A finished run's summary and samples, for any instrument, read back from its directory
    (its ``<name>.json`` and ``<name>.samples.arrow``, which every run with an output folder
    writes), as ``rig export`` reads it.

    Args:
        run: the run as ``rig export`` and ``rig diff`` name it: its directory, its summary file,
            ``NAME`` (the newest run of that scenario under ``runs_dir``) or ``NAME~K`` (the
            K-th before it).
        runs_dir: the root of the run history (for ``NAME`` and ``NAME~K``).

    Returns:
        a :class:`Loaded`.

    Raises:
        ScenarioError: no such run, or a run that kept no samples (made without an output
            folder, or by a rig before the samples file), with the command line's message.
    """
    return Loaded(_native.load(str(run), str(runs_dir)))


def compare(scenario: "_native.Scenario", *, progress: bool = False) -> Dict[str, Any]:
    """Closed form, simplified model and the multibody run side by side, the scenario's
    instrument's: the JSON object ``rig compare --json`` prints, as a dict (``closed_form``,
    ``simplified``, ``multibody``, ``interrupted``, ``diverged``, ``warnings``, and the
    instrument's own keys, e.g. the directional gyro's ``closed_form_with_sensor_lag`` for the
    pendulum). Ctrl-C raises :class:`Interrupted` with the partial dict."""
    monitor = _native.Monitor()
    text, interrupted = _call(lambda: _native.compare(scenario, monitor), monitor, progress, int(scenario.duration_s + 0.999), "s", scenario.name)
    result = json.loads(text)
    result.pop("multibody_summary", None)
    if interrupted:
        raise Interrupted(f"compare {scenario.name} interrupted; partial results kept", result)
    return result


def analytic(scenario: "_native.Scenario") -> Dict[str, Any]:
    """The closed forms of a scenario's instrument, instantly: the JSON object ``rig analytic``
    prints, as a dict."""
    return json.loads(_native.analytic(scenario))


def sweep(
    scenario: "_native.Scenario",
    params: Dict[str, Union[str, Sequence[Any]]],
    jobs: Optional[int] = None,
    *,
    out: Optional[Union[str, PathLike]] = None,
    record: bool = False,
    progress: bool = False,
) -> Sweep:
    """Sweeps one or two scenario keys, as ``rig sweep``: every point run with the multibody
    model, the simplified equations and the closed form, on ``jobs`` threads.

    Args:
        scenario: the base :class:`Scenario` (its overrides apply to every point).
        params: ``{key: values}`` with one or two keys, as ``--param KEY --values VALUES``;
            values a list (numbers, strings, booleans) or the command line's text
            (``"0:180:45"``, ``"0,90"``). The first key is outermost.
        jobs: worker threads (default: all cores).
        out: folder for ``sweep.csv``, ``sweep.json`` and the plots (default: none written).
        record: also write each point's recording under ``out/points/``.
        progress: draw a progress bar (tqdm) of finished points.

    Returns:
        a :class:`Sweep` (columns as NumPy arrays, a DataFrame when pandas is installed, the
        statistics block).
    """
    if not isinstance(params, dict) or not params:
        raise _native.ScenarioError("sweep: params must be a dict {key: values} with one or two keys")
    pairs = []
    for key, values in params.items():
        if isinstance(values, str):
            pairs.append((key, _native.parse_values(key, values)))
        else:
            pairs.append((key, [_native._literal(v) for v in values]))
    if jobs is None:
        import os

        jobs = os.cpu_count() or 1
    total = 1
    for _, v in pairs:
        total *= len(v)
    monitor = _native.Monitor()

    def work():
        return _native.sweep(scenario, pairs, jobs, None if out is None else str(out), record, monitor)

    (text, outputs), interrupted = _call(work, monitor, progress, total, "points", scenario.name)
    result = Sweep(json.loads(text), [c for c in outputs.split(",") if c])
    if interrupted:
        raise Interrupted(f"sweep of {scenario.name} interrupted: {len(result.result['rows'])} points kept", result)
    return result


__all__ = ["Interrupted", "LawError", "Run", "Sweep", "analytic", "compare", "run", "sweep"]

if sys.version_info < (3, 9):  # pragma: no cover - the wheel is abi3-py39
    raise ImportError("gyro_rig needs Python 3.9 or later")
