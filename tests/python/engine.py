"""Combustion-torque model of a four-cylinder engine as a pythonfmu co-simulation FMU:
torque = mean + sum of firing-order harmonics of the crank angle (input)."""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

MEAN = 40.0
ORDERS = [(2.0, 30.0, 0.0), (4.0, 8.0, 0.5)]  # (order, amplitude N.m, phase rad)


class Engine(Fmi2Slave):
    author = "Driveline tests"
    description = "Mean torque plus firing-order harmonics of the crank angle"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.crank_angle = 0.0
        self.torque = MEAN + sum(a * math.sin(p) for _, a, p in ORDERS)
        self.register_variable(Real("crank_angle", causality=Fmi2Causality.input))
        self.register_variable(Real("torque", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        # Output for the angle set before this step (pythonfmu updates outputs only here).
        self.torque = MEAN + sum(a * math.sin(o * self.crank_angle + p) for o, a, p in ORDERS)
        return True
