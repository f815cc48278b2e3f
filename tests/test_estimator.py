"""The estimator on synthetic flights: truth generated analytically, measured by the sensor models.

The trajectory rests for the alignment, then eases (C2) into a figure flown at ~1 m with a
passive yaw drift; attitude is thrust-aligned (Z_B along a + g Z_W, heading psi), so the
accelerometer sees what a flapping robot's would. Rates and accelerations come from central
differences of the analytic functions.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.estimator import Estimator
from components.sensors.barometer import Barometer
from components.models.frames import euler_zxy, from_euler_zxy, matrix_rows, tilt_from_gravity
from components.sensors.imu import Imu
from components.sensors.motion_capture import MotionCapture
from components.sensors.optical_flow import OpticalFlow

H = 1.0 / robot.SENSOR_RATE  # s
G = robot.STANDARD_GRAVITY
REST, EASE = 1.0, 3.0  # s, at rest for the alignment, then easing into the motion
AMPLITUDE = np.array([0.4, 0.3, 0.2])  # m
FREQUENCY = np.array([0.5, 0.8, 0.6])  # rad/s
HEIGHT = 1.0  # m
YAW_RATE = math.radians(15.0)  # rad/s, passive drift
# Pinned figures of the estimator on these flights, beside the bounds: seeded sensors and a
# deterministic filter, so values to rel PIN (rounding only) and shares of samples inside
# 3 sigma to SHARE (far below one sample).
PIN, SHARE = 1e-6, 1e-6
ONBOARD_INSIDE = {"position": (1.0, 1.0, 0.9846610169491525),
                  "velocity": (0.9997457627118644, 1.0, 1.0)}
MOCAP_INSIDE = {"position": (0.9998275862068966, 1.0, 1.0), "velocity": (1.0, 1.0, 1.0)}


def _ease(t: np.ndarray) -> np.ndarray:
    s = np.clip((t - REST) / EASE, 0.0, 1.0)
    return s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)


def _position(t: np.ndarray) -> np.ndarray:
    tau = (t - REST)[:, None]
    return _ease(t)[:, None] * AMPLITUDE * np.sin(FREQUENCY * tau) + (0.0, 0.0, HEIGHT)


def _attitude(t: np.ndarray, d: float = 1e-3) -> np.ndarray:
    """R_BW (n x 3 x 3): Z_B along the specific force, X_B from the heading (docs/robot.md section
    4)."""
    a = (_position(t + d) - 2 * _position(t) + _position(t - d)) / d ** 2 + (0.0, 0.0, G)
    z_b = a / np.linalg.norm(a, axis=1)[:, None]
    psi = YAW_RATE * _ease(t) * (t - REST)
    x_c = np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], axis=1)
    y_b = np.cross(z_b, x_c)
    y_b /= np.linalg.norm(y_b, axis=1)[:, None]
    return np.stack([np.cross(y_b, z_b), y_b, z_b], axis=2)


def _quaternion(R: np.ndarray) -> np.ndarray:
    w = 0.5 * np.sqrt(1.0 + R[:, 0, 0] + R[:, 1, 1] + R[:, 2, 2])
    return np.stack([w, (R[:, 2, 1] - R[:, 1, 2]) / (4 * w), (R[:, 0, 2] - R[:, 2, 0]) / (4 * w),
                     (R[:, 1, 0] - R[:, 0, 1]) / (4 * w)], axis=1)


def flight(duration: float) -> dict[str, np.ndarray]:
    """True signals at t = k H: position, velocity, quaternion, body rates, specific force."""
    t, d = np.arange(round(duration / H) + 1) * H, 1e-4
    R = _attitude(t)
    Rdot = (_attitude(t + d) - _attitude(t - d)) / (2 * d)
    W = np.einsum("nji,njk->nik", R, Rdot)  # R^T R' = [w]x
    acceleration = (_position(t + d) - 2 * _position(t) + _position(t - d)) / d ** 2
    return {"t": t, "R": R, "position": _position(t),
            "velocity": (_position(t + d) - _position(t - d)) / (2 * d),
            "quaternion": _quaternion(R),
            "body_rates": np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1),
            "specific_force": np.einsum("nji,nj->ni", R, acceleration + (0.0, 0.0, G))}


class Rig:
    """IMU, barometer, optical flow (and motion capture) feeding an estimator, stepped at H."""

    def __init__(self, mocap: bool = False, seed: int = 1, imu: dict | None = None,
                 estimator: dict | None = None) -> None:
        self.imu, self.baro = Imu("imu", imu, seed), Barometer("baro", seed=seed)
        self.flow, self.mocap = OpticalFlow("flow", seed=seed), MotionCapture("mocap", seed=seed)
        self.estimator = Estimator("estimator", estimator, seed)
        self.use_mocap = mocap
        self.sensors = (self.imu, self.baro, self.flow, self.mocap)

    def feed(self, truth: dict, k: int) -> None:
        for sensor in self.sensors:
            for port in ("position", "velocity", "quaternion", "body_rates", "specific_force"):
                if port in sensor._layout and sensor.variable(port).causality == "input":
                    setattr(sensor, port, truth[port][k])

    def wire(self) -> None:
        e = self.estimator
        e.gyro, e.accel, e.baro_altitude = self.imu.gyro, self.imu.accel, self.baro.altitude
        e.flow_velocity, e.flow_height, e.flow_valid = (self.flow.flow_velocity,
                                                        self.flow.height, self.flow.valid)
        if self.use_mocap:
            e.mocap_position, e.mocap_quaternion = (self.mocap.measured_position,
                                                    self.mocap.measured_quaternion)
            e.mocap_valid = self.mocap.valid

    def run(self, truth: dict) -> np.ndarray:
        """Estimator outputs after every step (row k: the state at t = k H)."""
        for component in self.sensors + (self.estimator,):
            component.setup(0.0)
        self.feed(truth, 0)
        for sensor in self.sensors:
            sensor.initialize()
        self.wire()
        self.estimator.initialize()
        rows = [self.estimator.outputs.copy()]
        for k in range(1, len(truth["t"])):
            self.feed(truth, k)
            for sensor in self.sensors:
                sensor.do_step((k - 1) * H, H)
            self.wire()
            self.estimator.do_step((k - 1) * H, H)
            rows.append(self.estimator.outputs.copy())
        return np.array(rows)


def _columns(out: np.ndarray, name: str) -> np.ndarray:
    return out[:, Estimator("e").index(name)]


def _euler(R: np.ndarray) -> np.ndarray:
    return np.array([euler_zxy(r) for r in R])


def _angle_error(estimate: np.ndarray, truth: np.ndarray) -> np.ndarray:
    return np.degrees((estimate - truth + math.pi) % (2 * math.pi) - math.pi)


def _static(roll: float, pitch: float, duration: float) -> dict[str, np.ndarray]:
    n = round(duration / H) + 1
    q = from_euler_zxy(roll, pitch, 0.0)
    R = np.array(matrix_rows(q))
    return {"t": np.arange(n) * H, "R": np.repeat(R[None], n, 0),
            "position": np.tile((0.0, 0.0, 0.04), (n, 1)), "velocity": np.zeros((n, 3)),
            "quaternion": np.tile(q, (n, 1)), "body_rates": np.zeros((n, 3)),
            "specific_force": np.tile(R.T @ (0.0, 0.0, G), (n, 1))}


@pytest.fixture(scope="module")
def onboard() -> tuple[dict, np.ndarray]:
    truth = flight(60.0)
    return truth, Rig().run(truth)


@pytest.fixture(scope="module")
def with_mocap() -> tuple[dict, np.ndarray]:
    truth = flight(30.0)
    return truth, Rig(mocap=True).run(truth)


def _inside_three_sigma(truth: dict, out: np.ndarray, after: float) -> dict[str, np.ndarray]:
    keep = truth["t"] > after
    return {name: np.mean(np.abs(_columns(out, name) - truth[name])[keep]
                          < 3.0 * _columns(out, f"{name}_std")[keep], axis=0)
            for name in ("position", "velocity")}


def test_onboard_errors_stay_inside_three_sigma_of_the_covariance(onboard):
    truth, out = onboard
    for name, fraction in _inside_three_sigma(truth, out, REST).items():
        assert np.all(fraction > 0.95), (name, fraction)
        assert fraction == pytest.approx(ONBOARD_INSIDE[name], abs=SHARE), name  # the model's


def test_onboard_errors_are_small_where_observable(onboard):
    truth, out = onboard
    keep = truth["t"] > REST
    velocity_rms = np.sqrt(np.mean((_columns(out, "velocity") - truth["velocity"])[keep] ** 2, 0))
    height_rms = np.sqrt(np.mean((_columns(out, "position")[:, 2] - truth["position"][:, 2]) ** 2))
    assert np.all(velocity_rms < 0.12) and height_rms < 0.01
    attitude = np.abs(_angle_error(np.stack([_columns(out, n) for n in ("roll", "pitch", "yaw")],
                                            1), _euler(truth["R"])))[keep]
    assert np.all(attitude.max(0) < 4.0) and np.all(np.sqrt(np.mean(attitude ** 2, 0)) < 2.5)
    # the model's figures: m/s, m, deg (roll, pitch, yaw)
    assert velocity_rms == pytest.approx(
        [0.06395353310892975, 0.06398135830745642, 0.01852955599946777], rel=PIN)
    assert height_rms == pytest.approx(0.009244221735623915, rel=PIN)
    assert attitude.max(0) == pytest.approx(
        [1.9178032943450665, 2.5819154569269402, 0.4238212142941908], rel=PIN)
    assert np.sqrt(np.mean(attitude ** 2, 0)) == pytest.approx(
        [1.2834665048014282, 2.1059235777862635, 0.2147054314528781], rel=PIN)


def test_motion_capture_pins_position_and_yaw(with_mocap):
    truth, out = with_mocap
    keep = truth["t"] > REST
    error = _columns(out, "position")[keep] - truth["position"][keep]
    assert np.all(np.sqrt(np.mean(error ** 2, 0)) < 2e-3)
    yaw_error = _angle_error(_columns(out, "yaw"), _euler(truth["R"])[:, 2])[keep]
    assert np.max(np.abs(yaw_error)) < 0.5
    for name, fraction in _inside_three_sigma(truth, out, REST).items():
        assert np.all(fraction > 0.95), (name, fraction)
        assert fraction == pytest.approx(MOCAP_INSIDE[name], abs=SHARE), name  # the model's
    # the model's figures: m, deg
    assert np.sqrt(np.mean(error ** 2, 0)) == pytest.approx(
        [0.00039987997986468257, 0.0003898868971556387, 0.000390829952651844], rel=PIN)
    assert np.max(np.abs(yaw_error)) == pytest.approx(0.13317095575849577, rel=PIN)


def _tilt_error(rig: Rig, roll: float, pitch: float, duration: float) -> np.ndarray:
    out = rig.run(_static(roll, pitch, duration))
    return _angle_error(np.stack([_columns(out, "roll"), _columns(out, "pitch")], 1)[-1],
                        np.array([roll, pitch]))


def test_static_attitude_converges_to_the_tilt_within_a_degree():
    error = _tilt_error(Rig(imu={"accel_bias_sigma": 0.0}), 0.09, -0.05, 5.0)
    assert np.all(np.abs(error) < 0.2)
    assert error == pytest.approx([-0.023012510704998643, -0.01797969044597763], rel=PIN)


def test_static_attitude_error_is_the_tilt_the_accelerometer_bias_implies():
    rig = Rig()
    error = _tilt_error(rig, 0.09, -0.05, 5.0)
    force = np.array(matrix_rows(from_euler_zxy(0.09, -0.05, 0.0))).T @ (0.0, 0.0, G)
    biased = euler_zxy(matrix_rows(tilt_from_gravity(force + rig.imu._bias[3:], 0.0)))
    assert np.allclose(error, _angle_error(np.array(biased[:2]), np.array([0.09, -0.05])),
                       atol=0.2)
    assert np.all(np.abs(error) < math.degrees(3.0 * robot.ACCEL_TURN_ON_BIAS / G))  # 3.5 deg
    assert error == pytest.approx([1.4050819011451114, -2.0075554743399393], rel=PIN)  # deg


def test_attitude_converges_from_a_wrong_start_and_learns_the_gyro_bias():
    rig = Rig(imu={"accel_bias_sigma": 0.0}, estimator={"alignment_time": 0.0})
    truth = _static(math.radians(10.0), 0.0, 30.0)
    truth["specific_force"][0] = 0.0  # nothing to level on at t0: the filter starts level
    out = rig.run(truth)
    assert abs(math.degrees(_columns(out, "roll")[1])) < 0.5
    assert abs(_angle_error(_columns(out, "roll")[-1], math.radians(10.0))) < 0.5
    rates = _columns(out, "body_rates")[-200:].mean(0)
    assert np.all(np.abs(rates[:2]) < 0.1 * rig.imu.gyro_bias_sigma)
    # the model's figures: deg one sample in, deg at the end, rad/s of residual rate
    assert math.degrees(_columns(out, "roll")[1]) == pytest.approx(-0.0037063551045743107,
                                                                   rel=PIN)
    assert _angle_error(_columns(out, "roll")[-1], math.radians(10.0)) == pytest.approx(
        0.018485378636676937, rel=PIN)
    assert rates == pytest.approx(
        [0.0003437626268799086, 0.0007367788231207846, 0.00654970299252339], rel=PIN)


def test_alignment_removes_the_gyro_bias_so_yaw_holds():
    rig = Rig()
    out = rig.run(_static(0.0, 0.0, 20.0))
    assert abs(math.degrees(_columns(out, "yaw")[-1])) < 0.5
    assert np.all(np.abs(_columns(out, "body_rates")[-400:].mean(0)) < math.radians(0.05))
    # the model's figures: deg of yaw after 20 s, rad/s of residual rate
    assert math.degrees(_columns(out, "yaw")[-1]) == pytest.approx(0.12863895399538836, rel=PIN)
    assert _columns(out, "body_rates")[-400:].mean(0) == pytest.approx(
        [-5.557003260999371e-05, -5.600230770938971e-05, 0.00014289539815430342], rel=PIN)


def test_no_motion_capture_wired_means_it_is_ignored():
    truth = _static(0.0, 0.0, 2.0)
    plain, rig = Rig().run(truth), Rig()
    rig.estimator.mocap_position = (5.0, 5.0, 5.0)
    rig.estimator.mocap_quaternion = (0.0, 1.0, 0.0, 0.0)
    assert np.array_equal(rig.run(truth), plain)


def test_every_estimate_feeds_the_measurements_through():
    # the outputs after a step are the posterior of that step's measurements (the default)
    inputs = tuple(v.name for v in Estimator.variables if v.causality == "input")
    feedthrough = Estimator("e").feedthrough()
    assert feedthrough.pop("aligned") == ()  # the alignment's clock alone
    assert all(found == inputs for found in feedthrough.values())


@pytest.mark.parametrize("alignment_time", [0.0, float(robot.ALIGNMENT_TIME)])
def test_aligned_is_0_while_the_alignment_runs_then_1(alignment_time):
    out = Rig(estimator={"alignment_time": alignment_time}).run(_static(0.0, 0.0, 1.0))
    aligned = _columns(out, "aligned")  # row k: t = k H
    first = np.flatnonzero(aligned)[0]
    assert np.all(aligned[first:] == 1.0) and np.all(aligned[:first] == 0.0)
    # without an alignment ready at t0; else from the step after alignment_time (to a step)
    assert (first == 0) if alignment_time == 0.0 else (
        0 < first and abs(first * H - alignment_time) <= 1.01 * H)


def test_alignment_starts_anew_after_a_fall_and_levels_as_at_rest():
    # a robot set down on its side falls 40 ms (no specific force), then rests tilted: it
    # aligns 40 ms later than one at rest from the start, and to the same attitude
    fall, rig = 0.04, {"alignment_time": float(robot.ALIGNMENT_TIME)}
    resting = _static(1.03, 1.33, 1.0)
    dropped = {name: values.copy() for name, values in resting.items()}
    dropped["specific_force"][1:1 + round(fall / H)] = 0.0  # the steps after t0
    runs = [Rig(estimator=rig).run(truth) for truth in (resting, dropped)]
    first = [np.flatnonzero(_columns(out, "aligned"))[0] for out in runs]
    assert first[1] - first[0] == round(fall / H)
    attitudes = [_columns(out, "quaternion")[k] for out, k in zip(runs, first)]
    assert abs(attitudes[0] @ attitudes[1]) > math.cos(math.radians(0.1) / 2.0)


def test_state_round_trip_replays_the_same_estimates():
    truth = flight(3.0)
    rig = Rig()
    rig.run(truth)  # set up, and run to the end once
    estimator, k0 = rig.estimator, len(truth["t"]) // 2
    snapshot = estimator.get_state()

    def replay() -> np.ndarray:
        rows = []
        for k in range(k0, k0 + 50):
            for name in ("gyro", "accel"):
                setattr(estimator, name, truth["body_rates" if name == "gyro" else
                                               "specific_force"][k])
            estimator.do_step(k * H, H)
            rows.append(estimator.outputs.copy())
        return np.array(rows)

    first = replay()
    estimator.set_state(snapshot)
    assert np.array_equal(replay(), first)
