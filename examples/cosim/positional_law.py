"""The positional correction law M = -epsilon*H*s as an FMI 2.0 co-simulation FMU, built with
PythonFMU (`pythonfmu build -f positional_law.py`): it reads the rig's sensor reading s and H,
and gives the outer-axis torque for the coming communication step."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class PositionalLaw(Fmi2Slave):
    author = "gyro-rig"
    description = "positional correction M = -epsilon*H*s"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.epsilon_per_s = 0.1
        self.sensor_rad = 0.0
        self.h_n_m_s = 0.0
        self.outer_torque_n_m = 0.0
        self.register_variable(Real("epsilon_per_s", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable, description="epsilon = k/H (1/s)"))
        self.register_variable(Real("sensor_rad", causality=Fmi2Causality.input, description="the rig's reading s (rad)"))
        self.register_variable(Real("h_n_m_s", causality=Fmi2Causality.input, description="H (N.m.s)"))
        self.register_variable(Real("outer_torque_n_m", causality=Fmi2Causality.output, description="correction torque (N.m)"))

    def do_step(self, current_time, step_size):
        self.outer_torque_n_m = -(self.epsilon_per_s * self.h_n_m_s * self.sensor_rad)
        return True
