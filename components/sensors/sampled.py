"""Base of the sensors that take one sample per step, as one compiled law."""
from __future__ import annotations

from abc import ABC, abstractmethod

from components.card import robot
from components.base import Component
from components.codegen import ComponentStep
from components.law import Law, NoiseRows


class SampledSensor(Component, ABC, register=False):
    """One sample per step: one call of a compiled ``(state, inputs, noise, *constants) ->
    (state, outputs)`` law on the sensor's arrays, reading one row of standard normal draws.

    Subclasses build ``_noise`` (``NoiseRows``, one row per sample) and ``_step`` (the
    ``ComponentStep``, its noise argument ``_noise.current``) in ``setup`` and give
    ``set_step(h)``, which writes the step-dependent constants (noise scales) when h changes.
    ``initialize`` samples at t0 with the nominal sensor rate (the step is not known yet).
    """

    _noise: NoiseRows
    _step: ComponentStep
    _h = 0.0  # the step the constants are set for (none yet)

    @abstractmethod
    def set_step(self, h: float) -> None:
        """Write the constants that depend on the sample period h."""

    def initial_noise(self) -> None:
        """The draws of the sample at t0 into ``_noise.current``: one row, as every step's."""
        self._noise.take()

    def initialize(self) -> None:
        """A first sample at t0, at the nominal sensor rate."""
        self._use_step(1.0 / robot.SENSOR_RATE)
        self.initial_noise()
        self._step(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """One sample of the inputs held at t."""
        self._use_step(h)
        self._noise.take()
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled sample with its noise rows is the whole step."""
        self._use_step(h)
        return Law(self._step, noise=self._noise)

    def _use_step(self, h: float) -> None:
        if h != self._h:
            self._h = h
            self.set_step(h)
