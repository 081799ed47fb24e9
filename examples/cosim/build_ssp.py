"""Builds an SSP of examples/cosim, zipped as

    python examples/cosim/build_ssp.py OUT.ssp [--variant compass] [--rig target/release/rig] [--set KEY=VALUE ...]

the directional gyro (the default): the seakeeping and positional-law FMUs with PythonFMU, the
rig's FMU of ship-inputs-positional.toml with `rig fmu`, and SystemStructure.ssd; the compass
(`--variant compass`): the seakeeping FMU, the rig's FMU of ship-inputs-compass.toml (the
electric gyro-compass, its built-in law) and SystemStructure-compass.ssd.
(`--set` goes to `rig fmu`, e.g. motion.inputs_at=start for a Jacobi master)."""

import argparse
import pathlib
import subprocess
import sys
import tempfile
import zipfile

HERE = pathlib.Path(__file__).resolve().parent
# Each variant: its SSD, the PythonFMU sources it holds, the rig's scenario.
VARIANTS = {
    "positional": ("SystemStructure.ssd", ("seakeeping.py", "positional_law.py"), "ship-inputs-positional.toml"),
    "compass": ("SystemStructure-compass.ssd", ("seakeeping.py",), "ship-inputs-compass.toml"),
}


def build(out, rig, sets=(), variant="positional"):
    ssd, sources, scenario = VARIANTS[variant]
    with tempfile.TemporaryDirectory() as d:
        d = pathlib.Path(d)
        for src in sources:
            r = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", HERE / src, "-d", d], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"pythonfmu build {src}: {r.stderr}")
        args = [rig, "fmu", "--scenario", HERE / scenario, "--out", d / "rig.fmu"]
        for s in sets:
            args += ["--set", s]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"rig fmu: {r.stderr}")
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            z.write(HERE / ssd, "SystemStructure.ssd")
            z.write(d / "Seakeeping.fmu", "resources/seakeeping.fmu")
            if "positional_law.py" in sources:
                z.write(d / "PositionalLaw.fmu", "resources/positional_law.fmu")
            z.write(d / "rig.fmu", "resources/rig.fmu")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--rig", default=str(HERE.parents[1] / "target" / "release" / "rig"))
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--variant", choices=sorted(VARIANTS), default="positional")
    a = ap.parse_args()
    build(a.out, a.rig, a.set, a.variant)


if __name__ == "__main__":
    main()
