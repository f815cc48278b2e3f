"""The sensors' compiled laws against the sensor equations restated in numpy, draw for draw.

Each restatement draws from a copy of the sensor's Generator taken before its setup, in the
order the sensor documents (turn-on biases, then per sample its white noise, then its walk), so
the two see the same numbers; the inputs sweep the ranges, saturation and validity limits
included, and the step changes halfway.
"""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from components.base import Component
from components.card import robot
from components.sensors.imu import Imu
from components.sensors.motion_capture import MotionCapture
from components.sensors.optical_flow import OpticalFlow

STEPS = 2000
NOMINAL = 1.0 / robot.SENSOR_RATE  # the step of the sample at t0


def steps(n: int = STEPS) -> list[float]:
    """The step sizes: 5 ms, then 2.5 ms."""
    return [0.005] * (n // 2) + [0.0025] * (n - n // 2)


def rotation(q: np.ndarray) -> np.ndarray:
    """R_BW of a unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def random_quaternion(rng: np.random.Generator, spread: float) -> np.ndarray:
    q = np.r_[1.0, spread * rng.standard_normal(3)]
    return q / np.linalg.norm(q)


def started(cls: type[Component], params: dict, inputs: np.ndarray
            ) -> tuple[Component, np.random.Generator]:
    """A sensor set up and initialised on ``inputs``, and a copy of its Generator as it was."""
    sensor = cls(cls.__name__.lower(), params, seed=5)
    rng = copy.deepcopy(sensor.rng)
    sensor.setup(0.0)
    sensor.inputs[:] = inputs
    sensor.initialize()
    return sensor, rng


# ----- IMU ------------------------------------------------------------------------------------
IMU = {"mounting_angles": (0.04, -0.03, 0.02)}


def imu_sample(imu: Imu, truth: np.ndarray, bias: np.ndarray, white: np.ndarray,
               h: float) -> np.ndarray:
    """R_IB truth + bias + density sqrt(1 / 2h) n, clipped to the range, rounded to the step."""
    roll, pitch, yaw = imu.mounting_angles
    c, s = np.cos, np.sin
    R = (np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
         @ np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]])
         @ np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]]))
    density = np.repeat([imu.gyro_noise_density, imu.accel_noise_density], 3)
    limit = np.repeat([imu.gyro_range, imu.accel_range], 3)
    step = np.repeat([imu.gyro_resolution, imu.accel_resolution], 3)
    board = np.r_[R.T @ truth[:3], R.T @ truth[3:]]
    value = np.clip(board + bias + density * np.sqrt(0.5 / h) * white, -limit, limit)
    return np.round(value / step) * step  # numpy rounds ties to even, as the ADC model


def test_imu_law_is_the_imu_equations():
    inputs = np.random.default_rng(1)
    truth = np.r_[20.0 * inputs.standard_normal(3), 80.0 * inputs.standard_normal(3)]
    imu, rng = started(Imu, IMU, truth)
    bias = np.r_[rng.normal(0.0, imu.gyro_bias_sigma, 3), rng.normal(0.0, imu.accel_bias_sigma, 3)]
    assert np.allclose(imu.outputs, imu_sample(imu, truth, bias, rng.standard_normal(6), NOMINAL),
                       rtol=0, atol=1e-12)
    walk = np.repeat([imu.gyro_bias_walk, imu.accel_bias_walk], 3)
    for k, h in enumerate(steps()):
        truth = np.r_[20.0 * inputs.standard_normal(3), 80.0 * inputs.standard_normal(3)]
        imu.inputs[:] = truth
        imu.do_step(k * h, h)
        noise = rng.standard_normal(12)
        expected = imu_sample(imu, truth, bias, noise[:6], h)
        bias = bias + walk * np.sqrt(h) * noise[6:]  # the walk after the sample
        assert np.allclose(imu.outputs, expected, rtol=0, atol=1e-12), k
    assert np.allclose(imu._bias, bias, rtol=1e-12, atol=0)


def test_imu_quantises_ties_to_the_even_step():
    quiet = {"gyro_bias_sigma": 0.0, "gyro_noise_density": 0.0, "gyro_resolution": 1.0}
    imu, _ = started(Imu, quiet, np.r_[0.5, 1.5, -2.5, 0.0, 0.0, 9.81])
    assert list(imu.gyro) == [0.0, 2.0, -2.0]


# ----- motion capture -------------------------------------------------------------------------
def product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a (x) b."""
    return np.r_[a[0] * b[0] - a[1:] @ b[1:], a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])]


