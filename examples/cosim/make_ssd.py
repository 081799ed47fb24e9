"""Writes the SSP 1.0 systems of examples/cosim, as examples/cosim/master.py runs them:
SystemStructure.ssd, the seakeeping FMU, the positional law's FMU and the rig's FMU of the
directional gyro; SystemStructure-compass.ssd, the seakeeping FMU and the rig's FMU of the
electric gyro-compass (its built-in law, no law FMU). Run it after changing a connection or a
parameter; the files it writes are the repository's."""

import math
import pathlib
from xml.sax.saxutils import quoteattr

HERE = pathlib.Path(__file__).resolve().parent
MOTION = ["pitch_rad", "pitch_rate_rad_s", "roll_rad", "roll_rate_rad_s", "heading_rad", "heading_rate_rad_s",
          "heave_m", "heave_rate_m_s", "north_m", "north_velocity_m_s", "east_m", "east_velocity_m_s"]
# The paper's rolling exactly as the rig's built-in scenario gives it in degrees (2.864789 deg is
# 0.05 rad to 3e-8), so that the coupled run and rig run --mode positional see one motion.
SHIP = {"p_pitch_amplitude_rad": math.radians(2.864789), "p_roll_amplitude_rad": math.radians(2.864789),
        "p_frequency_rad_s": 1.0, "p_roll_phase_rad": 0.0, "p_heave_amplitude_m": 0.0, "p_heave_phase_rad": 0.0,
        "p_heading_rad": 0.0}
LAW = {"epsilon_per_s": 0.1}
# gyrocompass-rolling-intercardinal-electric's rolling as that scenario gives it: 5 deg of roll
# at 0.7853981634 rad/s (an 8-s period) on course 045, no pitch, no heave.
COMPASS_SHIP = {"p_pitch_amplitude_rad": 0.0, "p_roll_amplitude_rad": math.radians(5.0),
                "p_frequency_rad_s": 0.7853981634, "p_roll_phase_rad": 0.0, "p_heave_amplitude_m": 0.0,
                "p_heave_phase_rad": 0.0, "p_heading_rad": math.radians(45.0)}
# The compass FMU's summary outputs the master reads at the end (final after the last step).
COMPASS_SUMMARY = ["summary.heading_error_deg", "summary.settle_tilt_deg", "summary.sim_time_s"]


def connectors(pairs):
    return "".join(f'          <ssd:Connector name="{n}" kind="{k}"><ssc:Real/></ssd:Connector>\n' for n, k in pairs)


def parameters(values):
    rows = "".join(f'                  <ssv:Parameter name="{n}"><ssv:Real value={quoteattr(repr(v))}/></ssv:Parameter>\n' for n, v in values.items())
    return ("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n"
            '              <ssv:ParameterSet version="1.0" name="values">\n                <ssv:Parameters>\n'
            + rows + "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n"
            "          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n")


def component(name, source, pairs, values=None):
    return (f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="{source}">\n'
            "        <ssd:Connectors>\n" + connectors(pairs).replace("          <", "          <") + "        </ssd:Connectors>\n"
            + (parameters(values) if values else "") + "      </ssd:Component>\n")


def connection(a, ca, b, cb):
    return f'      <ssd:Connection startElement="{a}" startConnector="{ca}" endElement="{b}" endConnector="{cb}"/>\n'


def system(comment, elements, connections, stop_s):
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription version="1.0" name="ship-rig"\n'
            '    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"\n'
            '    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"\n'
            '    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">\n'
            + comment + '  <ssd:System name="ship-rig">\n    <ssd:Elements>\n' + elements
            + "    </ssd:Elements>\n    <ssd:Connections>\n" + connections
            + "    </ssd:Connections>\n  </ssd:System>\n"
            f'  <ssd:DefaultExperiment startTime="0" stopTime="{stop_s}"/>\n'
            "</ssd:SystemStructureDescription>\n")


def ship(values):
    """The seakeeping FMU bound to `values`: its twelve motion outputs."""
    return component("ship", "resources/seakeeping.fmu", [(n, "output") for n in MOTION], values)


def rig(connectors):
    """The rig's FMU: its twelve motion inputs and `connectors`."""
    return component("rig", "resources/rig.fmu", [("motion_" + n, "input") for n in MOTION] + connectors)


MOTION_LINKS = "".join(connection("ship", n, "rig", "motion_" + n) for n in MOTION)


def directional():
    return system(
        '  <!-- The ship (a seakeeping FMU) moves the rig\'s deck; the positional law closes the rig\'s loop.\n'
        '       examples/cosim/master.py steps the components in this order (Gauss-Seidel): the ship to\n'
        '       the step\'s end, the law on the rig\'s reading at its start, then the rig. -->\n',
        ship(SHIP)
        + component("law", "resources/positional_law.fmu", [("sensor_rad", "input"), ("h_n_m_s", "input"), ("outer_torque_n_m", "output")], LAW)
        + rig([("outer_torque_n_m", "input"), ("sensor_rad", "output"), ("h_n_m_s", "output"),
               ("deck_pitch_rad", "output"), ("deck_roll_rad", "output"),
               ("drift_deg_per_h", "output"), ("tilt_amplitude_deg", "output")]),
        MOTION_LINKS
        + connection("rig", "sensor_rad", "law", "sensor_rad")
        + connection("rig", "h_n_m_s", "law", "h_n_m_s")
        + connection("law", "outer_torque_n_m", "rig", "outer_torque_n_m"),
        60)


def compass():
    return system(
        '  <!-- The ship (a seakeeping FMU) rolls the deck of the rig\'s electric gyro-compass, whose\n'
        '       built-in law closes its own loop inside the rig\'s FMU. examples/cosim/master.py steps\n'
        '       the ship to the step\'s end first (Gauss-Seidel), then the rig. -->\n',
        ship(COMPASS_SHIP) + rig([(n, "output") for n in COMPASS_SUMMARY]),
        MOTION_LINKS,
        120)


if __name__ == "__main__":
    (HERE / "SystemStructure.ssd").write_text(directional())
    (HERE / "SystemStructure-compass.ssd").write_text(compass())
