"""The SE(3) law (docs/robot.md section 4) against hand computation, trim, yaw symmetry and
limits."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.control.sampled import GATES
from components.control.se3 import Se3Controller
from components.models.frames import zxy_yaw_rate

# simple parameters for the hand computations
MASS, G = 0.04, 10.0
SIMPLE = {"model_mass": MASS, "model_gravity": G, "position_gain": (0.5, 0.5, 0.5),
          "velocity_gain": (0.1, 0.1, 0.1), "attitude_gain": (20.0, 20.0, 0.0),
          "rate_gain": (5.0, 5.0, 0.0), "model_inertia": (1e-4, 1e-4, 2e-4)}
REFERENCES = ("position_reference", "velocity_reference", "acceleration_reference",
              "jerk_reference")


def rz(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def rx(a: float) -> np.ndarray:
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def ry(a: float) -> np.ndarray:
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def quaternion(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(w, x, y, z) of Rz(yaw) Rx(roll) Ry(pitch), as the product of three half-angle turns."""
    def mul(a, b):
        return np.concatenate([[a[0] * b[0] - a[1:] @ b[1:]],
                               a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])])
    half = [np.array([math.cos(x / 2), *(math.sin(x / 2) * np.eye(3)[k])])
            for x, k in ((yaw, 2), (roll, 0), (pitch, 1))]
    return mul(mul(half[0], half[1]), half[2])


def controller(params: dict | None = None, **inputs) -> Se3Controller:
    """A set-up, initialised controller with the given inputs (others at their start)."""
    se3 = Se3Controller(params=params)
    se3.setup(0.0)
    for name, value in inputs.items():
        se3.inputs[se3.index(name)] = value
    se3.initialize()
    se3.do_step(0.0, 0.01)
    return se3


def read(se3: Se3Controller, name: str):
    value = se3.outputs[se3.index(name)]
    return value.copy() if isinstance(value, np.ndarray) else float(value)


def test_level_offset_in_x_by_hand():
    # p = (0.1, 0, 0), everything else zero, level and yaw 0:
    # F_des = -K_p e_p + m g Z_W = (-0.05, 0, 0.4); u1 = F_des . Z_B = 0.4
    # Z_B,des = F_des / 0.403113 = (-0.124035, 0, 0.992278); X_C = (1, 0, 0)
    # Y_B,des = Z_B,des x X_C / |..| = (0, 1, 0)
    # X_B,des = Y_B,des x Z_B,des = (0.992278, 0, 0.124035)
    # R = I: e_R = 1/2 (R_des^T - R_des)^vee = (0, 0.124035, 0)
    # [u2, u3] = -J k_R e_R = (0, -1e-4 * 20 * 0.124035) = (0, -2.48069e-4)
    se3 = controller(SIMPLE, position=(0.1, 0.0, 0.0))
    assert read(se3, "thrust") == pytest.approx(0.4)
    np.testing.assert_allclose(read(se3, "attitude_error"), [0.0, 0.124035, 0.0], atol=1e-6)
    np.testing.assert_allclose(read(se3, "torque"), [0.0, -2.48069e-4], atol=1e-9)
    np.testing.assert_allclose(read(se3, "position_error"), [0.1, 0.0, 0.0])


def hand_law(state: dict, params: dict) -> dict:
    """docs/robot.md section 4 written out with plain numpy, independently of the component."""
    m, g = params["model_mass"], params["model_gravity"]
    r = rz(state["yaw"]) @ rx(state["roll"]) @ ry(state["pitch"])
    x_b, y_b, z_b = r[:, 0], r[:, 1], r[:, 2]
    e_p = state["position"] - state["position_reference"]
    e_v = state["velocity"] - state["velocity_reference"]
    f_des = (-np.array(params["position_gain"]) * e_p - np.array(params["velocity_gain"]) * e_v
             + m * g * np.array([0, 0, 1]) + m * state["acceleration_reference"])
    u1 = f_des @ z_b
    z_des = f_des / np.linalg.norm(f_des)
    x_c = np.array([math.cos(state["yaw"]), math.sin(state["yaw"]), 0.0])
    y_des = np.cross(z_des, x_c) / np.linalg.norm(np.cross(z_des, x_c))
    r_des = np.column_stack([np.cross(y_des, z_des), y_des, z_des])
    s = 0.5 * (r_des.T @ r - r.T @ r_des)
    e_r = np.array([s[2, 1], s[0, 2], s[1, 0]])
    j = state["jerk_reference"]
    h_w = m / u1 * (j - (z_b @ j) * z_b)
    w = state["body_rates"]
    # psi' of Z-X-Y Euler: p = c(th) phi' - c(phi) s(th) psi', r = s(th) phi' + c(phi) c(th) psi'
    phi, th = state["roll"], state["pitch"]
    yaw_rate = (math.cos(th) * w[2] - math.sin(th) * w[0]) / math.cos(phi)
    w_des = np.array([-h_w @ y_b, h_w @ x_b, yaw_rate * z_b[2]])
    inertia = np.array(params["model_inertia"])
    moment = (-inertia * np.array(params["attitude_gain"]) * e_r
              - inertia * np.array(params["rate_gain"]) * (w - w_des))
    return {"thrust": u1, "torque": moment[:2], "attitude_error": e_r, "position_error": e_p}


