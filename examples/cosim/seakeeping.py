"""A seakeeping model as an FMI 2.0 co-simulation FMU, built with PythonFMU
(`pythonfmu build -f seakeeping.py`): the ship's response to a regular wave met at the
encounter frequency sigma, through its response amplitude operators — pitch theta_m sin(sigma t),
roll phi_m sin(sigma t + Delta), heave z_h sin(sigma t + Delta_h) — on a steady heading, the
vehicle holding its position. Its defaults are the paper's rolling (theta_m = phi_m = 0.05 rad,
sigma = 1 rad/s, Delta = 0).

Its outputs are the rig's motion inputs (docs/scenario.md#motion-from-outside) under the same
names; after fmi2DoStep(t, h) they are the ship's state at t + h, and after the initialization
its state at t = 0, so a Gauss-Seidel master hands the rig the end of each step."""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

OUTPUTS = [
    ("pitch_rad", "rad"), ("pitch_rate_rad_s", "rad/s"),
    ("roll_rad", "rad"), ("roll_rate_rad_s", "rad/s"),
    ("heading_rad", "rad"), ("heading_rate_rad_s", "rad/s"),
    ("heave_m", "m"), ("heave_rate_m_s", "m/s"),
    ("north_m", "m"), ("north_velocity_m_s", "m/s"),
    ("east_m", "m"), ("east_velocity_m_s", "m/s"),
]
PARAMETERS = [
    ("pitch_amplitude_rad", 0.05, "theta_m, bow up"),
    ("roll_amplitude_rad", 0.05, "phi_m, starboard down"),
    ("frequency_rad_s", 1.0, "sigma, the encounter frequency"),
    ("roll_phase_rad", 0.0, "Delta, roll phase relative to pitch"),
    ("heave_amplitude_m", 0.0, "z_h"),
    ("heave_phase_rad", 0.0, "Delta_h, heave phase relative to pitch"),
    ("heading_rad", 0.0, "psi, the steady heading, clockwise from North"),
]


class Seakeeping(Fmi2Slave):
    author = "gyro-rig"
    description = "regular-wave ship response (pitch, roll, heave) through its amplitude operators"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, start, what in PARAMETERS:
            setattr(self, "p_" + name, start)
            self.register_variable(Real("p_" + name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable, description=what))
        for name, unit in OUTPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output, description=unit))

    def state(self, t):
        w = self.p_frequency_rad_s
        values = [
            self.p_pitch_amplitude_rad * math.sin(w * t), self.p_pitch_amplitude_rad * w * math.cos(w * t),
            self.p_roll_amplitude_rad * math.sin(w * t + self.p_roll_phase_rad), self.p_roll_amplitude_rad * w * math.cos(w * t + self.p_roll_phase_rad),
            self.p_heading_rad, 0.0,
            self.p_heave_amplitude_m * math.sin(w * t + self.p_heave_phase_rad), self.p_heave_amplitude_m * w * math.cos(w * t + self.p_heave_phase_rad),
            0.0, 0.0, 0.0, 0.0,
        ]
        for (name, _), v in zip(OUTPUTS, values):
            setattr(self, name, v)

    def exit_initialization_mode(self):
        self.state(0.0)

    def do_step(self, current_time, step_size):
        self.state(current_time + step_size)
        return True
