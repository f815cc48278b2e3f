"""SPL06-001-class barometer: pressure altitude with conversion lag, noise, drift and hold."""
from __future__ import annotations

from components import ranges
from components.card import robot
from components.base import Component, Input, Output, Parameter
from components.models.noise import NormalStream, lag_gain, walk_sigma


class Barometer(Component):
    """Altitude from static pressure, as the firmware reads it.

    The pressure follows the true altitude through a first-order lag (the oversampled
    conversion averages over ~104 ms) and slowly drifts (a random walk in Pa, board warming).
    Every ``sample_period`` a conversion completes: the reading is the lagged pressure altitude
    plus the drift and one draw of the conversion noise, converted by hydrostatics
    dz = -dp / (rho g); between conversions the reading is held, so a 200 Hz reader sees each
    value ~25 times. The reference pressure is that of z = 0 (the firmware's ground zero), so
    without noise and drift the output is the world altitude of the centre of mass. Left out:
    ground effect and downwash on the static port, temperature compensation errors.
    """

    pressure_noise = Parameter(robot.BARO_PRESSURE_NOISE)
    sample_period = Parameter(robot.BARO_SAMPLE_PERIOD)
    lag = Parameter(robot.BARO_LAG)
    drift_walk = Parameter(robot.BARO_DRIFT_WALK)
    air_density = Parameter(robot.AIR_DENSITY)
    gravity = Parameter(robot.STANDARD_GRAVITY, physical=True,
                        valid=ranges.above(0.0, "a pressure altitude divides by rho g"))

    position = Input((0.0, 0.0, 0.0), "m", "true centre of mass in W")
    altitude = Output(0.0, "m", "pressure altitude above z = 0")

    def setup(self, t0: float) -> None:
        """No drift at power-up: the firmware zeroes the barometer."""
        self._metres_per_pascal = 1.0 / (self.air_density * self.gravity)
        self._drift = 0.0
        self._lagged = 0.0
        self._next_conversion = t0 + self.sample_period
        self._period, self._noise = self.sample_period, self.pressure_noise
        self._normal = NormalStream(self.rng)
        self._h = 0.0

    def initialize(self) -> None:
        """A first conversion at t0, settled on the initial altitude."""
        self._lagged = self.inputs.item(2)
        self._convert()

    def do_step(self, t: float, h: float) -> None:
        """Lag and drift over h; a new reading when a conversion completes."""
        if h != self._h:
            self._h, self._lag_gain = h, lag_gain(self.lag, h)
            self._drift_sigma = walk_sigma(self.drift_walk, h)
        self._lagged += self._lag_gain * (self.inputs.item(2) - self._lagged)
        self._drift += self._drift_sigma * self._normal.one()
        end = t + h
        if end >= self._next_conversion - 0.5 * h:
            self._next_conversion = max(self._next_conversion + self._period, end)
            self._convert()

    def _convert(self) -> None:
        # p = p0 - rho g z: a pressure error dp reads as the altitude error -dp / (rho g)
        error = self._drift + self._noise * self._normal.one()
        self.outputs[0] = self._lagged - error * self._metres_per_pascal
