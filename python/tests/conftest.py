"""Shared helpers: the checkout, the `rig` binary of the same build, a scratch folder."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def rig_binary():
    """target/release/rig, built by ./test.sh's cargo step (built here when missing)."""
    path = ROOT / "target" / "release" / "rig"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "rig"], cwd=ROOT, check=True)
    return path


def rig(*args, cwd=None, check=True):
    """Runs `rig ARGS`; returns the completed process (text)."""
    p = subprocess.run([str(rig_binary()), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rig {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def rig_json(*args, cwd=None):
    return json.loads(rig(*args, cwd=cwd).stdout)


def python(code, cwd):
    """Runs code in a fresh interpreter (this venv's) from `cwd`; returns stdout."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    p = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise AssertionError(f"python exited {p.returncode}: {p.stderr}")
    return p.stdout


def without_wall_time(summary):
    """A summary with the wall time left out (the one field two equal runs do not share)."""
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


@pytest.fixture
def scratch(tmp_path):
    return tmp_path
