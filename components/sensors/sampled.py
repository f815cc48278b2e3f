"""Base of the sensors that take one sample per step of their own."""
from __future__ import annotations

from abc import ABC, abstractmethod

from components.card import robot
from components.base import Component


class SampledSensor(Component, ABC, register=False):
    """One sample per step; the step-dependent noise scales are recomputed when h changes.

    ``initialize`` samples at t0 with the nominal sensor rate (the step is not known yet).
    Subclasses give ``set_step(h)`` and ``sample()``.
    """

    @abstractmethod
    def set_step(self, h: float) -> None:
        """Recompute what depends on the sample period h."""

    @abstractmethod
    def sample(self) -> None:
        """Write one measurement of the inputs held now to the outputs."""

    def initialize(self) -> None:
        """A first sample at t0, at the nominal sensor rate."""
        self._h = 1.0 / robot.SENSOR_RATE
        self.set_step(self._h)
        self.sample()

    def do_step(self, t: float, h: float) -> None:
        """One sample of the inputs held at t."""
        if h != self._h:
            self._h = h
            self.set_step(h)
        self.sample()
