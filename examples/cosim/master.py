"""A small FMI 2.0 co-simulation master on fmpy for a System Structure and Parameterization
(SSP 1.0) file: it reads the system's SystemStructure.ssd (validated against the SSP 1.0 schema
that fmpy ships), instantiates each component's FMU, sets the parameters the SSD binds, and steps
the system at a fixed communication step, each connection carrying its output to its input.

    python examples/cosim/master.py SYSTEM.ssp --step 0.02 [--stop 60] [--jacobi]

Gauss-Seidel (the default): the components step in the order the SSD lists them, each with the
inputs the ones before it have just produced — so the rig gets the ship's state at the end of the
step (the rig's `motion.inputs_at = "end"`). Jacobi (`--jacobi`): every input is set from the
outputs at the start of the step, then every component steps (`motion.inputs_at = "start"`).
The communication points are k*h, never a running sum. Prints the end values of every output
connector as JSON."""

import argparse
import json
import shutil
import sys
from xml.etree import ElementTree

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import find_components, read_ssd


class Component:
    """One FMU of the system: its slave, variables, connectors and bound parameters."""

    def __init__(self, element, root):
        self.name = element.name
        path = f"{root}/{element.source}"
        self.unzipped = extract(path)
        md = read_model_description(path, validate=False)
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=element.name)
        self.inputs = [c.name for c in element.connectors if c.kind == "input"]
        self.outputs = [c.name for c in element.connectors if c.kind == "output"]
        self.parameters = {}
        for binding in element.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    self.parameters[p.name] = float(p.value)
        self.values = {}

    def set(self, name, value):
        self.slave.setReal([self.vars[name].valueReference], [value])

    def read_outputs(self):
        vrs = [self.vars[n].valueReference for n in self.outputs]
        for n, v in zip(self.outputs, self.slave.getReal(vrs)):
            self.values[n] = v


def default_stop_s(root):
    """The SSD's DefaultExperiment stopTime (fmpy's read_ssd leaves defaultExperiment unset)."""
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    e = ElementTree.parse(f"{root}/SystemStructure.ssd").getroot().find("ssd:DefaultExperiment", ns)
    if e is None or e.get("stopTime") is None:
        raise SystemExit("SystemStructure.ssd: no DefaultExperiment stopTime; give --stop")
    return float(e.get("stopTime"))


def run(ssp, step_s, stop_s=None, jacobi=False, record=(), each_step=None):
    """Runs the system of `ssp` to `stop_s` (default: the SSD's DefaultExperiment) at the
    communication step `step_s`. `record`: "component.variable" names read after every step
    into lists (with the times, "t_s"). Returns (the end values of every output connector as
    {component: {name: value}}, the recorded series)."""
    ssd = read_ssd(ssp)
    root = extract(ssp)
    try:
        comps = [Component(e, root) for e in find_components(ssd.system)]
        by_name = {c.name: c for c in comps}
        links = [(by_name[c.startElement], c.startConnector, by_name[c.endElement], c.endConnector) for c in ssd.system.connections]
        if stop_s is None:
            stop_s = default_stop_s(root)
        n = round(stop_s / step_s)
        for c in comps:
            c.slave.instantiate()
            c.slave.setupExperiment(startTime=0.0, stopTime=n * step_s)
            c.slave.enterInitializationMode()
            for name, v in c.parameters.items():
                c.set(name, v)
        # Initialization in the SSD's order: each component gets the outputs of those that have
        # left initialization before it leaves it itself (the rig's first motion sample, t = 0).
        done = set()
        for c in comps:
            for a, ca, b, cb in links:
                if b is c and a.name in done:
                    c.set(cb, a.values[ca])
            c.slave.exitInitializationMode()
            c.read_outputs()
            done.add(c.name)
        series = {"t_s": []}
        series.update({r: [] for r in record})
        for k in range(n):
            t = k * step_s
            h = (k + 1) * step_s - t
            if jacobi:
                for a, ca, b, cb in links:
                    b.set(cb, a.values[ca])
                for c in comps:
                    c.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                for c in comps:
                    c.read_outputs()
            else:
                for c in comps:
                    for a, ca, b, cb in links:
                        if b is c:
                            c.set(cb, a.values[ca])
                    c.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                    c.read_outputs()
            series["t_s"].append((k + 1) * step_s)
            for r in record:
                comp, var = r.split(".", 1)
                series[r].append(by_name[comp].slave.getReal([by_name[comp].vars[var].valueReference])[0])
        out = {c.name: dict(c.values) for c in comps}
        for c in comps:
            c.slave.terminate()
            c.slave.freeInstance()
        return out, series
    finally:
        shutil.rmtree(root, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ssp")
    ap.add_argument("--step", type=float, required=True, help="communication step (s)")
    ap.add_argument("--stop", type=float, default=None, help="stop time (s); default the SSD's")
    ap.add_argument("--jacobi", action="store_true", help="Jacobi instead of Gauss-Seidel")
    a = ap.parse_args()
    out, _ = run(a.ssp, a.step, a.stop, a.jacobi)
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
