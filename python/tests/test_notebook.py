"""The tutorial notebook runs from top to bottom (so it cannot rot)."""

import pathlib
import shutil

import nbformat
from nbclient import NotebookClient

NOTEBOOK = pathlib.Path(__file__).resolve().parents[1] / "examples" / "tutorial.ipynb"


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
