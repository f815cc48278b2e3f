"""Sensor models: noise statistics against the card's figures, determinism, lag, range, delay."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components import registry
from components.card import robot
from components.base import Component
from components.sensors.barometer import Barometer
from components.models.frames import euler_zxy, from_euler_zxy, matrix_rows
from components.sensors.imu import Imu
from components.sensors.motion_capture import MotionCapture
from components.models.noise import range_noise_std, white_sigma
from components.sensors.optical_flow import OpticalFlow

H = 1.0 / robot.SENSOR_RATE  # s
QUIET_IMU = {"gyro_bias_sigma": 0.0, "accel_bias_sigma": 0.0, "gyro_bias_walk": 0.0,
             "accel_bias_walk": 0.0, "gyro_resolution": 0.0, "accel_resolution": 0.0}
LEVEL = tuple(from_euler_zxy(0.0, 0.0, 0.0))
# Beside the tolerance to the datasheet figures, each statistic is pinned to the value these
# seeded models give: the same seed draws the same noise, so rel PIN allows rounding-level
# changes only, and a change to the noise models or to their draws shows.
PIN = 1e-6
WHITE_STD = {"gyro": (0.0017534532161931043, 0.001731236172330231, 0.0017488872467469514),
             "accel": (0.029345937107817716, 0.029344781724311313, 0.029514601120895847)}


def make(cls: type[Component], params: dict | None = None, seed: int = 0,
         **inputs) -> Component:
    """A sensor set up with the given inputs and initialised at t = 0."""
    sensor = cls(cls.__name__.lower(), params, seed)
    sensor.setup(0.0)
    for name, value in inputs.items():
        setattr(sensor, name, value)
    sensor.initialize()
    return sensor


def record(sensor: Component, output: str, steps: int, h: float = H) -> np.ndarray:
    """``output`` after each of ``steps`` steps (rows)."""
    rows = []
    for k in range(steps):
        sensor.do_step(k * h, h)
        rows.append(np.array(getattr(sensor, output), dtype=float, ndmin=1))
    return np.array(rows)


# ----- IMU ------------------------------------------------------------------------------------
def test_imu_white_noise_matches_the_datasheet_densities():
    imu = make(Imu, QUIET_IMU)
    for output, density in (("gyro", robot.GYRO_NOISE_DENSITY),
                            ("accel", robot.ACCEL_NOISE_DENSITY)):
        std = record(imu, output, 20000).std(axis=0)
        assert np.allclose(std, white_sigma(density, H), rtol=0.03)
        assert std == pytest.approx(WHITE_STD[output], rel=PIN), output
    assert math.isclose(white_sigma(robot.GYRO_NOISE_DENSITY, H), math.radians(0.1))


def test_imu_noise_scales_with_the_sample_rate():
    std_fast = record(make(Imu, QUIET_IMU), "gyro", 20000, H).std()
    std_slow = record(make(Imu, QUIET_IMU), "gyro", 20000, 4 * H).std()
    assert math.isclose(std_fast / std_slow, 2.0, rel_tol=0.05)
    assert (std_fast, std_slow) == pytest.approx((0.0017445748826098988, 0.0008722874413049494),
                                                 rel=PIN)


def test_imu_turn_on_bias_is_drawn_per_seed_with_the_configured_spread():
    biases = np.array([make(Imu, seed=seed)._bias for seed in range(300)])
    assert np.allclose(biases[:, :3].std(), robot.GYRO_TURN_ON_BIAS, rtol=0.1)
    assert np.allclose(biases[:, 3:].std(), robot.ACCEL_TURN_ON_BIAS, rtol=0.1)
    assert (biases[:, :3].std(), biases[:, 3:].std()) == pytest.approx(
        (0.02875713486769745, 0.19682216402880826), rel=PIN)
    imu = make(Imu, dict(QUIET_IMU, gyro_noise_density=0.0, accel_noise_density=0.0,
                         gyro_bias_sigma=0.01))
    assert np.allclose(imu.gyro, imu._bias[:3])


def test_imu_bias_walks_by_the_configured_density():
    walk = {"gyro_noise_density": 0.0, "accel_noise_density": 0.0, "gyro_bias_walk": 1e-3,
            "accel_bias_walk": 1e-2}
    imu = make(Imu, dict(QUIET_IMU, **walk))
    steps = np.diff(record(imu, "gyro", 20000), axis=0)
    assert np.allclose(steps.std(), 1e-3 * math.sqrt(H), rtol=0.03)
    assert steps.std() == pytest.approx(7.124937679674446e-05, rel=PIN)
    steps = np.diff(record(imu, "accel", 20000), axis=0)
    assert np.allclose(steps.std(), 1e-2 * math.sqrt(H), rtol=0.03)
    assert steps.std() == pytest.approx(0.0007111855621337349, rel=PIN)


def test_imu_saturates_at_full_scale_and_quantises_to_the_adc_step():
    imu = make(Imu, {"gyro_bias_sigma": 0.0, "accel_bias_sigma": 0.0},
               body_rates=(50.0, -50.0, 0.3), specific_force=(0.0, 0.0, 200.0))
    assert np.allclose(imu.gyro[:2], (robot.GYRO_RANGE, -robot.GYRO_RANGE), rtol=1e-3)
    assert math.isclose(imu.accel[2], robot.ACCEL_RANGE, rel_tol=1e-3)
    counts = np.asarray(imu.gyro) / robot.GYRO_RESOLUTION
    assert np.allclose(counts, np.round(counts))


# ----- determinism ----------------------------------------------------------------------------
SENSORS = {
    Imu: ("gyro", {"body_rates": (0.1, 0.0, 0.0), "specific_force": (0.0, 0.0, 9.8)}),
    Barometer: ("altitude", {"position": (0.0, 0.0, 1.0)}),
    OpticalFlow: ("flow_velocity", {"position": (0.0, 0.0, 1.0), "quaternion": LEVEL,
                                    "velocity": (0.3, 0.0, 0.0)}),
    MotionCapture: ("measured_position", {"position": (1.0, 2.0, 1.0), "quaternion": LEVEL}),
}


@pytest.mark.parametrize("cls", SENSORS, ids=lambda c: c.__name__)
def test_same_seed_same_sequence_different_seed_different(cls):
    output, inputs = SENSORS[cls]
    a, b, c = (record(make(cls, seed=s, **inputs), output, 300) for s in (7, 7, 8))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_sensor_types_are_registered():
    assert {"Imu", "Barometer", "OpticalFlow", "MotionCapture"} <= set(registry.component_types())


# ----- barometer ------------------------------------------------------------------------------
def test_barometer_step_response_is_the_first_order_lag():
    baro = make(Barometer, {"pressure_noise": 0.0, "drift_walk": 0.0, "sample_period": H},
                position=(0.0, 0.0, 0.0))
    baro.position = (0.0, 0.0, 1.0)
    response = record(baro, "altitude", 100)[:, 0]
    expected = 1.0 - np.exp(-np.arange(1, 101) * H / robot.BARO_LAG)
    assert np.allclose(response, expected, atol=1e-12)


def test_barometer_noise_is_the_pressure_noise_through_hydrostatics():
    baro = make(Barometer, {"drift_walk": 0.0, "sample_period": H}, position=(0.0, 0.0, 2.0))
    altitude = record(baro, "altitude", 20000)[:, 0]
    sigma = robot.BARO_PRESSURE_NOISE / (robot.AIR_DENSITY * robot.STANDARD_GRAVITY)
    assert math.isclose(altitude.std(), sigma, rel_tol=0.03) and 0.03 < sigma < 0.05
    assert sigma == pytest.approx(0.04162106991746646, rel=PIN)  # m: the card's figure
    assert abs(altitude.mean() - 2.0) < 4 * sigma / math.sqrt(20000)
    assert (altitude.std(), altitude.mean()) == pytest.approx(
        (0.0417774323246913, 2.0001043842566917), rel=PIN)


def test_barometer_holds_each_conversion_for_its_sample_period():
    altitude = record(make(Barometer, position=(0.0, 0.0, 1.0)), "altitude", 400)[:, 0]
    changes = np.flatnonzero(np.diff(altitude)) + 1
    assert np.all(np.diff(changes) == round(robot.BARO_SAMPLE_PERIOD / H))


# ----- optical flow ---------------------------------------------------------------------------
def _flow(z: float, roll: float = 0.0, **inputs: tuple) -> OpticalFlow:
    return make(OpticalFlow, position=(0.0, 0.0, z), quaternion=tuple(from_euler_zxy(
        roll, 0.0, 0.3)), **inputs)


def test_optical_flow_is_valid_only_inside_its_range():
    for z, valid in ((0.0, 0.0), (0.04, 0.0), (0.1, 1.0), (1.0, 1.0), (2.9, 1.0), (3.5, 0.0)):
        flow = _flow(z, velocity=(0.2, 0.1, 0.0))
        assert flow.valid == valid
        if not valid:
            assert flow.height == 0.0 and np.all(np.asarray(flow.flow_velocity) == 0.0)
    assert _flow(1.0, roll=math.radians(120.0)).valid == 0.0  # looking at the sky
    no_floor = make(OpticalFlow, {"min_range": 0.0}, position=(0.0, 0.0, 0.0), quaternion=LEVEL,
                    velocity=(0.2, 0.0, 0.0))
    assert no_floor.valid == 0.0  # at range 0 the flow is not defined: no division by it
    assert _flow(0.5, velocity=(4.0, 0.0, 0.0)).valid == 0.0  # 8 rad/s: beyond 7.4


def test_optical_flow_measures_body_velocity_after_derotation():
    roll, velocity, rates = 0.2, np.array([0.3, -0.2, 0.1]), (0.5, -0.4, 0.2)
    flow = _flow(1.0, roll=roll, velocity=tuple(velocity), body_rates=rates)
    mean = record(flow, "flow_velocity", 20000).mean(axis=0)
    v_body = np.array(matrix_rows(from_euler_zxy(roll, 0.0, 0.3))).T @ velocity
    assert np.allclose(mean, v_body[:2], atol=0.02)
    assert mean == pytest.approx([0.2283572277098585, -0.25223280674875526], rel=PIN)
    heights = record(flow, "height", 2000)[:, 0]
    assert math.isclose(heights.mean(), 1.0 / math.cos(roll), rel_tol=1e-3)
    assert heights.mean() == pytest.approx(1.0203122609521826, rel=PIN)


def test_optical_flow_velocity_noise_grows_with_height():
    low, high = (record(_flow(z), "flow_velocity", 20000).std(axis=0) for z in (0.5, 2.0))
    assert np.allclose(high / low, 4.0, rtol=0.05)
    assert np.allclose(low, white_sigma(robot.FLOW_NOISE_DENSITY, H) * 0.5, rtol=0.05)
    assert low == pytest.approx([0.2885518224847586, 0.2887054333861439], rel=PIN)
    assert high == pytest.approx([1.1542504668941689, 1.154748088991084], rel=PIN)


def test_range_noise_follows_the_bitcraze_model():
    std_a, point_a, std_b, point_b = robot.RANGE_NOISE_MODEL
    assert math.isclose(range_noise_std(point_a, *robot.RANGE_NOISE_MODEL), 2 * std_a)
    assert math.isclose(range_noise_std(point_b, *robot.RANGE_NOISE_MODEL), std_a + std_b)
    heights = record(_flow(2.5), "height", 20000)[:, 0]
    assert math.isclose(heights.std(), 2 * std_a, rel_tol=0.05)
    assert heights.std() == pytest.approx(0.004955779097508928, rel=PIN)


# ----- motion capture -------------------------------------------------------------------------
def test_motion_capture_delays_a_step_by_the_latency_in_samples():
    quiet = {"position_noise": 0.0, "attitude_noise": 0.0, "latency": 0.02}
    mocap = make(MotionCapture, quiet, position=(0.0, 0.0, 0.0), quaternion=LEVEL)
    mocap.position = (1.0, 0.0, 0.0)
    x = record(mocap, "measured_position", 10)[:, 0]
    delay = round(0.02 / H)
    assert np.all(x[:delay] == 0.0) and np.all(x[delay:] == 1.0)


def test_motion_capture_noise_and_yaw():
    q = tuple(from_euler_zxy(0.1, -0.2, 1.2))
    mocap = make(MotionCapture, position=(1.0, 2.0, 1.0), quaternion=q)
    positions = record(mocap, "measured_position", 20000)
    assert np.allclose(positions.std(axis=0), robot.MOCAP_POSITION_NOISE, rtol=0.05)
    quaternions = record(mocap, "measured_quaternion", 20000)
    angles = np.array([euler_zxy(matrix_rows(qm)) for qm in quaternions[:5000]])
    assert np.allclose(angles.mean(axis=0), (0.1, -0.2, 1.2), atol=1e-4)
    assert np.allclose(angles.std(axis=0), robot.MOCAP_ATTITUDE_NOISE, rtol=0.3)
    assert positions.std(axis=0) == pytest.approx(
        [0.0004956316636195659, 0.00050089114712566, 0.0005011890718450771], rel=PIN)
    assert angles.mean(axis=0) == pytest.approx(
        [0.10000805361666681, -0.19999650471993077, 1.2000000071437606], rel=PIN)
    assert angles.std(axis=0) == pytest.approx(
        [0.0004995430957440794, 0.0004950155847203019, 0.0005090074914318375], rel=PIN)
    assert math.isclose(mocap.yaw, euler_zxy(matrix_rows(quaternions[-1]))[2])
    assert mocap.valid == 1.0
