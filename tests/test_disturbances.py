"""Disturbances: yaw-torque statistics and Dryden turbulence variance and correlation."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.plant.disturbances import Gust, YawDisturbance

# Beside the tolerance to the configured statistics, each one is pinned to the value these
# seeded models give: same seed, same draws, so rel PIN (and abs ABS for the statistics of
# ~0) allows rounding-level changes only, and a change to the models or their draws shows.
PIN, ABS = 1e-6, 1e-9
DRYDEN_CORRELATION = {  # lag (samples) -> autocorrelation of u, v, w
    10: (0.6037151617540293, 0.4599832471564609, 0.46320404099600837),
    20: (0.36779370910866555, 0.19127472951695562, 0.18821112455877817),
    40: (0.1281959689679307, 0.0033976695392630646, -0.007919091290311065)}


def series(component, output: str, steps: int, h: float) -> np.ndarray:
    """``output`` at t0 and after each of ``steps`` steps of h (rows)."""
    component.setup(0.0)
    component.initialize()
    rows = [np.array(getattr(component, output), ndmin=1, dtype=float)]
    for k in range(steps):
        component.do_step(k * h, h)
        rows.append(np.array(getattr(component, output), ndmin=1, dtype=float))
    return np.array(rows)


def autocorrelation(x: np.ndarray, lag: int) -> float:
    """Normalised autocorrelation of a zero-mean-ised series at ``lag`` samples."""
    x = x - x.mean()
    return float(np.mean(x[:-lag] * x[lag:]) / x.var())


# ----- yaw torque -----------------------------------------------------------------------------
def test_yaw_torque_has_the_configured_mean_spread_and_correlation_time():
    h, tau = 0.1, robot.YAW_TORQUE_CORRELATION_TIME
    torque = series(YawDisturbance("yaw", seed=3), "yaw_torque", 100000, h)[:, 0]
    sigma = robot.YAW_TORQUE_VARIATION
    assert abs(torque.mean() - robot.YAW_TORQUE) < 0.1 * sigma
    assert math.isclose(torque.std(), sigma, rel_tol=0.05)
    assert abs(autocorrelation(torque, round(tau / h)) - math.exp(-1.0)) < 0.05
    pinned = (8.652559488455194e-05, 1.7247749554182146e-05, 0.3659984140000731)  # N m, N m, 1
    found = (torque.mean(), torque.std(), autocorrelation(torque, round(tau / h)))
    assert found == pytest.approx(pinned, rel=PIN)


def test_yaw_drift_it_causes_is_a_few_degrees_per_second():
    drift = math.degrees(robot.YAW_TORQUE / robot.YAW_DAMPING)
    assert 3.0 < drift < 30.0
    assert 5e-5 < robot.YAW_TORQUE < 2e-4  # N.m
    assert drift == pytest.approx(10.774127250945988, rel=PIN)  # deg/s: the card's figures
    assert robot.YAW_TORQUE == pytest.approx(8.623434937993784e-05, rel=PIN)


def test_disabled_disturbances_are_zero():
    assert np.all(series(YawDisturbance("y", {"enabled": False}), "yaw_torque", 50, 0.01) == 0)
    assert np.all(series(Gust("g", {"enabled": False, "mean_wind": [1.0, 0.0, 0.0]}), "wind",
                         50, 0.01) == 0)


@pytest.mark.parametrize("cls, output", [(YawDisturbance, "yaw_torque"), (Gust, "wind")])
def test_same_seed_same_sequence_different_seed_different(cls, output):
    a, b, c = (series(cls("d", seed=s), output, 200, 0.01) for s in (1, 1, 2))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


# ----- Dryden turbulence ----------------------------------------------------------------------
def test_card_defaults_are_the_mil_f_8785c_low_altitude_form_at_10_ft():
    sigma_u, sigma_v, sigma_w = robot.GUST_INTENSITY
    assert math.isclose(sigma_w, 0.1 * 15 * 0.514444, rel_tol=1e-3)
    assert math.isclose(sigma_u / sigma_w, 1.0 / (0.177 + 0.00823) ** 0.4, rel_tol=1e-9)
    assert math.isclose(robot.GUST_LENGTH_SCALE[0], 10 / (0.177 + 0.00823) ** 1.2 * 0.3048)
    assert math.isclose(robot.GUST_LENGTH_SCALE[2], 3.048) and sigma_u == sigma_v


@pytest.fixture(scope="module")
def turbulence() -> np.ndarray:
    """A long calm-air sample: L = 2 m at V = 2 m/s (T = 1 s), sampled at 20 Hz."""
    gust = Gust("gust", {"intensity": (1.0, 0.5, 0.3), "length_scale": (2.0, 2.0, 2.0),
                         "min_advection_speed": 2.0}, seed=5)
    return series(gust, "wind", 200000, 0.05)


def test_dryden_variance_is_the_configured_intensity(turbulence):
    assert np.allclose(turbulence.std(axis=0), (1.0, 0.5, 0.3), rtol=0.05)
    assert np.all(np.abs(turbulence.mean(axis=0)) < 0.05)
    assert turbulence.std(axis=0) == pytest.approx(
        [0.9904303459304911, 0.5042625058292475, 0.29997410397979657], rel=PIN)
    assert turbulence.mean(axis=0) == pytest.approx(
        [-0.007467591647319202, 0.002214027309260912, -0.000874340314462713], rel=PIN, abs=ABS)


@pytest.mark.parametrize("lag", [10, 20, 40])
def test_dryden_correlation_follows_the_model(turbulence, lag):
    tau = lag * 0.05  # s, with T = L / V = 1 s
    assert abs(autocorrelation(turbulence[:, 0], lag) - math.exp(-tau)) < 0.05
    for axis in (1, 2):  # (1 - tau / 2T) exp(-tau / T): zero at 2 T
        expected = (1.0 - tau / 2.0) * math.exp(-tau)
        assert abs(autocorrelation(turbulence[:, axis], lag) - expected) < 0.05
    found = [autocorrelation(turbulence[:, axis], lag) for axis in range(3)]
    assert found == pytest.approx(DRYDEN_CORRELATION[lag], rel=PIN, abs=ABS)


def test_turbulence_axes_follow_the_mean_wind():
    gust = Gust("gust", {"mean_wind": (0.0, 3.0, 0.0), "intensity": (1.0, 0.2, 0.2),
                         "length_scale": (3.0, 3.0, 3.0)}, seed=2)
    wind = series(gust, "wind", 50000, 0.05)
    assert np.allclose(wind.mean(axis=0), (0.0, 3.0, 0.0), atol=0.1)
    assert np.allclose(wind.std(axis=0), (0.2, 1.0, 0.2), rtol=0.1)
    assert wind.mean(axis=0) == pytest.approx(
        [0.005948148714908587, 2.9558812958982013, 0.00020488962560231586], rel=PIN, abs=ABS)
    assert wind.std(axis=0) == pytest.approx(
        [0.19765915910604653, 1.0311243293669348, 0.19795120011628545], rel=PIN)
    assert gust.speed == 3.0


def test_a_constant_torque_without_variation():
    torque = series(YawDisturbance("yaw", {"variation": 0.0}), "yaw_torque", 20, 0.01)
    assert np.all(torque == robot.YAW_TORQUE)
