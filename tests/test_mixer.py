"""Allocation and Mixer: docs/robot.md's matrix, its inverse, throttle map inverse, saturation."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from components.card import robot as card
from allocation_numbers import saturate, throttle_from_frequency
from components.models.allocation import allocation_matrix
from components.control.mixer import Mixer
from components.plant.actuator import FlappingActuator
from components.documents.errors import ScenarioError

K_F, L, A = card.LIFT_PER_HZ, card.ARM_LENGTH, card.ARM_ANGLE
MATRIX = allocation_matrix(K_F, L, A)
LOW, HIGH = card.MIN_FREQUENCY, card.MAX_FREQUENCY
PIN = 1e-6  # relative tolerance of the pinned figures: closed-form allocation, rounding only


def mixer(**params) -> Mixer:
    """A Mixer set up at t0 = 0."""
    component = Mixer(params=params)
    component.setup(0.0)
    return component


def command(component: Mixer, thrust: float, torque: tuple = (0.0, 0.0)) -> Mixer:
    """Set the inputs and step once; the outputs follow within the instant."""
    component.thrust = thrust
    component.torque = torque
    component.do_step(0.0, 0.01)
    return component


# ----- allocation matrix --------------------------------------------------------------------
def test_matrix_derived_from_positions_equals_robot_md():
    expected = np.array([[K_F, K_F, K_F],
                         [0.0, -math.sin(A) * K_F * L, math.sin(A) * K_F * L],
                         [-K_F * L, math.cos(A) * K_F * L, math.cos(A) * K_F * L]])
    assert MATRIX == pytest.approx(expected, rel=1e-15, abs=1e-18)


def test_equal_frequencies_make_no_torque():
    u = MATRIX @ np.full(3, 17.3)
    assert u[0] == pytest.approx(3 * K_F * 17.3)
    assert u[1:] == pytest.approx([0.0, 0.0], abs=1e-15)


def test_more_lift_on_the_back_module_makes_negative_torque_about_y_b():
    u = MATRIX @ np.array([18.0, 17.0, 17.0])
    assert u[2] < 0.0 and u[1] == pytest.approx(0.0, abs=1e-15)  # r x F with r = (+L, 0)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 25.1), min_size=3, max_size=3))
def test_inverse_round_trip(frequencies):
    f = np.array(frequencies)
    assert np.linalg.solve(MATRIX, MATRIX @ f) == pytest.approx(f, abs=1e-9)
    component = command(mixer(), *_wrench(MATRIX @ f))
    assert component.frequency_command == pytest.approx(f, abs=1e-9)


def _wrench(u: np.ndarray) -> tuple[float, tuple]:
    return float(u[0]), (float(u[1]), float(u[2]))


# ----- hover trim (docs/robot.md derived checks) -------------------------------------------------
def test_hover_trim_is_17_3_hz_at_throttle_0_55():
    component = command(mixer(), card.MASS * card.STANDARD_GRAVITY)
    assert component.frequency_command == pytest.approx([17.3] * 3, abs=0.05)
    assert component.throttle == pytest.approx([0.55] * 3, abs=0.01)
    lift_gf = K_F * component.frequency_command / card.GRAM_FORCE
    assert lift_gf == pytest.approx([12.5] * 3, abs=0.05)
    # the model's figures beside docs/robot.md's: Hz, throttle, gf per module
    assert component.frequency_command == pytest.approx([17.288029465930016] * 3, rel=PIN)
    assert component.throttle == pytest.approx([0.5534576061475296] * 3, rel=PIN)
    assert lift_gf == pytest.approx([12.466666666666665] * 3, rel=PIN)


def test_max_tilt_holding_altitude_at_full_lift_is_46_deg():
    full_lift = 3 * K_F * HIGH
    tilt = math.degrees(math.acos(card.MASS * card.STANDARD_GRAVITY / full_lift))
    assert tilt == pytest.approx(46.0, abs=1.0)
    assert tilt == pytest.approx(46.4674846927252, rel=PIN)  # the card's figure, deg


# ----- throttle map -------------------------------------------------------------------------
def test_throttle_map_inverse_round_trip_and_ends():
    vertex = card.THROTTLE_MAP[2] - card.THROTTLE_MAP[1] ** 2 / (4 * card.THROTTLE_MAP[0])
    f = np.linspace(0.1, vertex - 1e-6, 50)
    thr = throttle_from_frequency(f, card.THROTTLE_MAP)
    assert np.polyval(card.THROTTLE_MAP, thr) == pytest.approx(f, abs=1e-6)  # f(thr)
    assert np.all(np.diff(thr) > 0.0)
    ends = throttle_from_frequency(np.array([-1.0, 0.0, 1e-9, vertex + 0.1, HIGH]),
                                   card.THROTTLE_MAP)
    assert ends == pytest.approx([0.0, 0.0, card.THROTTLE_MAP_ZERO, 1.0, 1.0], abs=1e-9)
    assert np.maximum(np.polyval(card.THROTTLE_MAP, [0.1, 1.0]), 0.0) == pytest.approx(
        [0.0, 24.49])  # zero below the map's root


# ----- saturation ---------------------------------------------------------------------------
def test_too_much_thrust_lowers_the_collective_and_keeps_the_torque():
    torque = (2.0e-3, -1.5e-3)
    component = command(mixer(), 0.6, torque)  # above the 0.533 N full lift
    f = component.frequency_command
    assert np.all((f >= LOW - 1e-12) & (f <= HIGH + 1e-12))
    u = MATRIX @ f
    assert u[1:] == pytest.approx(torque, rel=1e-12)
    assert u[0] < 0.6 and max(f) == pytest.approx(HIGH)
    assert u[0] == pytest.approx(0.4953857205520954, rel=PIN)  # N: the mixer's figure


def test_too_little_thrust_raises_the_collective_and_keeps_the_torque():
    torque = (-2.0e-3, 1.0e-3)
    component = command(mixer(), 0.02, torque)
    f = component.frequency_command
    u = MATRIX @ f
    assert min(f) == pytest.approx(LOW, abs=1e-12)
    assert u[1:] == pytest.approx(torque, rel=1e-12)
    assert u[0] > 0.02
    assert u[0] == pytest.approx(0.030485351374508033, rel=PIN)  # N: the mixer's figure


def test_torque_beyond_authority_is_scaled_keeping_its_direction():
    torque = np.array([0.05, 0.03])  # more than any frequencies in range can make
    f = saturate(np.linalg.solve(MATRIX, np.r_[0.3, torque]), LOW, HIGH)
    assert min(f) == pytest.approx(LOW, abs=1e-12) and max(f) == pytest.approx(HIGH)
    made = (MATRIX @ f)[1:]
    assert made[0] / made[1] == pytest.approx(torque[0] / torque[1])
    assert np.linalg.norm(made) < np.linalg.norm(torque)
    assert made == pytest.approx([0.012185994319121509, 0.0073115965914729054], rel=PIN)  # N m


def test_feasible_commands_pass_unchanged():
    f = np.array([10.0, 20.0, 15.0])
    assert saturate(f, LOW, HIGH) == pytest.approx(f)


# ----- component ----------------------------------------------------------------------------
def test_outputs_feed_both_inputs_through():
    feedthrough = Mixer().feedthrough()
    assert set(feedthrough["frequency_command"]) == {"thrust", "torque"}
    assert set(feedthrough["throttle"]) == {"thrust", "torque", "voltage"}


def test_throttle_is_scaled_by_the_supply_voltage():
    reference, sagging = Mixer(), Mixer()
    for mixer, volts in ((reference, card.REFERENCE_VOLTAGE), (sagging, 0.8 * card.REFERENCE_VOLTAGE)):
        mixer.setup(0.0)
        mixer.thrust, mixer.voltage = card.MASS * card.STANDARD_GRAVITY, volts
        mixer.initialize()
    assert sagging.frequency_command == pytest.approx(reference.frequency_command)
    assert sagging.throttle == pytest.approx(reference.throttle / 0.8)


def test_initialize_and_step_follow_the_inputs():
    component = mixer()
    component.initialize()
    assert component.throttle == pytest.approx([0.0] * 3)  # no thrust: modules off
    command(component, 0.3)
    assert component.frequency_command == pytest.approx([0.3 / (3 * K_F)] * 3)


def test_bad_frequency_range_is_refused():
    with pytest.raises(ScenarioError, match="max_frequency: expected a frequency above"):
        mixer(min_frequency=30.0)


def _settled_frequency(throttle: np.ndarray, voltage: float) -> np.ndarray:
    """The modules' frequencies after 2 s at held throttles and supply voltage."""
    modules = FlappingActuator("modules")
    modules.setup(0.0)
    modules.voltage, modules.throttle = voltage, throttle
    modules.initialize()
    for k in range(400):
        modules.do_step(k * 0.005, 0.005)
    return np.array(modules.frequency)


def test_motor_fit_duty_holds_the_hover_frequency_on_a_full_cell():
    # docs/robot.md section 10.1: the scaled map asks a full cell for more than hover. Here the
    # modules are held at 4.2 V with no cell behind them to sag: 20.13 Hz, 36 % more lift
    settled = {}
    for model in ("throttle_map", "motor_fit"):
        component = mixer(duty_model=model)
        component.thrust, component.voltage = card.MASS * card.STANDARD_GRAVITY, 4.2
        component.initialize()
        settled[model] = _settled_frequency(np.array(component.throttle), 4.2)
    assert settled["motor_fit"] == pytest.approx([card.HOVER_FREQUENCY] * 3, abs=1e-6)
    assert settled["throttle_map"] == pytest.approx([20.12574522] * 3, rel=1e-6)
