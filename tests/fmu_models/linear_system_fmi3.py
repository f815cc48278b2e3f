"""An FMI 3.0 (pythonfmu3) slave of the scalar linear system x' = a x + b u, y = c x + d u,
stepped exactly with u held; the same variables as components.sources.LinearSystem."""
import math

from pythonfmu3 import Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64


class LinearSystemFmi3(Fmi3Slave):
    """Scalar linear system as an FMI 3.0 co-simulation slave."""

    author = "triflap tests"
    description = "x' = a x + b u, y = c x + d u"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.a, self.b, self.c, self.d, self.x0 = -1.0, 1.0, 1.0, 0.0, 0.0
        self.u = self.y = self.x = 0.0
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous))
        for name in ("a", "b", "c", "d", "x0"):
            self.register_variable(Float64(name, causality=Fmi3Causality.parameter,
                                           variability=Fmi3Variability.tunable))
        self.register_variable(Float64("u", causality=Fmi3Causality.input))
        self.register_variable(Float64("y", causality=Fmi3Causality.output))
        self.register_variable(Float64("x", causality=Fmi3Causality.output))

    def exit_initialization_mode(self):
        self.x = self.x0
        self.y = self.c * self.x + self.d * self.u

    def do_step(self, current_time, step_size):
        decay = math.exp(self.a * step_size)
        gain = (decay - 1.0) / self.a if self.a else step_size
        self.x = decay * self.x + gain * self.b * self.u
        self.y = self.c * self.x + self.d * self.u
        return True
