"""MPU-6500-class inertial measurement unit: three-axis gyroscope and accelerometer."""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from components.card import robot
from components.base import Input, Output, Parameter
from components.codegen import ComponentStep
from components.law import NoiseRows
from components.layout import Layout, pack, size, split
from components.models.frames import from_euler_zxy, matrix_rows
from components.models.noise import walk_sigma, white_sigma
from components.sensors.sampled import SampledSensor

# the per-axis figures, gyro x y z then accelerometer x y z, as the inputs and the outputs
CONSTANTS: Layout = (("to_board", 9), ("white_sigma", 6), ("walk_sigma", 6), ("range", 6),
                     ("resolution", 6))
AXES = 6


def round_half_even(x: ca.SX) -> ca.SX:
    """The nearest integer, ties to the even one, as Python's round (|x| - floor(|x|) is exact)."""
    magnitude = ca.fabs(x)
    whole = ca.floor(magnitude)
    rest = magnitude - whole
    up = ca.logic_or(rest > 0.5, ca.logic_and(rest == 0.5, ca.fmod(whole, 2.0) == 1.0))
    return ca.sign(x) * (whole + up)


def quantised(value: ca.SX, step: ca.SX) -> ca.SX:
    """``value`` on the ADC grid of ``step`` (as it is for a step 0)."""
    return ca.if_else(step > 0.0, round_half_even(value / step) * step, value)


@functools.lru_cache(maxsize=1)
def imu_step() -> ca.Function:
    """(bias, [w_B, f_B], [white, walk] noise, constants) -> (bias+, [gyro, accel]).

    measured = quantised(clip(R_IB truth + bias + sigma_white n_white)), then
    bias+ = bias + sigma_walk n_walk: the sample reads the bias before its walk.
    """
    bias, truth, noise = ca.SX.sym("bias", AXES), ca.SX.sym("u", AXES), ca.SX.sym("n", 2 * AXES)
    constants = ca.SX.sym("c", size(CONSTANTS))
    c = split(constants, CONSTANTS)
    to_board = ca.reshape(c["to_board"], 3, 3)
    in_board = ca.vertcat(to_board @ truth[:3], to_board @ truth[3:])  # the rates, the force
    raw = in_board + bias + c["white_sigma"] * noise[:AXES]
    clipped = ca.fmin(ca.fmax(raw, -c["range"]), c["range"])
    measured = ca.vertcat(*(quantised(clipped[k], c["resolution"][k]) for k in range(AXES)))
    return ca.Function("imu_step", [bias, truth, noise, constants],
                       [bias + c["walk_sigma"] * noise[AXES:], measured])


class Imu(SampledSensor):
    """Gyro and accelerometer: truth + turn-on bias + bias walk + white noise, clipped, quantised.

    Saturation at the full-scale range, quantisation to the 16-bit ADC step (to the nearest
    step, ties to the even one, as Python's round). The truth is measured in the IMU's own
    frame, turned from B by ``mounting_angles`` (Z-X-Y roll, pitch, yaw of the board; zero on
    the ideal robot), so a board mounted askew reads a level body as tilted and the estimator
    levels the board instead.

    Sample rate: one sample per step of this component (the scenario's ``every:`` times the
    communication step; 200 Hz on the prototype). White noise per sample
    sigma = density sqrt(1/(2h)) (band-limited to the Nyquist frequency,
    ``components.models.noise``); the bias walks by walk sqrt(h) per sample, after the sample;
    the turn-on bias is drawn once per run in ``setup``. A step draws the six white-noise values, then the six of the walk; the
    sample at t0 draws the white noise only. The step runs as one compiled C call (``imu_step``).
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
        """Draw the turn-on biases (gyro then accelerometer), lay out the per-axis figures."""
        self._bias = np.concatenate([self.rng.normal(0.0, self.gyro_bias_sigma, 3),
                                     self.rng.normal(0.0, self.accel_bias_sigma, 3)])
        to_board = np.array(matrix_rows(from_euler_zxy(*self.mounting_angles))).T  # B to IMU
        self._constants = pack(CONSTANTS, {
            "to_board": to_board.ravel(order="F"), "white_sigma": np.zeros(AXES),
            "walk_sigma": np.zeros(AXES),
            "range": [self.gyro_range] * 3 + [self.accel_range] * 3,
            "resolution": [self.gyro_resolution] * 3 + [self.accel_resolution] * 3})
        self._noise = NoiseRows(self.rng, 2 * AXES)
        self._step = ComponentStep(imu_step(), self._bias, self._noise.current, self._constants)

    def set_step(self, h: float) -> None:
        """White-noise and bias-walk scales of a sample period h."""
        c = split(self._constants, CONSTANTS)
        c["white_sigma"][:] = [white_sigma(1.0, h) * density for density in
                               [self.gyro_noise_density] * 3 + [self.accel_noise_density] * 3]
        c["walk_sigma"][:] = [walk_sigma(1.0, h) * walk for walk in
                              [self.gyro_bias_walk] * 3 + [self.accel_bias_walk] * 3]

    def initial_noise(self) -> None:
        """The white noise of the sample at t0, drawn ahead of the rows; no walk yet."""
        noise = self._noise.current
        noise[:AXES] = self.rng.standard_normal(AXES)
        noise[AXES:] = 0.0
