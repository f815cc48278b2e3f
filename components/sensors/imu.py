"""MPU-6500-class inertial measurement unit: three-axis gyroscope and accelerometer."""
from __future__ import annotations

import numpy as np

from components.card import robot
from components.base import Input, Output, Parameter
from components.models.frames import from_euler_zxy, matrix_rows
from components.models.noise import NormalStream, walk_sigma, white_sigma
from components.sensors.sampled import SampledSensor


class Imu(SampledSensor):
    """Gyro and accelerometer: truth + turn-on bias + bias walk + white noise, clipped, quantised.

    Saturation at the full-scale range, quantisation to the 16-bit ADC step. The truth is
    measured in the IMU's own frame, turned from B by ``mounting_angles`` (Z-X-Y roll, pitch,
    yaw of the board; zero on the ideal robot), so a board mounted askew reads a level body as
    tilted and the estimator levels the board instead.

    Sample rate: one sample per step of this component (the scenario's ``every:`` times the
    communication step; 200 Hz on the prototype). White noise per sample
    sigma = density sqrt(1/(2h)) (band-limited to the Nyquist frequency, ``sensors.noise``); the
    bias walks by walk sqrt(h) per sample; the turn-on bias is drawn once per run in ``setup``.
    Left out: scale-factor and cross-axis errors, g-sensitivity of the gyro, the digital
    low-pass filter's phase lag and temperature effects.
    """

    gyro_noise_density = Parameter(robot.GYRO_NOISE_DENSITY)
    gyro_bias_sigma = Parameter(robot.GYRO_TURN_ON_BIAS)
    gyro_bias_walk = Parameter(robot.GYRO_BIAS_WALK)
    gyro_range = Parameter(robot.GYRO_RANGE)
    gyro_resolution = Parameter(robot.GYRO_RESOLUTION)
    accel_noise_density = Parameter(robot.ACCEL_NOISE_DENSITY)
    accel_bias_sigma = Parameter(robot.ACCEL_TURN_ON_BIAS)
    accel_bias_walk = Parameter(robot.ACCEL_BIAS_WALK)
    accel_range = Parameter(robot.ACCEL_RANGE)
    accel_resolution = Parameter(robot.ACCEL_RESOLUTION)
    mounting_angles = Parameter(robot.IMU_MOUNTING_ANGLES)

    body_rates = Input((0.0, 0.0, 0.0), "rad/s", "true angular velocity in B")
    specific_force = Input((0.0, 0.0, 0.0), "m/s2", "true non-gravitational acceleration in B")
    gyro = Output((0.0, 0.0, 0.0), "rad/s", "measured angular velocity in B")
    accel = Output((0.0, 0.0, 0.0), "m/s2", "measured specific force in B")

    def setup(self, t0: float) -> None:
        """Draw the turn-on biases (gyro then accelerometer) and cache the per-axis figures."""
        self._bias = np.concatenate([self.rng.normal(0.0, self.gyro_bias_sigma, 3),
                                     self.rng.normal(0.0, self.accel_bias_sigma, 3)]).tolist()
        self._normal = NormalStream(self.rng)
        self._range = [self.gyro_range] * 3 + [self.accel_range] * 3
        self._resolution = [self.gyro_resolution] * 3 + [self.accel_resolution] * 3
        self._densities = [self.gyro_noise_density] * 3 + [self.accel_noise_density] * 3
        self._walks = [self.gyro_bias_walk] * 3 + [self.accel_bias_walk] * 3
        to_board = np.array(matrix_rows(from_euler_zxy(*self.mounting_angles))).T  # B to IMU
        self._to_board = np.kron(np.eye(2), to_board)  # the rates and the force alike

    def do_step(self, t: float, h: float) -> None:
        """One sample of the inputs held at t, then the biases walk over h."""
        super().do_step(t, h)
        self._bias = [bias + sigma * noise for bias, sigma, noise in
                      zip(self._bias, self._walk_sigma, self._normal.take(6))]

    def set_step(self, h: float) -> None:
        """White-noise and bias-walk scales of a sample period h."""
        self._white_sigma = [white_sigma(1.0, h) * density for density in self._densities]
        self._walk_sigma = [walk_sigma(1.0, h) * walk for walk in self._walks]

    def sample(self) -> None:
        """Truth + bias + white noise, clipped to the range, quantised."""
        # inputs (rates, force) and outputs (gyro, accel) share one layout of 6 values;
        # measurement = truth + bias + white noise, then saturation and the ADC step
        measured = []
        for truth, bias, sigma, noise, limit, step in zip(
                (self._to_board @ self.inputs).tolist(), self._bias, self._white_sigma, self._normal.take(6),
                self._range, self._resolution):
            value = min(max(truth + bias + sigma * noise, -limit), limit)
            measured.append(round(value / step) * step if step > 0.0 else value)
        self.outputs[:] = measured
