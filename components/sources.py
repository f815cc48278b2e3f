"""Signal sources for bench scenarios: a ramp that sweeps an input (the thrust bench's throttle)."""
from __future__ import annotations

from components import ranges
from components.base import Component, Output, Parameter


class Ramp(Component):
    """Source that ramps linearly from ``initial`` to ``final`` over ``duration`` from ``start``.

    value(t) = initial + (final - initial) * clip((t - start) / duration, 0, 1); the output
    after a step describes the end of the step.
    """

    initial = Parameter(0.0, "1", "value before the ramp", valid=ranges.any_real("a level"))
    final = Parameter(1.0, "1", "value after the ramp", valid=ranges.any_real("a level"))
    start = Parameter(0.0, "s", "time the ramp begins",
                      valid=ranges.any_real("a time: before t0, the ramp is under way at t0"))
    duration = Parameter(1.0, "s", "ramp length", valid=ranges.above(0.0, "a ramp takes time"))
    value = Output(0.0, "1", "ramp value")

    def initialize(self) -> None:
        """Value at t0 = 0."""
        self.value = self._at(0.0)

    def do_step(self, t: float, h: float) -> None:
        """Value at t + h."""
        self.value = self._at(t + h)

    def _at(self, t: float) -> float:
        fraction = min(max((t - self.start) / self.duration, 0.0), 1.0)
        return self.initial + (self.final - self.initial) * fraction
