"""The hand-built robot's departures from its drawing (components.card.build): each acts as its
physics says, and at its default (the ideal robot) changes nothing."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from components.card import robot as card
from components.models import rigid_body as model
from components.plant.actuator import FlappingActuator
from components.plant.airframe import Airframe
from components.sensors.imu import Imu


def _spun(**params) -> FlappingActuator:
    """An actuator after 3 s at throttle 0.6 on the reference voltage."""
    component = FlappingActuator(params=params)
    component.setup(0.0)
    component.initialize()
    component.throttle = (0.6,) * 3
    component.do_step(0.0, 3.0)
    return component


def test_the_ideal_robot_is_the_default():
    assert card.MODULE_LIFT_FACTOR == card.MOTOR_CONSTANT_FACTOR == (1.0, 1.0, 1.0)
    assert card.COM_OFFSET == card.IMU_MOUNTING_ANGLES == (0.0, 0.0, 0.0)


def test_a_module_lift_factor_scales_its_lift_alone():
    ideal, built = _spun(), _spun(module_lift_factor=(1.05, 1.0, 0.95))
    assert np.array_equal(built.frequency, ideal.frequency)
    assert built.lift / ideal.lift == pytest.approx([1.05, 1.0, 0.95], rel=1e-12)


def _steady_speed(drive, duty: float, voltage: float) -> float:
    """w of G k_t i = c_a w + tau_c with i = (d V - G k_e w) / (R + R_s d^2)."""
    resistance = drive.winding_resistance + drive.supply_resistance * duty ** 2
    k = drive.torque_per_amp
    return ((k * duty * voltage / resistance - drive.friction_torque)
            / (k * k / resistance + drive.aero_damping))


def test_a_motor_constant_factor_sets_its_module_steady_speed():
    ideal, built = _spun(), _spun(motor_constant_factor=(1.1, 1.0, 1.0))
    assert built.frequency[1:] == pytest.approx(ideal.frequency[1:], rel=1e-12)
    drive = ideal.drive
    stronger = dataclasses.replace(drive, torque_per_amp=1.1 * drive.torque_per_amp)
    voltage = card.REFERENCE_VOLTAGE
    assert built.frequency[0] / ideal.frequency[0] == pytest.approx(
        _steady_speed(stronger, 0.6, voltage) / _steady_speed(drive, 0.6, voltage), rel=1e-6)


def test_the_card_tolerances_follow_from_their_sources():
    assert card.COM_TOLERANCE == pytest.approx((9.5 * 2 + 2.6 * 2 + 0.4 * 40.4) / 37.4 * 1e-3,
                                               rel=1e-3)
    assert math.degrees(card.IMU_MOUNTING_TOLERANCE) == pytest.approx(2.578, abs=1e-3)


def test_a_centre_of_mass_offset_moves_the_lifts_lever_arms():
    offset = (0.001, -0.0005, 0.0)
    ideal = Airframe("a").model_parameters()
    moved = Airframe("a", {"com_offset": offset}).model_parameters()
    shift = np.array(moved["module_points"]) - np.array(ideal["module_points"])
    assert shift == pytest.approx(-np.tile(offset, 3), abs=1e-15)
    p = model.pack(model.PARAMETERS, moved)
    x = model.rigid_state((0, 0, 1), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    u = np.zeros(model.size(model.INPUTS))
    u[:3] = card.MASS * card.STANDARD_GRAVITY / 3.0  # equal lifts
    rates = np.array(model.dynamics()(x, u, p)).ravel()[10:13]
    inertia = np.array(card.INERTIA).reshape(3, 3)
    torque = inertia @ rates
    weight = card.MASS * card.STANDARD_GRAVITY  # the lift through the drawing's centre, now off
    assert torque[:2] == pytest.approx([weight * 0.0005, weight * 0.001], rel=1e-9)


def test_a_board_mounted_askew_reads_a_level_body_as_tilted():
    tilt = math.radians(2.0)
    imu = Imu("imu", {"mounting_angles": (tilt, 0.0, 0.0), "accel_noise_density": 0.0,
                      "accel_bias_sigma": 0.0, "accel_bias_walk": 0.0, "accel_resolution": 0.0})
    imu.setup(0.0)
    imu.specific_force = (0.0, 0.0, card.STANDARD_GRAVITY)
    imu.initialize()
    imu.do_step(0.0, 0.005)
    ax, ay, az = imu.accel
    assert math.atan2(ay, az) == pytest.approx(tilt, abs=1e-12)  # R_x(tilt)^T (0, 0, g)
    assert ax == pytest.approx(0.0, abs=1e-12)


def test_the_imu_mounting_at_its_tolerance_dominates_the_hover_error():
    """docs/robot.md section 11: the IMU mounted at -2.58 deg in roll and pitch flies the hover
    with 2.99 / 3.68 deg RMSE against the ideal robot's 0.48 / 1.11 deg."""
    from runner.run import simulate
    from runner.scenario import Overrides, load_scenario
    tilt = -card.IMU_MOUNTING_TOLERANCE
    scenario = load_scenario("scenarios/hover.yaml", Overrides(
        (("imu.mounting_angles", f"[{tilt!r}, {tilt!r}, 0.0]"),)))
    metrics = simulate(scenario, progress=False).metrics
    assert metrics["roll_rmse_deg"] == pytest.approx(2.99, abs=0.05)
    assert metrics["pitch_rmse_deg"] == pytest.approx(3.68, abs=0.05)