GENERAL = {"position": np.array([0.3, -0.2, 1.1]), "velocity": np.array([0.2, 0.1, -0.05]),
           "position_reference": np.array([0.1, 0.05, 1.0]),
           "velocity_reference": np.array([0.3, -0.1, 0.0]),
           "acceleration_reference": np.array([0.4, 0.2, 0.3]),
           "jerk_reference": np.array([-0.5, 1.0, 0.2]), "body_rates": np.array([0.3, -0.4, 2.0]),
           "roll": 0.12, "pitch": -0.08, "yaw": 0.9}


def component_inputs(state: dict) -> dict:
    """The controller's inputs for a state given by Euler angles."""
    inputs = {k: v for k, v in state.items() if k not in ("roll", "pitch")}
    inputs["quaternion"] = quaternion(state["roll"], state["pitch"], state["yaw"])
    return inputs


def test_general_state_matches_the_law_written_out():
    se3 = controller(SIMPLE, **component_inputs(GENERAL))
    expected = hand_law(GENERAL, SIMPLE)
    for name, value in expected.items():
        np.testing.assert_allclose(read(se3, name), value, rtol=1e-9, atol=1e-12, err_msg=name)


def test_hover_trim_gives_weight_and_no_torque():
    at = np.array([0.5, -1.0, 2.0])
    for yaw in (0.0, 1.0, -2.5):
        se3 = controller(None, position=at, position_reference=at, yaw=yaw,
                         quaternion=quaternion(0.0, 0.0, yaw))
        assert read(se3, "thrust") == pytest.approx(robot.MASS * robot.STANDARD_GRAVITY)
        np.testing.assert_allclose(read(se3, "torque"), 0.0, atol=1e-15)
        np.testing.assert_allclose(read(se3, "attitude_error"), 0.0, atol=1e-15)


def test_a_yaw_turn_of_the_whole_state_leaves_errors_and_commands_unchanged():
    base = controller(SIMPLE, **component_inputs(GENERAL))
    turn = 1.3
    turned = {k: (rz(turn) @ v if k not in ("body_rates",) and isinstance(v, np.ndarray) else v)
              for k, v in GENERAL.items()}
    turned["yaw"] = GENERAL["yaw"] + turn
    rotated = controller(SIMPLE, **component_inputs(turned))
    for name in ("thrust", "torque", "attitude_error"):
        np.testing.assert_allclose(read(rotated, name), read(base, name), rtol=1e-9, atol=1e-13)
    np.testing.assert_allclose(read(rotated, "position_error"),
                               rz(turn) @ read(base, "position_error"), atol=1e-13)


@pytest.mark.parametrize("jerk, axis, sign", [((0.0, 0.5, 0.0), 0, -1), ((0.5, 0.0, 0.0), 1, 1)])
def test_reference_jerk_rotates_the_lift_towards_it(jerk, axis, sign):
    # level hover: h_w = j / g; +y jerk needs p < 0 (Z_B towards +Y), +x jerk needs q > 0
    se3 = controller(SIMPLE, jerk_reference=jerk)
    torque = read(se3, "torque")
    assert torque[axis] * sign > 0.0 and torque[1 - axis] == pytest.approx(0.0, abs=1e-15)
    assert abs(torque[axis]) == pytest.approx(1e-4 * 5.0 * 0.5 / G)  # J k_w |w_des|


def test_measured_yaw_rate_of_a_pure_yaw_turn():
    # the yaw rate psi' of the desired rates' row r = psi' (Z_W . Z_B), from w = R^T Z_W psi'
    r = rz(0.4) @ rx(0.2) @ ry(-0.1)
    yaw_rate = 1.5
    w = r.T @ np.array([0.0, 0.0, yaw_rate])
    assert zxy_yaw_rate(r[2], w) == pytest.approx(yaw_rate)


def test_outputs_are_finite_and_saturated_in_extreme_cases():
    cases = [dict(position=(100.0, -100.0, -100.0)),
             dict(acceleration_reference=(0.0, 0.0, -robot.STANDARD_GRAVITY)),  # free fall
             dict(acceleration_reference=(0.0, 0.0, -30.0), jerk_reference=(5.0, 5.0, 5.0)),
             dict(quaternion=quaternion(math.pi / 2, 0.0, 0.0) * 3.0,  # on its side, unnormalised
                  body_rates=(20.0, -20.0, 5.0), position=(1.0, 0.0, 0.0)),
             dict(quaternion=quaternion(0.0, math.pi, 0.0))]  # upside down
    limit = np.array(robot.MAX_TORQUE)
    for inputs in cases:
        se3 = controller(None, **inputs)
        thrust, torque = read(se3, "thrust"), read(se3, "torque")
        assert math.isfinite(thrust) and 0.0 <= thrust <= robot.FULL_LIFT, inputs
        assert np.all(np.isfinite(torque)) and np.all(np.abs(torque) <= limit), inputs
        assert np.all(np.isfinite(read(se3, "attitude_error"))), inputs


