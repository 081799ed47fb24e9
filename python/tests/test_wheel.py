"""The wheel a package index takes (scripts/wheel.sh, which ./test.sh runs before pytest and
which checks its manylinux tag with auditwheel): its name, tag and contents, and the wheel
installed into a fresh virtual environment, outside the checkout, giving `rig run`'s summary."""

import json
import os
import pathlib
import platform
import subprocess
import sys
import zipfile

from conftest import ROOT, rig_json, without_wall_time

DIST = ROOT / "target" / "dist"


def the_wheel():
    found = sorted(DIST.glob("gyro_rig-*.whl"))
    assert len(found) == 1, f"{DIST}: expected the one wheel scripts/wheel.sh builds, found {found}"
    return found[0]


def test_the_wheel_is_tagged_manylinux_2_28_and_carries_mujoco():
    wheel = the_wheel()
    _, version, python_tag, abi, plat = wheel.stem.split("-")
    assert (python_tag, abi) == ("cp39", "abi3"), wheel.name
    if sys.platform.startswith("linux"):
        # MuJoCo's own wheels' floor: an index takes it, pip on glibc >= 2.28 installs it.
        assert plat == f"manylinux_2_28_{platform.machine()}", wheel.name
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        tags = z.read(f"gyro_rig-{version}.dist-info/WHEEL").decode()
    assert f"Tag: cp39-abi3-{plat}" in tags, tags
    carried = {"gyro_rig/__init__.py", "gyro_rig/_api.py", "gyro_rig/_native.pyi", "gyro_rig/py.typed"}
    if sys.platform.startswith("linux"):
        carried |= {"gyro_rig/_native.abi3.so", "gyro_rig/libmujoco.so.3.17.0"}
    assert carried <= names, sorted(carried - names)


def test_the_wheel_in_a_fresh_environment_gives_rig_runs_summary(tmp_path):
    env = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", str(env)], check=True)
    py = env / "bin" / "python"
    # numpy at the version CI pins, from the index (or pip's cache); the wheel from its file.
    subprocess.run(
        [str(py), "-m", "pip", "install", "--quiet", "-c", str(ROOT / "constraints.txt"), str(the_wheel())],
        check=True,
    )
    clean = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    code = (
        "import gyro_rig as g, gyro_rig._native as n, json; "
        "print(n.__file__); print(json.dumps(g.run(g.Scenario.builtin('positional')).summary))"
    )
    p = subprocess.run([str(py), "-c", code], cwd=tmp_path, capture_output=True, text=True, env=clean)
    assert p.returncode == 0, p.stderr
    native, summary = p.stdout.splitlines()
    assert pathlib.Path(native).is_relative_to(env), native
    if sys.platform.startswith("linux"):
        ldd = subprocess.run(["ldd", native], capture_output=True, text=True, check=True).stdout
        line = next(l for l in ldd.splitlines() if "libmujoco" in l)
        assert str(pathlib.Path(native).parent) in line, line
    cli = rig_json("run", "--mode", "positional", "--json", "--no-record", "--no-plots", "--out", tmp_path / "cli")
    assert without_wall_time(json.loads(summary)) == without_wall_time(cli)
