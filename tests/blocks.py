"""Test blocks: small linear systems with exact solutions, for the master's and the scenario
loader's tests. Imported by conftest, so they register only in the test process."""
from __future__ import annotations

import math

from components.base import Component, Input, Output, Parameter


class LinearSystem(Component):
    """Scalar linear system x' = a x + b u, y = c x + d u, stepped exactly.

    With u held over the step (zero-order hold) the exact discrete solution is
    x(t+h) = e^(a h) x(t) + (e^(a h) - 1)/a b u (b h u when a = 0). The output feeds the
    input through only when d != 0, so two of them coupled with d = 0 form no algebraic loop.
    """

    a = Parameter(-1.0, "1/s", "state coefficient")
    b = Parameter(1.0, "1/s", "input coefficient")
    c = Parameter(1.0, "1", "output coefficient")
    d = Parameter(0.0, "1", "direct feedthrough coefficient")
    x0 = Parameter(0.0, "1", "initial state")
    u = Input(0.0, "1", "input")
    y = Output(0.0, "1", "output", depends_on=("u",))
    x = Output(0.0, "1", "state")

    def feedthrough(self) -> dict[str, tuple[str, ...]]:
        """y depends on u within the instant only when d is non-zero."""
        return {"y": ("u",) if self.d else (), "x": ()}

    def setup(self, t0: float) -> None:
        """Start from x0."""
        self.state = self.x0

    def initialize(self) -> None:
        """Output at t0."""
        self._publish()

    def do_step(self, t: float, h: float) -> None:
        """Exact zero-order-hold step."""
        decay = math.exp(self.a * h)
        gain = (decay - 1.0) / self.a if self.a else h
        self.state = decay * self.state + gain * self.b * self.u
        self._publish()

    def _publish(self) -> None:
        self.y = self.c * self.state + self.d * self.u
        self.x = self.state