def test_commands_feed_through_from_the_state_and_the_reference():
    feedthrough = Se3Controller().feedthrough()
    assert set(feedthrough["torque"]) == {v.name for v in Se3Controller.variables
                                          if v.causality == "input"}
    assert "jerk_reference" not in feedthrough["thrust"]
    assert set(feedthrough["position_error"]) == {"position", "position_reference", *GATES}


def test_integral_extension_is_bounded_and_reset_when_disarmed():
    se3 = Se3Controller("se3", {"integral_gain": [0.1, 0.1, 0.1], "max_integral_force": 0.01})
    se3.setup(0.0)
    se3.position = (0.0, 0.0, -0.1)  # 10 cm low, for long
    se3.quaternion = (1.0, 0.0, 0.0, 0.0)
    se3.initialize()
    first = float(se3.thrust)
    for k in range(500):
        se3.do_step(k * 0.01, 0.01)
    assert float(se3.thrust) == pytest.approx(first + 0.01, abs=1e-9)  # bounded integral force
    se3.armed = 0.0
    se3.do_step(5.0, 0.01)
    se3.armed = 1.0
    se3.do_step(5.01, 0.0)
    assert float(se3.thrust) == pytest.approx(first, abs=1e-9)  # forgotten while disarmed
    exact = Se3Controller("exact")
    exact.setup(0.0)
    assert not np.any(exact._law.state)  # the exact law keeps no memory


def test_attitude_integral_extension_adds_its_torque_and_is_bounded():
    params = {"attitude_integral_gain": [40.0, 40.0], "max_integral_torque": [1e-4, 1e-4]}
    se3 = Se3Controller("se3", params)
    se3.setup(0.0)
    se3.quaternion = quaternion(0.01, 0.0, 0.0)  # rolled 0.01 rad, held
    se3.initialize()
    first = read(se3, "torque")
    for k in range(10):
        se3.do_step(k * 0.01, 0.01)
    inertia = robot.INERTIA_DIAGONAL[0]
    e_r = read(se3, "attitude_error")[0]
    # -J k_I,R int e_R dt after 10 samples of 0.01 s (the sample reads the integral before it)
    assert read(se3, "torque")[0] - first[0] == pytest.approx(-inertia * 40.0 * e_r * 0.09,
                                                              rel=1e-6)
    for k in range(3000):
        se3.do_step(k * 0.01, 0.01)
    assert read(se3, "torque")[0] - first[0] == pytest.approx(-1e-4, rel=1e-9)  # bounded


PUSH = 0.02  # N, a steady vertical push on the body


def test_force_observer_takes_out_a_steady_external_force():
    # the observer finds the push, and the thrust settles at m g - d with the velocity back at 0
    thrust, speed = _pushed_hover(Se3Controller("se3", {"observer_bandwidth": [0.0, 0.0, 2.5]}))
    assert thrust == pytest.approx(robot.MASS * robot.STANDARD_GRAVITY - PUSH, abs=1e-5)
    assert abs(speed) < 1e-5


def test_without_the_observer_the_push_is_met_by_the_velocity_feedback_alone():
    # nothing observed: the thrust balances the push only once the body climbs at d / K_v,z
    # (no position fed), where the observer brought the velocity back to 0
    thrust, speed = _pushed_hover(Se3Controller("off"))
    assert thrust == pytest.approx(robot.MASS * robot.STANDARD_GRAVITY - PUSH, abs=1e-5)
    assert speed == pytest.approx(PUSH / robot.SE3_VELOCITY_GAIN[2], rel=1e-6)


def _pushed_hover(se3: Se3Controller, h: float = 0.01) -> tuple[float, float]:
    """(thrust, vertical speed) after 10 s of a body pushed up by PUSH, flown by the law's own
    thrust through the modules' lag."""
    se3.setup(0.0)
    se3.initialize()
    lift, speed, tau = float(se3.thrust), 0.0, robot.CONTROL_ACTUATOR_LAG
    weight = robot.MASS * robot.STANDARD_GRAVITY
    for k in range(1000):
        se3.velocity = (0.0, 0.0, speed)
        se3.do_step(k * h, h)
        lift += (1.0 - math.exp(-h / tau)) * (float(se3.thrust) - lift)
        speed += h * (lift - weight + PUSH) / robot.MASS
    return float(se3.thrust), speed
