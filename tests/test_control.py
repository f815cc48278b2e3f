"""The PID helper, the attitude and position controllers, the gain design and closed loops."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.control.attitude import AttitudeController, body_rate_setpoint
from components.models.frames import matrix_rows, rotation, zxy_yaw_rate
from components.models.pid import Pid
from components.control.position import PositionController
from components.control.sampled import GATES
from components.control.se3 import Se3Controller

H = 1.0 / robot.CONTROL_RATE
MG = robot.MASS * robot.STANDARD_GRAVITY
# Pinned figures of the controllers and of the gain design, beside the bounds: deterministic
# laws, loops on a fixed frequency grid and closed loops on a fixed-step body, so rel 1e-6
# allows rounding-level changes only.
PIN = 1e-6


# ----- helpers -----------------------------------------------------------------------------------
def euler_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Rx(roll) Ry(pitch), built from the elementary rotations."""
    c, s = math.cos, math.sin
    rz = np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]])
    ry = np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
    return rz @ rx @ ry


def euler_quaternion(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of Rz(yaw) Rx(roll) Ry(pitch), as a product of half angles."""
    def mul(a, b):
        w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
        return np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    qz = np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    qx = np.array([math.cos(roll / 2), math.sin(roll / 2), 0, 0])
    qy = np.array([math.cos(pitch / 2), 0, math.sin(pitch / 2), 0])
    return mul(mul(qz, qx), qy)


def ready(component, **inputs):
    """A set-up component with the given inputs, initialised."""
    component.setup(0.0)
    for name, value in inputs.items():
        component.inputs[component.index(name)] = value
    component.initialize()
    return component


def out(component, name: str):
    """An output's value (a copy for a vector)."""
    value = component.outputs[component.index(name)]
    return value.copy() if isinstance(value, np.ndarray) else float(value)


# ----- PID ---------------------------------------------------------------------------------------
def test_pid_clamps_the_integral_while_saturated_and_recovers_at_once():
    pid = Pid(kp=1.0, ki=10.0, kd=0.0, filter_time=0.0, lower=-1.0, upper=1.0)
    for _ in range(500):  # a large error for 5 s: saturated at +1 all along
        assert pid.update(5.0, np.array([0.0]), H)[0] == 1.0
    assert pid.integral[0] <= 1.0
    assert pid.integral[0] == 0.0  # pinned: P alone saturates, so the integral never starts
    # the error reverses: a wound-up integrator would stay saturated for seconds
    recovered = pid.update(-0.5, np.array([0.0]), H)[0]
    assert recovered < 1.0
    assert recovered == pytest.approx(-0.55, rel=PIN)  # pinned: k_p e + k_i e h, at once


def test_pid_integral_never_leaves_the_output_range():
    pid = Pid(kp=0.0, ki=100.0, kd=0.0, filter_time=0.0, lower=-2.0, upper=3.0)
    for _ in range(1000):
        pid.update(1.0, np.array([0.0]), H)
    assert pid.integral[0] == pytest.approx(3.0)


def test_pid_derivative_acts_on_the_filtered_measurement_only():
    pid = Pid(kp=0.0, ki=0.0, kd=1.0, filter_time=0.05, lower=-10.0, upper=10.0)
    pid.update(0.0, np.array([0.0]), H)
    assert pid.update(1.0, np.array([0.0]), H)[0] == 0.0  # a setpoint step: no kick
    slope, measurement = 2.0, 0.0
    for _ in range(200):  # a ramp of the measurement: D -> -kd * slope through the filter
        measurement += slope * H
        command = pid.update(1.0, np.array([measurement]), H)[0]
    assert command == pytest.approx(-slope, rel=1e-6)


def test_pid_zero_step_evaluates_without_advancing():
    pid = Pid(kp=2.0, ki=5.0, kd=1.0, filter_time=0.01, lower=-10.0, upper=10.0)
    first = pid.update(1.0, np.array([0.2]), 0.0)
    assert first[0] == pytest.approx(1.6) and pid.integral[0] == 0.0
    assert pid.update(1.0, np.array([0.2]), 0.0)[0] == pytest.approx(1.6)


def test_pid_works_on_several_axes_with_own_gains_and_limits():
    pid = Pid(kp=(1.0, 2.0), ki=0.0, kd=0.0, filter_time=0.0, lower=(-1.0, -5.0),
              upper=(1.0, 5.0))
    command = pid.update(np.array([3.0, 3.0]), np.zeros(2), H)
    np.testing.assert_allclose(command, [1.0, 5.0])


# ----- attitude controller -----------------------------------------------------------------------
def attitude(**inputs) -> AttitudeController:
    return ready(AttitudeController(), **inputs)


@pytest.mark.parametrize("axis, setpoint", [(0, "roll_setpoint"), (1, "pitch_setpoint")])
def test_positive_angle_error_gives_positive_torque_about_its_axis(axis, setpoint):
    controller = attitude(**{setpoint: 0.1})
    controller.do_step(0.0, H)
    torque = out(controller, "torque")
    assert torque[axis] > 0.0 and torque[1 - axis] == pytest.approx(0.0, abs=1e-12)
    # the controller's figure, N m for 0.1 rad (Ixx and Iyy differ)
    assert torque[axis] == pytest.approx((0.0012812799877614503, 0.0012923270669903328)[axis],
                                         rel=PIN)


def test_rate_is_damped_and_torque_scales_with_the_inertia():
    light = ready(AttitudeController(params={"model_inertia": (4e-5, 4e-5)}),
                  body_rates=(0.5, -0.5, 0.0))
    heavy = attitude(body_rates=(0.5, -0.5, 0.0))
    for controller in (light, heavy):
        controller.do_step(0.0, H)
    assert out(heavy, "torque")[0] < 0.0 < out(heavy, "torque")[1]
    assert out(heavy, "torque") == pytest.approx(  # the controller's figure, N m
        [-0.0009609599908210874, 0.0009692453002427494], rel=PIN)
    ratio = out(heavy, "torque") / out(light, "torque")
    np.testing.assert_allclose(ratio, np.array(robot.ROLL_PITCH_INERTIA) / 4e-5)


def test_attitude_outputs_are_saturated_and_finite():
    controller = attitude(roll_setpoint=3.0, pitch_setpoint=-3.0, thrust_command=5.0,
                          body_rates=(-50.0, 50.0, 20.0), roll=1.5707, pitch=0.3)
    for k in range(20):
        controller.do_step(k * H, H)
        torque = out(controller, "torque")
        assert np.all(np.isfinite(torque))
        assert np.all(np.abs(torque) <= np.array(robot.MAX_TORQUE) + 1e-15)
    assert out(controller, "thrust") == pytest.approx(robot.FULL_LIFT)
    controller.inputs[controller.index("thrust_command")] = -1.0
    controller.do_step(1.0, H)
    assert out(controller, "thrust") == 0.0


def test_body_rate_setpoint_follows_zxy_kinematics_under_yaw_drift():
    roll, pitch, yaw = 0.2, -0.3, 0.4
    euler_rates = np.array([0.5, -0.4, 1.5])  # the last is the (drifting) yaw rate
    dt = 1e-7
    after = euler_matrix(*(np.array([roll, pitch, yaw]) + dt * euler_rates))
    r = euler_matrix(roll, pitch, yaw)
    skew = r.T @ (after - r) / dt
    body_rates = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    assert zxy_yaw_rate(r[2], body_rates) == pytest.approx(euler_rates[2], rel=1e-5)
    np.testing.assert_allclose(body_rate_setpoint(euler_rates[:2], roll, pitch, body_rates),
                               body_rates[:2], rtol=1e-5)


def test_rotation_matrix_of_a_zxy_quaternion():
    np.testing.assert_allclose(np.array(rotation(euler_quaternion(0.3, -0.2, 2.0))),
                               euler_matrix(0.3, -0.2, 2.0), atol=1e-12)


# ----- position controller -----------------------------------------------------------------------
def position(**inputs) -> PositionController:
    return ready(PositionController(), **inputs)


def tilt(controller) -> tuple[float, float]:
    return out(controller, "roll_setpoint"), out(controller, "pitch_setpoint")


def test_position_hover_trim_is_level_at_weight():
    controller = position(position_setpoint=(1.0, 2.0, 3.0), position=(1.0, 2.0, 3.0), yaw=0.7)
    controller.do_step(0.0, H)
    assert tilt(controller) == (pytest.approx(0.0, abs=1e-15), pytest.approx(0.0, abs=1e-15))
    assert out(controller, "thrust_command") == pytest.approx(MG)


@pytest.mark.parametrize("yaw, roll_sign, pitch_sign", [(0.0, 0, 1), (math.pi / 2, 1, 0),
                                                        (math.pi, 0, -1),
                                                        (-math.pi / 2, -1, 0)])
def test_world_x_error_is_rotated_by_the_measured_yaw(yaw, roll_sign, pitch_sign):
    controller = position(position_setpoint=(0.5, 0.0, 0.0), yaw=yaw)
    controller.do_step(0.0, H)
    roll, pitch = tilt(controller)
    # tilting Z_B towards +X_W: pitch at yaw 0; roll at yaw 90 deg (X_C = +Y_W, Y_C = -X_W)
    for angle, sign in ((roll, roll_sign), (pitch, pitch_sign)):
        assert (angle == pytest.approx(0.0, abs=1e-12)) if sign == 0 else angle * sign > 0.01
    lift_direction = euler_matrix(roll, pitch, yaw)[:, 2]
    assert lift_direction[0] > 0.01 and lift_direction[1] == pytest.approx(0.0, abs=1e-12)
    # the controller's figure: 0.084 rad of tilt for 0.5 m of error
    assert abs(roll + pitch) == pytest.approx(0.08419401702763307, rel=PIN)


def test_tilt_is_saturated_in_every_direction_and_lift_holds_altitude():
    controller = position(position_setpoint=(50.0, 50.0, 0.0), velocity=(-5.0, -1.0, 0.0),
                          yaw=0.3)
    controller.do_step(0.0, H)
    roll, pitch = tilt(controller)
    tilt_of_lift = math.acos(euler_matrix(roll, pitch, 0.3)[2, 2])
    assert tilt_of_lift == pytest.approx(robot.MAX_TILT)
    # tilt compensation: the vertical part of the lift carries the weight
    vertical = out(controller, "thrust_command") * math.cos(roll) * math.cos(pitch)
    assert vertical == pytest.approx(MG)


def test_position_outputs_finite_and_saturated_far_from_the_setpoint():
    controller = position(position_setpoint=(-1e3, 1e3, 1e3), velocity=(30.0, -30.0, -30.0))
    for k in range(300):
        controller.do_step(k * H, H)
        roll, pitch = tilt(controller)
        thrust = out(controller, "thrust_command")
        assert all(map(math.isfinite, (roll, pitch, thrust)))
        assert abs(roll) <= robot.MAX_TILT and abs(pitch) <= robot.MAX_TILT
        assert 0.0 <= thrust <= robot.FULL_LIFT


def test_climb_rate_mode_holds_then_climbs():
    controller = position(position=(0.0, 0.0, 1.0), climb_rate_mode=1.0,
                          position_setpoint=(0.0, 0.0, 5.0))  # z setpoint ignored in this mode
    controller.do_step(0.0, H)
    assert out(controller, "thrust_command") == pytest.approx(MG)  # holds where it is
    controller.inputs[controller.index("climb_rate_setpoint")] = 0.5
    controller.do_step(H, H)
    assert out(controller, "thrust_command") > MG
    assert out(controller, "thrust_command") == pytest.approx(0.44231671, rel=PIN)  # N
    for k in range(2, 1000):  # the robot does not move: the target stays on its leash
        controller.do_step(k * H, H)
    assert controller._altitude - 1.0 <= robot.MAX_CLIMB_RATE / robot.VERTICAL_POSITION_KP + 0.01
    assert controller._altitude - 1.0 == pytest.approx(0.755, rel=PIN)  # m: the leash, pinned


# ----- the gain design (robot card "control") on its own design model ----------------------------
W = np.logspace(-2, 3, 20000)
S = 1j * W
LAG = np.exp(-S * robot.CONTROL_LOOP_DELAY) / (robot.CONTROL_ACTUATOR_LAG * S + 1.0)
DRAG_POLE = robot.DRAG_COEFFICIENT / robot.MASS


# the design's figures on the grid W: phase margin (deg), gain margin (dB) of each open loop
DESIGN_MARGINS = {"rate": (52.4178045420753, 15.149111897841067),
                  "angle": (59.41224211593105, 9.6026770112578),
                  "velocity": (110.02191472123876, 14.350521392028096),
                  "position": (65.63686674967617, 24.40756431180057),
                  "vertical velocity": (91.4818421341443, 28.604766567875608),
                  "altitude": (70.03771874569779, 25.171839529421817),
                  "se3 attitude": (46.503449471295454, 18.409949111247666),
                  "se3 x": (75.31345270039084, 14.11377951827669),
                  "se3 z": (82.97595272681941, 28.405126794203998)}
# rad/s: rate, angle, velocity, position, vertical velocity, altitude
DESIGN_CROSSOVERS = (19.472175302018748, 8.363655190622476, 1.407205156529764,
                     0.5414853102791926, 3.6486155641941522, 1.1378966140814952)


def margins(loop: np.ndarray) -> tuple[float, float]:
    """Phase margin (deg) at the last crossover and gain margin (dB) of an open loop."""
    magnitude, phase = np.abs(loop), np.degrees(np.unwrap(np.angle(loop)))
    crossover = np.nonzero(np.diff(np.sign(magnitude - 1.0)))[0][-1]
    below = np.nonzero(np.diff(np.sign(phase + 180.0)))[0]
    gain_margin = -20.0 * np.log10(magnitude[below[0]]) if below.size else np.inf
    return 180.0 + phase[crossover], gain_margin


def closed(loop: np.ndarray) -> np.ndarray:
    return loop / (1.0 + loop)


def cascade_loops() -> dict[str, np.ndarray]:
    """Open loops of the remote-control cascade, each with the inner loops closed."""
    pi = robot.ATTITUDE_RATE_KP + robot.ATTITUDE_RATE_KI / S
    derivative = robot.ATTITUDE_RATE_KD * S / (robot.CONTROL_DERIVATIVE_FILTER * S + 1.0)
    rate_plant = LAG / S
    rate = (pi + derivative) * rate_plant
    rate_closed = pi * rate_plant / (1.0 + rate)  # D on the measurement
    angle = robot.ATTITUDE_ANGLE_KP * rate_closed / S
    velocity = ((robot.POSITION_VELOCITY_KP + robot.POSITION_VELOCITY_KI / S)
                * closed(angle) / (S + DRAG_POLE))
    vertical = ((robot.VERTICAL_VELOCITY_KP + robot.VERTICAL_VELOCITY_KI / S)
                * LAG / (S + DRAG_POLE))
    return {"rate": rate, "angle": angle, "velocity": velocity,
            "position": robot.POSITION_KP * closed(velocity) / S, "vertical velocity": vertical,
            "altitude": robot.VERTICAL_POSITION_KP * closed(vertical) / S}


def se3_loops(drag_share: float = 1.0) -> dict[str, np.ndarray]:
    """Open loops of the SE(3) law per axis (attitude PD, position PD), a share of the drag."""
    k_r, k_w = robot.SE3_ATTITUDE_GAIN[0], robot.SE3_RATE_GAIN[0]
    attitude_loop = (k_r + k_w * S) * LAG / S ** 2
    # the D acts on w only (w_des comes from the jerk), so R follows R_des with no zero
    attitude_closed = k_r * LAG / (S ** 2 + (k_w * S + k_r) * LAG)
    loops = {"se3 attitude": attitude_loop}
    for axis, inner in (("x", attitude_closed), ("z", LAG)):
        k_p = robot.SE3_POSITION_GAIN[0 if axis == "x" else 2] / robot.MASS
        k_v = robot.SE3_VELOCITY_GAIN[0 if axis == "x" else 2] / robot.MASS
        loops[f"se3 {axis}"] = (k_p + k_v * S) * inner / (S * (S + drag_share * DRAG_POLE))
    return loops


@pytest.mark.parametrize("name, loop", {**cascade_loops(), **se3_loops()}.items())
def test_every_loop_keeps_its_margins_on_the_design_model(name, loop):
    phase_margin, gain_margin = margins(loop)
    assert phase_margin >= 45.0, name
    assert gain_margin >= 8.0, name
    assert (phase_margin, gain_margin) == pytest.approx(DESIGN_MARGINS[name], rel=PIN), name


def test_se3_position_keeps_its_margins_with_half_the_drag_and_is_stable_without():
    phase_margin, gain_margin = margins(se3_loops(drag_share=0.5)["se3 x"])
    assert phase_margin >= 45.0 and gain_margin >= 10.0
    assert (phase_margin, gain_margin) == pytest.approx((48.64965273556038, 12.04001455683455),
                                                        rel=PIN)  # the design's figures
    phase_margin, gain_margin = margins(se3_loops(drag_share=0.0)["se3 x"])
    assert phase_margin > 15.0 and gain_margin > 6.0
    assert (phase_margin, gain_margin) == pytest.approx((23.555028694863694, 9.227135494756508),
                                                        rel=PIN)


def test_loops_are_separated_from_the_inside_out():
    crossovers = [W[np.nonzero(np.diff(np.sign(np.abs(loop) - 1.0)))[0][-1]]
                  for loop in cascade_loops().values()]
    rate, angle, velocity, position_, vertical, altitude = crossovers
    assert rate > 2.0 * angle > 4.0 * velocity > 8.0 * position_
    assert vertical > 2.0 * altitude
    assert crossovers == pytest.approx(DESIGN_CROSSOVERS, rel=PIN)  # the design's figures


# ----- closed loops on a rigid body with the design lag ------------------------------------------
class Body:
    """Rigid body with linear drag; lift and torques through the first-order actuator lag."""

    def __init__(self, yaw_rate: float, dt: float = 2e-3) -> None:
        self.p, self.v, self.q = np.zeros(3), np.zeros(3), np.array([1.0, 0, 0, 0])
        self.w = np.array([0.0, 0.0, yaw_rate])
        self.lift, self.torque, self.dt = MG, np.zeros(2), dt
        self.inertia = np.array(robot.INERTIA).reshape(3, 3)
        self.blend = 1.0 - math.exp(-dt / robot.CONTROL_ACTUATOR_LAG)

    def step(self, lift: float, torque: np.ndarray) -> None:
        self.lift += (lift - self.lift) * self.blend
        self.torque += (torque - self.torque) * self.blend
        r = np.array(matrix_rows(self.q))
        force = self.lift * r[:, 2] - MG * np.array([0, 0, 1.0]) - robot.DRAG_COEFFICIENT * self.v
        moment = np.array([*self.torque, 0.0]) - np.cross(self.w, self.inertia @ self.w)
        self.v += self.dt * force / robot.MASS
        self.p += self.dt * self.v
        self.w += self.dt * np.linalg.solve(self.inertia, moment)
        w, v = self.q[0], self.q[1:]
        rate = np.concatenate([[-v @ self.w], w * self.w + np.cross(v, self.w)])  # q' = q (x) w/2
        self.q = self.q + 0.5 * self.dt * rate
        self.q /= np.linalg.norm(self.q)

    def euler(self) -> tuple[float, float, float]:
        r = np.array(matrix_rows(self.q))
        return (math.asin(r[2, 1]), math.atan2(-r[2, 0], r[2, 2]), math.atan2(-r[0, 1], r[1, 1]))


def fly(body: Body, command, seconds: float) -> list[np.ndarray]:
    """Run the controller every H on the body; the positions at each sample."""
    track = []
    substeps = round(H / body.dt)
    for k in range(round(seconds / H)):
        lift, torque = command(k * H, body)
        for _ in range(substeps):
            body.step(lift, torque)
        track.append(body.p.copy())
    return track


def test_cascade_holds_a_position_while_the_yaw_drifts():
    pos, att = ready(PositionController()), ready(AttitudeController())
    target = np.array([0.4, -0.3, 0.2])

    def command(t: float, body: Body):
        roll, pitch, yaw = body.euler()
        for name, value in (("position_setpoint", target), ("position", body.p),
                            ("velocity", body.v), ("yaw", yaw)):
            pos.inputs[pos.index(name)] = value
        pos.do_step(t, H)
        for name, value in (("roll_setpoint", out(pos, "roll_setpoint")),
                            ("pitch_setpoint", out(pos, "pitch_setpoint")),
                            ("thrust_command", out(pos, "thrust_command")), ("roll", roll),
                            ("pitch", pitch), ("body_rates", body.w)):
            att.inputs[att.index(name)] = value
        att.do_step(t, H)
        return out(att, "thrust"), out(att, "torque")

    track = fly(Body(yaw_rate=1.0), command, 14.0)
    assert np.linalg.norm(track[-1] - target) < 0.02
    overshoot = max(np.max(np.array(track)[:, 0]) - target[0], 0.0)
    assert overshoot < 0.1 * target[0]
    # the closed loop's figures, m: the miss after 14 s and the overshoot in x
    assert np.linalg.norm(track[-1] - target) == pytest.approx(0.00099620839636, rel=PIN)
    assert overshoot == pytest.approx(0.025142609997333754, rel=PIN)


CIRCLE_RADIUS, CIRCLE_RATE = 0.5, 0.8  # m, rad/s: 0.4 m/s


def circle(t: float) -> list[np.ndarray]:
    """Position, velocity, acceleration, jerk of a horizontal circle through the origin."""
    c, s = math.cos(CIRCLE_RATE * t), math.sin(CIRCLE_RATE * t)
    return [CIRCLE_RADIUS * CIRCLE_RATE ** n * np.array(v) for n, v in
            enumerate(([c - 1, s, 0], [-s, c, 0], [-c, -s, 0], [s, -c, 0]))]


def se3_circle_errors(drag_feedforward: float) -> list[float]:
    """Tracking errors of the SE(3) law on the circle, the yaw drifting at 1 rad/s."""
    se3 = ready(Se3Controller(params={"drag_feedforward": drag_feedforward}))

    def command(t: float, body: Body):
        values = zip(("position_reference", "velocity_reference", "acceleration_reference",
                      "jerk_reference", "position", "velocity", "quaternion", "body_rates",
                      "yaw"), [*circle(t), body.p, body.v, body.q, body.w, body.euler()[2]])
        for name, value in values:
            se3.inputs[se3.index(name)] = value
        se3.do_step(t, H)
        return out(se3, "thrust"), out(se3, "torque")

    track = fly(Body(yaw_rate=1.0), command, 12.0)
    return [float(np.linalg.norm(p - circle((k + 1) * H)[0])) for k, p in enumerate(track)]


def test_se3_tracks_a_circle_with_feed_forward_while_the_yaw_drifts():
    error = max(se3_circle_errors(drag_feedforward=robot.DRAG_COEFFICIENT)[-300:])
    assert error < 0.02
    assert error == pytest.approx(0.0073835097782737, rel=PIN)  # the closed loop's figure, m


def test_se3_without_drag_feed_forward_lags_as_designed():
    # m e'' + (K_v + c_D) e' + K_p e = -c_D p_T': the steady error amplitude on the circle
    k_p, k_v, c_d, w = (robot.SE3_POSITION_GAIN[0], robot.SE3_VELOCITY_GAIN[0],
                        robot.DRAG_COEFFICIENT, CIRCLE_RATE)
    predicted = c_d * CIRCLE_RADIUS * w / abs(k_p - robot.MASS * w ** 2 + 1j * w * (k_v + c_d))
    error = max(se3_circle_errors(drag_feedforward=0.0)[-300:])
    assert error == pytest.approx(predicted, rel=0.25)
    assert error == pytest.approx(0.23169222201078313, rel=PIN)  # the closed loop's figure, m


def test_tuned_gains_reach_their_pid_and_keep_the_integral():
    controller = attitude(roll_setpoint=0.2)
    for k in range(5):
        controller.do_step(k * H, H)
    integral = controller.pids["rate"].integral.copy()
    controller.set_parameter("rate_kp", (1.0, 2.0))
    np.testing.assert_array_equal(controller.pids["rate"].kp, [1.0, 2.0])
    np.testing.assert_array_equal(controller.pids["rate"].integral, integral)
    position_hold = position()
    position_hold.set_parameter("velocity_ki", (0.0, 0.0, 0.5))
    np.testing.assert_array_equal(position_hold.pids["velocity"].ki, [0.0, 0.0, 0.5])


@pytest.mark.parametrize("gate", GATES)  # armed, and estimate_ready (the estimator aligning)
def test_disarmed_controller_commands_nothing_and_forgets_its_integrals(gate):
    attitude = AttitudeController("attitude")
    attitude.setup(0.0)
    attitude.initialize()
    attitude.roll_setpoint, attitude.thrust_command = 0.2, 0.3
    for k in range(20):
        attitude.do_step(k * 0.01, 0.01)
    assert attitude.thrust == pytest.approx(0.3) and attitude.torque[0] > 0.0
    assert attitude.torque[0] == pytest.approx(0.004241478580175835, rel=PIN)  # N m
    assert np.any(attitude.pids["rate"].integral != 0.0)
    setattr(attitude, gate, 0.0)
    attitude.do_step(0.2, 0.01)
    assert attitude.outputs.tolist() == [0.0, 0.0, 0.0]
    assert np.all(attitude.pids["rate"].integral == 0.0)
    assert gate in attitude.feedthrough()["torque"]
