"""Feasibility through differential flatness: hover, rates, torques, violations, re-timing."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.models.allocation import allocation_matrix
from components.planning.feasibility import (MAX_TILT_AT_FULL_LIFT, Vehicle, check,
                                             flat_profile, retime)
from components.planning.minsnap import minimum_snap

PATH = minimum_snap(np.array([[0.0, 0.0, 1.0], [1.0, 0.3, 1.2], [2.0, -0.5, 1.5]]),
                    np.array([1.5, 1.2]))
TIMES = np.linspace(0.1, 2.6, 9)
FAST = minimum_snap(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]), np.array([0.3]))
PIN = 1e-6  # relative tolerance of the pinned figures: closed-form flatness, rounding only


def attitude(trajectory, t: np.ndarray) -> np.ndarray:
    """R = [X_B Y_B Z_B] built directly from the acceleration, no yaw (X_C = X_W)."""
    force = trajectory.acceleration(t) + [0.0, 0.0, robot.STANDARD_GRAVITY]
    z = force / np.linalg.norm(force, axis=1, keepdims=True)
    y = np.cross(z, [1.0, 0.0, 0.0])
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    return np.stack([np.cross(y, z), y, z], axis=2)


def test_hover_needs_the_hover_frequency_and_no_tilt():
    hover = minimum_snap(np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]), np.array([2.0]))
    result = check(hover)
    assert result.feasible
    assert np.allclose(result.profile.frequencies, robot.HOVER_FREQUENCY)
    assert np.allclose(result.profile.tilt, 0.0)


def test_thrust_tilt_and_lift_follow_the_acceleration():
    profile = flat_profile(PATH, TIMES)
    force = robot.MASS * (PATH.acceleration(TIMES) + [0.0, 0.0, robot.STANDARD_GRAVITY])
    assert np.allclose(profile.thrust, np.linalg.norm(force, axis=1))  # u1 = m |a + g Z_W|
    assert np.allclose(profile.tilt, np.arccos(force[:, 2] / np.linalg.norm(force, axis=1)))
    lift = robot.LIFT_PER_HZ * profile.frequencies.sum(axis=1)  # first row of the allocation
    assert np.allclose(lift, profile.thrust)
    allocation = allocation_matrix(robot.LIFT_PER_HZ, robot.ARM_LENGTH, robot.ARM_ANGLE)
    assert np.allclose(profile.frequencies @ allocation[1:].T, profile.torque)


def test_body_rates_are_those_of_the_attitude_along_the_path():
    profile, dt = flat_profile(PATH, TIMES), 1e-6
    rotation = attitude(PATH, TIMES)
    rate = (attitude(PATH, TIMES + dt) - attitude(PATH, TIMES - dt)) / (2 * dt)
    skew = np.einsum("nji,njk->nik", rotation, rate)  # R^T R' = [w]x
    assert np.allclose(profile.body_rates[:, 0], skew[:, 2, 1], atol=1e-7)
    assert np.allclose(profile.body_rates[:, 1], skew[:, 0, 2], atol=1e-7)


def test_planar_angular_acceleration_and_torque():
    # in the x-z plane Y_B stays Y_W and r = 0 exactly, so w' is the derivative of q
    planar = minimum_snap(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.4], [1.5, 0.0, 0.8]]),
                          np.array([1.2, 1.0]))
    profile, dt = flat_profile(planar, TIMES[:-1]), 1e-6
    ahead, behind = flat_profile(planar, TIMES[:-1] + dt), flat_profile(planar, TIMES[:-1] - dt)
    derivative = (ahead.body_rates - behind.body_rates) / (2 * dt)
    assert np.allclose(profile.angular_acceleration, derivative, atol=1e-5)
    inertia = np.reshape(robot.INERTIA, (3, 3))
    w, dw = profile.body_rates, profile.angular_acceleration
    expected = dw @ inertia.T + np.cross(w, w @ inertia.T)  # I w' + w x I w
    assert np.allclose(profile.torque, expected[:, :2])


def test_default_tilt_limit_holds_altitude_at_full_lift():
    assert math.degrees(MAX_TILT_AT_FULL_LIFT) == pytest.approx(46.5, abs=0.1)
    assert math.degrees(MAX_TILT_AT_FULL_LIFT) == pytest.approx(46.4674846927252, rel=PIN)
    assert robot.FULL_LIFT * math.cos(MAX_TILT_AT_FULL_LIFT) == pytest.approx(
        robot.MASS * robot.STANDARD_GRAVITY)


def test_too_fast_path_is_flagged_with_module_frequency_and_time():
    result = check(FAST)  # 1 m in 0.3 s
    assert not result.feasible
    too_high = [v for v in result.violations
                if v.quantity == "frequency" and v.value > robot.MAX_FREQUENCY]
    assert too_high and {v.module for v in too_high} <= {1, 2, 3}
    for violation in too_high:
        assert 0.0 <= violation.start <= violation.time <= violation.end <= FAST.duration
        assert violation.limit == robot.MAX_FREQUENCY
        at_peak = flat_profile(FAST, np.array([violation.time])).frequencies[0]
        assert at_peak[violation.module - 1] == pytest.approx(violation.value)
        assert "frequency" in violation.describe() and f"f{violation.module}" in \
            violation.describe()
    assert any(v.quantity == "tilt" for v in result.violations)  # 83 deg at 0.3 s
    assert any(v.value < 0.0 for v in result.violations if v.quantity == "frequency")
    # the check's figures: 20 violations, the worst module frequency (Hz, f1 at 0.145 s) and
    # the worst tilt (rad)
    assert len(result.violations) == 20
    worst = max(too_high, key=lambda v: v.value)
    assert (worst.module, worst.time) == (1, pytest.approx(0.145, rel=PIN))
    assert worst.value == pytest.approx(1956.7581262051826, rel=PIN)
    assert max(v.value for v in result.violations if v.quantity == "tilt") == pytest.approx(
        1.4537193820507435, rel=PIN)


def test_tilt_limit_is_a_parameter():
    gentle = check(PATH)
    assert gentle.feasible
    strict = check(PATH, Vehicle(max_tilt=math.radians(2.0)))
    assert [v.quantity for v in strict.violations] and all(
        v.quantity == "tilt" and v.value > v.limit for v in strict.violations)
    # the check's figures: one stretch, 0.14..2.605 s, peaking at 0.355 rad at 2.155 s
    (violation,) = strict.violations
    assert (violation.start, violation.time, violation.end, violation.value) == pytest.approx(
        (0.14, 2.155, 2.605, 0.35488049652168074), rel=PIN)


def test_retiming_makes_the_fast_path_feasible_with_the_least_stretch():
    slow, stretch = retime(FAST)
    assert check(slow).feasible
    assert stretch > 1.0 and slow.duration == pytest.approx(0.3 * stretch)
    assert stretch == pytest.approx(3.40625, rel=PIN)  # the search's figure
    assert not check(FAST.scaled(stretch / 1.02)).feasible  # within 1 % of the least
    t = np.linspace(0.0, FAST.duration, 20)
    assert np.allclose(slow.position(t * stretch), FAST.position(t))  # the same path
    assert retime(slow)[1] == 1.0