def mocap_sample(mocap: MotionCapture, truth: np.ndarray, jitter: np.ndarray) -> np.ndarray:
    """(p + sigma_p n_p, q (x) exp(sigma_q n_q) normalised)."""
    turn = mocap.attitude_noise * jitter[3:]
    angle = np.linalg.norm(turn)
    q = product(truth[3:], np.r_[np.cos(angle / 2), np.sin(angle / 2) / angle * turn])
    return np.r_[truth[:3] + mocap.position_noise * jitter[:3], q / np.linalg.norm(q)]


def mocap_outputs(pose: np.ndarray) -> np.ndarray:
    """The pose, its Z-X-Y yaw atan2(-R01, R11), valid."""
    R = rotation(pose[3:])
    return np.r_[pose, math.atan2(-R[0, 1], R[1, 1]), 1.0]


@pytest.mark.parametrize("latency", [0.0, 0.012, 0.03])
def test_motion_capture_law_is_the_jitter_and_the_delay(latency):
    inputs = np.random.default_rng(2)
    pose = lambda: np.r_[inputs.standard_normal(3), random_quaternion(inputs, 0.7)]  # noqa: E731
    truth = pose()
    mocap, rng = started(MotionCapture, {"latency": latency}, truth)
    first = mocap_sample(mocap, truth, rng.standard_normal(6))
    assert np.allclose(mocap.outputs, mocap_outputs(first), rtol=0, atol=1e-12)
    line = [first] * round(latency / 0.005)  # sized by the first step, pre-filled
    for k, h in enumerate(steps()):
        truth = pose()
        mocap.inputs[:] = truth
        mocap.do_step(k * h, h)
        line.append(mocap_sample(mocap, truth, rng.standard_normal(6)))
        assert np.allclose(mocap.outputs, mocap_outputs(line.pop(0)), rtol=0, atol=1e-12), k


# ----- optical flow ---------------------------------------------------------------------------
def flow_sample(flow: OpticalFlow, u: np.ndarray, noise: np.ndarray, h: float) -> np.ndarray:
    """d = z / R22; flow = (v_B / d) + (-w_y, w_x); derotated, scaled by the measured range;
    all 0 outside the range, facing up or beyond the flow rate."""
    R = rotation(u[6:10])
    distance = u[2] / R[2, 2] if R[2, 2] > 0 else -1.0
    v_body = R.T @ u[3:6]
    w_x, w_y = u[10], u[11]
    with np.errstate(divide="ignore", invalid="ignore"):  # at d = 0: not valid
        rate = v_body[:2] / distance + np.r_[-w_y, w_x]
    if not (flow.min_range <= distance <= flow.max_range and distance > 0
            and np.all(np.abs(rate) <= flow.max_flow_rate)):
        return np.zeros(4)
    std_a, point_a, std_b, point_b = flow.range_noise_model
    k = np.log(std_b / std_a) / (point_b - point_a)
    measured = distance + std_a * (1 + np.exp(k * (distance - point_a))) * noise[2]
    sigma = flow.noise_density * np.sqrt(0.5 / h)
    return np.r_[(rate + sigma * noise[:2] + np.r_[w_y, -w_x]) * measured, measured, 1.0]


def test_optical_flow_law_is_the_flow_equations():
    inputs = np.random.default_rng(3)

    def state() -> np.ndarray:
        height = inputs.choice([0.0, inputs.uniform(-0.2, 3.5), inputs.uniform(0.1, 2.0)])
        return np.r_[inputs.standard_normal(2), height, inputs.choice([0.2, 4.0]) *
                     inputs.standard_normal(3), random_quaternion(inputs, 0.6),
                     inputs.standard_normal(3)]

    u = state()
    flow, rng = started(OpticalFlow, {}, u)
    assert np.allclose(flow.outputs, flow_sample(flow, u, rng.standard_normal(3), NOMINAL),
                       rtol=0, atol=1e-12)
    valid = 0.0
    for k, h in enumerate(steps()):
        flow.inputs[:] = u = state()
        flow.do_step(k * h, h)
        expected = flow_sample(flow, u, rng.standard_normal(3), h)
        assert np.allclose(flow.outputs, expected, rtol=1e-12, atol=1e-12), k
        valid += expected[-1]
    assert 0.2 * STEPS < valid < 0.8 * STEPS  # both sides of the limits were met
