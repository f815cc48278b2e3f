"""A pythonfmu slave of the scalar linear system x' = a x + b u, y = c x + d u (exact ZOH),
written independently of components.sources.LinearSystem with the same variables."""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class LinearSystemSlave(Fmi2Slave):
    """Scalar linear system as an FMI 2.0 co-simulation slave."""

    author = "triflap tests"
    description = "x' = a x + b u, y = c x + d u"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.a, self.b, self.c, self.d, self.x0 = -1.0, 1.0, 1.0, 0.0, 0.0
        self.u = self.y = self.x = 0.0
        for name in ("a", "b", "c", "d", "x0"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Real("x", causality=Fmi2Causality.output))

    def exit_initialization_mode(self):
        self.x = self.x0
        self.y = self.c * self.x + self.d * self.u

    def do_step(self, current_time, step_size):
        decay = math.exp(self.a * step_size)
        gain = (decay - 1.0) / self.a if self.a else step_size
        self.x = decay * self.x + gain * self.b * self.u
        self.y = self.c * self.x + self.d * self.u
        return True
