"""Builds the SSP of examples/cosim: the seakeeping and positional-law FMUs with PythonFMU, the
rig's FMU of ship-inputs-positional.toml with `rig fmu`, and SystemStructure.ssd, zipped as

    python examples/cosim/build_ssp.py OUT.ssp [--rig target/release/rig] [--set KEY=VALUE ...]

(`--set` goes to `rig fmu`, e.g. motion.inputs_at=start for a Jacobi master)."""

import argparse
import pathlib
import subprocess
import sys
import tempfile
import zipfile

HERE = pathlib.Path(__file__).resolve().parent


def build(out, rig, sets=()):
    with tempfile.TemporaryDirectory() as d:
        d = pathlib.Path(d)
        for src in ("seakeeping.py", "positional_law.py"):
            r = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", HERE / src, "-d", d], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"pythonfmu build {src}: {r.stderr}")
        args = [rig, "fmu", "--scenario", HERE / "ship-inputs-positional.toml", "--out", d / "rig.fmu"]
        for s in sets:
            args += ["--set", s]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"rig fmu: {r.stderr}")
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            z.write(HERE / "SystemStructure.ssd", "SystemStructure.ssd")
            z.write(d / "Seakeeping.fmu", "resources/seakeeping.fmu")
            z.write(d / "PositionalLaw.fmu", "resources/positional_law.fmu")
            z.write(d / "rig.fmu", "resources/rig.fmu")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--rig", default=str(HERE.parents[1] / "target" / "release" / "rig"))
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    build(a.out, a.rig, a.set)


if __name__ == "__main__":
    main()
