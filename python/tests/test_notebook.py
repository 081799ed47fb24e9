"""The tutorial notebook: its first cell names the extra that runs it, that extra requires
everything it imports, and it runs from top to bottom (so it cannot rot).

./test.sh installs the package as `pip install "./python[notebook]"` and nothing else of what
the notebook needs (requirements-test.txt leaves it out), so the run below is the notebook on
what the extra brought: Jupyter's kernel and notebook runner, matplotlib, pandas, rerun."""

import ast
import importlib.metadata as md
import importlib.util
import pathlib
import re
import shutil
import sys

import nbformat
from nbclient import NotebookClient
from packaging.requirements import Requirement

NOTEBOOK = pathlib.Path(__file__).resolve().parents[1] / "examples" / "tutorial.ipynb"


def _dist(name):
    """A distribution's name as pip compares them (PEP 503)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def _requires():
    """gyro-rig's requirements, installed: (its own, its `notebook` extra's), by name."""
    own, extra = set(), set()
    for r in map(Requirement, md.requires("gyro-rig") or []):
        if r.marker is None:
            own.add(_dist(r.name))
        elif r.marker.evaluate({"extra": "notebook"}):
            extra.add(_dist(r.name))
    return own, extra


def _installed_by(module):
    """The distribution whose files hold a module (by its file: rerun-sdk, for one, puts
    `rerun` on the path through a .pth file, so no top-level name maps to it)."""
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        return None  # not installed at all
    origin = pathlib.Path(spec.origin).resolve()
    for d in md.distributions():
        for f in d.files or []:
            if f.name == origin.name and pathlib.Path(d.locate_file(f)).resolve() == origin:
                return _dist(d.metadata["Name"])
    return None


def _imports(nb):
    """The top-level modules the notebook's code cells import."""
    found = set()
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for node in ast.walk(ast.parse(cell.source)):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                found.add(node.module.split(".")[0])
    return found


def test_the_first_cell_names_the_extra_and_the_extra_covers_every_import():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert 'pip install "./python[notebook]"' in nb.cells[0].source, nb.cells[0].source
    own, extra = _requires()
    assert {"jupyter", "matplotlib", "pandas", "rerun-sdk"} <= extra, extra
    imported = _imports(nb) - set(sys.stdlib_module_names)
    assert {"gyro_rig", "numpy", "matplotlib", "rerun"} <= imported, imported
    uncovered = {m: d for m in sorted(imported) if (d := _installed_by(m)) not in own | extra | {"gyro-rig"}}
    assert not uncovered, f"imported by the notebook, required by neither gyro-rig nor its notebook extra: {uncovered}"


def test_tutorial_notebook_executes(tmp_path):
    shutil.copy(NOTEBOOK, tmp_path / NOTEBOOK.name)
    nb = nbformat.read(tmp_path / NOTEBOOK.name, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # The figures were drawn, and the recording was read back.
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) == 3
    text = "".join(o.get("text", "") for o in outputs)
    assert "/plots/tilt/beta_deg" in text and (tmp_path / "out" / "paper-positional-phase0.rrd").is_file()
