"""Trajectory mode: geometric SE(3) controller with no yaw control (docs/robot.md section 4).

After Lee, Leok and McClamroch (CDC 2010) and Mellinger and Kumar (ICRA 2011), exactly as
docs/robot.md states it. The flat output is the position p; the measured yaw psi_s is an input, not
a command. R = [X_B Y_B Z_B] is the measured attitude (body to world)::

    e_p = p - p_T ,  e_v = p' - p_T'                                    (tracking errors)
    F_des = -K_p e_p - K_v e_v + m g Z_W + m p_T''                      (desired force)
    u1 = F_des . Z_B                                                    (thrust)
    Z_B,des = F_des / |F_des| ,  X_C = [cos psi_s, sin psi_s, 0]        (desired thrust axis)
    Y_B,des = (Z_B,des x X_C) / |Z_B,des x X_C| ,  X_B,des = Y_B,des x Z_B,des
    e_R = 1/2 (R_des^T R - R^T R_des)^vee                               (attitude error)
    h_w = m / u1 (j - (Z_B . j) Z_B)                                    (jerk -> rates)
    w_des = [-h_w . Y_B , h_w . X_B , psi' (Z_W . Z_B)] ,  e_w = w - w_des
    [u2, u3, M_Z] = -K_R e_R - K_w e_w , third row dropped              (torques)

Where docs/robot.md leaves room:
- K_R = J k_R and K_w = J k_w with J = diag(inertia): the card gives per-unit-inertia gains.
- X_B, Y_B, Z_B in h_w are the measured body axes, as in u1, so w_des is in B like w.
- psi' is measured, from the body rates through the Z-X-Y kinematics (``zxy_yaw_rate``); it only
  enters the dropped yaw row and the diagnostic, since there is no yaw reference.
- u1 in m / u1 is floored at thrust_floor, so a reference through free fall keeps w_des
  finite; Z_B,des falls back to Z_W when |F_des| is below the same floor.
- u1 is saturated to [0, max_thrust] and u2, u3 to +-max_torque (the mixer saturates again).
- Lee's w x J w and J (w^ R^T R_des w_des - R^T R_des w_des') terms are not in docs/robot.md's law
  and are left out; no yaw command exists, so X_C comes from the measured yaw.

Two extensions, off by default (the law above is then exact). ``integral_gain`` K_i adds
-K_i int e_p dt to F_des, each axis's integral force bounded by ``max_integral_force``
(clamping anti-windup; reset while disarmed): without it, any mismatch between the commanded
and the produced lift leaves a steady altitude offset of mismatch / K_p. ``drag_feedforward`` c_ff
adds c_ff p_T' to F_des, the force the linear drag of the airframe takes at the reference velocity,
and its rate of change to the jerk term, j -> j + c_ff p_T'' / m in h_w. Without it the path
lags by about c_D |p_T'| / K_p, since the law has no integrator; with c_ff = c_D
(robot.DRAG_COEFFICIENT) the lag is gone up to the drag's calibration error.

Two more, off by default, which track.yaml switches on (docs/robot.md section 10.1 measures
why). ``attitude_integral_gain`` k_I,R adds -J k_I,R int e_R dt to [u2, u3] (bounded to
``max_integral_torque``, reset while disarmed): a gyro bias b left in the estimate otherwise
holds the attitude off by k_w b / k_R, fixed in B, which the position integral in W sees turning
at the yaw drift's rate. ``observer_bandwidth`` w_o (per axis of W) subtracts an observed
external force d^ from F_des, d^' = w_o (m p'' - F_model - d^) with F_model = l Z_B - m g Z_W -
c_ff p', l the thrust through the modules' first-order lag (``lift_lag``) and m p'' the
change of the measured velocity over a sample; d^ is bounded to ``max_integral_force``. It takes
out the gusts' drag, a lift the Mixer gets wrong and a tilt the estimator gets wrong, in any
direction, where they are slower than w_o. Both gains are the card's design
(components.card.control_design).

The law is written once in CasADi (``se3_law``) and runs as one compiled C call per sample
(``components.control``) on the component's input and output arrays; its jerk term is
``components.models.flatness``, which the trajectory feasibility check shares.
"""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import INPUT, Input, Output, Parameter, model_of
from components.control.sampled import LawSymbols, SampledController, law_symbols
from components.layout import Layout, pack, port_layout, size
from components.models.flatness import rates_from_jerk
from components.models.frames import rotation, vee, zxy_yaw_rate

Z_W = ca.DM([0.0, 0.0, 1.0])
# Least |Z_B,des x X_C|: only reached with the thrust axis horizontal along X_C (90 deg tilt).
PARALLEL_FLOOR = 1.0e-9

CONSTANTS: Layout = (("mass", 1), ("gravity", 1), ("position_gain", 3), ("velocity_gain", 3),
                     ("attitude_gain", 3), ("rate_gain", 3), ("drag_feedforward", 1),
                     ("thrust_floor", 1), ("max_thrust", 1), ("max_torque", 2),
                     ("integral_gain", 3), ("max_integral_force", 1),
                     ("attitude_integral_gain", 2), ("max_integral_torque", 2),
                     ("observer_bandwidth", 3), ("lift_lag", 1))
STATE: Layout = (("position_integral", 3),  # int e_p dt, m.s
                 ("attitude_integral", 2),  # int e_R dt about X_B, Y_B, rad.s
                 ("force_estimate", 3),  # d^, the observed external force in W, N
                 ("previous_velocity", 3),  # p' of the last sample, m/s
                 ("modelled_lift", 1),  # u1 through the modules' lag, N
                 ("observer_started", 1))  # 1 from the observer's first sample on


def desired_attitude(force: ca.SX, yaw: ca.SX, floor: ca.SX) -> ca.SX:
    """R_des = [X_B,des Y_B,des Z_B,des] from F_des and the measured yaw psi_s."""
    norm = ca.norm_2(force)
    z_des = ca.if_else(norm > floor, force / norm, Z_W)  # Z_B,des = F_des / |F_des|
    x_c = ca.vertcat(ca.cos(yaw), ca.sin(yaw), 0.0)  # X_C = [cos psi_s, sin psi_s, 0]
    y_des = ca.cross(z_des, x_c)
    y_des /= ca.fmax(ca.norm_2(y_des), PARALLEL_FLOOR)  # Y_B,des = Z_B,des x X_C / |..|
    x_des = ca.cross(y_des, z_des)  # X_B,des = Y_B,des x Z_B,des
    return ca.horzcat(x_des, y_des, z_des)


def rotation_error(r_des: ca.SX, r: ca.SX) -> ca.SX:
    """e_R = 1/2 (R_des^T R - R^T R_des)^vee."""
    return 0.5 * vee(r_des.T @ r - r.T @ r_des)


def _desired_rates(r: ca.SX, jerk: ca.SX, thrust: ca.SX, mass: ca.SX, body_rates: ca.SX
                   ) -> ca.SX:
    """w_des in B from the reference jerk (Mellinger 2011) and the measured yaw rate."""
    x_b, y_b, z_b = r[:, 0], r[:, 1], r[:, 2]
    _, p, q = rates_from_jerk(x_b, y_b, z_b, jerk, thrust, mass)  # p = -h_w . Y_B, q = h_w . X_B
    yaw_rate = zxy_yaw_rate(ca.horzsplit(r[2, :]), ca.vertsplit(body_rates))  # psi'
    return ca.vertcat(p, q, yaw_rate * z_b[2])  # r = psi' Z_W.Z_B


@functools.lru_cache(maxsize=1)
def se3_law() -> ca.Function:
    """(state, inputs, h, constants) -> (state, outputs) of one sample, the state laid out as
    ``STATE`` and the constants as ``CONSTANTS`` (the law in the module docstring, line by line)."""
    law = law_symbols(STATE, INPUTS, CONSTANTS)
    u, c, integral = law.inputs, law.constants, law.state["position_integral"]
    mass, drag_ff, floor = c["mass"], c["drag_feedforward"], c["thrust_floor"]
    e_p = u["position"] - u["position_reference"]  # e_p = p - p_T
    e_v = u["velocity"] - u["velocity_reference"]  # e_v = p' - p_T'
    force = (-c["position_gain"] * e_p - c["velocity_gain"] * e_v + mass * c["gravity"] * Z_W
             + mass * u["acceleration_reference"])  # F_des
    force += drag_ff * u["velocity_reference"]  # extension: drag feed-forward (0: none)
    force += -c["integral_gain"] * integral  # extension: integral action (0: none)
    force += -law.state["force_estimate"]  # extension: force observer (0: none)
    integral_next = _bounded_integral(integral, e_p, law.h, c["integral_gain"],
                                      c["max_integral_force"])
    jerk = u["jerk_reference"] + drag_ff / mass * u["acceleration_reference"]
    q = u["quaternion"]
    r = rotation(q / ca.norm_2(q))
    u1 = ca.dot(force, r[:, 2])  # u1 = F_des . Z_B
    e_r = rotation_error(desired_attitude(force, u["yaw"], floor), r)
    w = u["body_rates"]
    e_w = w - _desired_rates(r, jerk, ca.fmax(u1, floor), mass, w)  # e_w = w - w_des
    moment = -c["attitude_gain"] * e_r - c["rate_gain"] * e_w  # [u2, u3, M_Z] = -K_R e_R - K_w e_w
    torque, attitude_next = _attitude_integral(moment[:2], e_r[:2], law.state["attitude_integral"],
                                               law.h, c)  # extension: attitude integral (0: none)
    limit = c["max_torque"]
    outputs = ca.vertcat(ca.fmin(ca.fmax(u1, 0.0), c["max_thrust"]),
                         ca.fmin(ca.fmax(torque, -limit), limit), e_p, e_r)
    observer_next = _force_observer(law, r[:, 2], outputs[0])
    return ca.Function("se3_law", law.arguments,
                       [ca.vertcat(integral_next, attitude_next, observer_next), outputs])


def _bounded_integral(integral: ca.SX, error: ca.SX, h: ca.SX, gain: ca.SX, limit: ca.SX
                      ) -> ca.SX:
    """int error dt one sample on, its term gain x int kept within +-limit (clamping
    anti-windup); 0 while the gain is 0, so the term off keeps no memory."""
    bound = limit / ca.fmax(gain, 1e-12)
    return ca.if_else(gain > 0, ca.fmin(ca.fmax(integral + h * error, -bound), bound), 0)


def _attitude_integral(torque: ca.SX, e_r: ca.SX, integral: ca.SX, h: ca.SX,
                       c: dict[str, ca.SX]) -> tuple[ca.SX, ca.SX]:
    """[u2, u3] - K_I,R int e_R dt and the integral's next value (the attitude extension)."""
    gain = c["attitude_integral_gain"]
    return (torque - gain * integral,
            _bounded_integral(integral, e_r, h, gain, c["max_integral_torque"]))


def _force_observer(law: LawSymbols, z_b: ca.SX, thrust: ca.SX) -> ca.SX:
    """The force observer's next state: d^, the velocity, the modelled lift, started (the
    extension).

    d^' = w_o (m p'' - F_model - d^) with F_model = l Z_B - m g Z_W - c_ff p' and the lift l
    the thrust through the modules' first-order lag; m p'' h is the change of the measured
    velocity over the sample. d^ is bounded to +-max_integral_force. Its first sample (armed
    at rest or mid-flight) only takes the velocity and the thrust as the lift; all is 0 while
    the bandwidth is 0 (no memory while the term is off).
    """
    u, c, state, h = law.inputs, law.constants, law.state, law.h
    mass, bandwidth, lift = c["mass"], c["observer_bandwidth"], state["modelled_lift"]
    model = (lift * z_b - mass * c["gravity"] * Z_W
             - c["drag_feedforward"] * u["velocity"])  # F_model
    estimate = state["force_estimate"]
    measured = mass * (u["velocity"] - state["previous_velocity"])  # m p'' h
    bound = c["max_integral_force"]
    estimate_next = ca.fmin(ca.fmax(estimate + bandwidth * (measured - h * (model + estimate)),
                                    -bound), bound)
    lift_next = lift + (1.0 - ca.exp(-h / c["lift_lag"])) * (thrust - lift)  # exact over h
    started = state["observer_started"] > 0.5
    next_state = ca.vertcat(ca.if_else(started, estimate_next, 0), u["velocity"],
                            ca.if_else(started, lift_next, thrust), 1.0)
    return ca.if_else(ca.sum1(bandwidth) > 0, next_state, 0)


class Se3Controller(SampledController):
    """Geometric SE(3) tracking of a position path, yaw left free (docs/robot.md section 4)."""

    law = staticmethod(se3_law)
    state_layout = STATE

    model_mass = Parameter(robot.MASS, description=model_of("mass"))
    model_gravity = Parameter(robot.STANDARD_GRAVITY, description=model_of("gravity"))
    model_inertia = Parameter(robot.INERTIA_DIAGONAL,
                              description=model_of("inertia", "J: I_xx, I_yy, I_zz"))
    position_gain = Parameter(robot.SE3_POSITION_GAIN)
    velocity_gain = Parameter(robot.SE3_VELOCITY_GAIN)
    attitude_gain = Parameter(robot.SE3_ATTITUDE_GAIN)
    rate_gain = Parameter(robot.SE3_RATE_GAIN)
    drag_feedforward = Parameter(0.0, "N.s/m",
                                 "c_ff: adds c_ff p_T' to F_des (0: docs/robot.md's exact law)",
                                 valid=ranges.at_least(0.0, "a model of the drag, which opposes "
                                                            "the motion"))
    integral_gain = Parameter((0.0, 0.0, 0.0), "N/(m.s)",
                              "K_i: adds -K_i int e_p dt to F_des (0: the exact law; the card's "
                              "design value is SE3_INTEGRAL_GAIN)", valid=ranges.FLIGHT_GAIN)
    max_integral_force = Parameter(robot.SE3_MAX_INTEGRAL_FORCE)
    attitude_integral_gain = Parameter((0.0, 0.0), "1/s3",
                                       "k_I,R about X_B, Y_B: adds -J k_I,R int e_R dt to [u2, u3] "
                                       "(0: the exact law; the card's design value is "
                                       "SE3_ATTITUDE_INTEGRAL_GAIN)", valid=ranges.FLIGHT_GAIN)
    max_integral_torque = Parameter(robot.SE3_MAX_INTEGRAL_TORQUE)
    observer_bandwidth = Parameter((0.0, 0.0, 0.0), "rad/s",
                                   "w_o per axis of W: subtracts the observed external force d^ "
                                   "from F_des (0: the exact law; the card's design value is "
                                   "SE3_OBSERVER_BANDWIDTH)", valid=ranges.FLIGHT_GAIN)
    lift_lag = Parameter(robot.CONTROL_ACTUATOR_LAG,
                         description="tau of the lift's first-order lag in the force "
                                     "observer's model (the modules' spin-up at hover)",
                         valid=ranges.above(0.0, "a lag's time constant; the sample divides "
                                                 "by it"))
    thrust_floor = Parameter(robot.SE3_THRUST_FLOOR)
    max_thrust = Parameter(robot.FULL_LIFT, description="limit of u1")
    max_torque = Parameter(robot.MAX_TORQUE)

    position_reference = Input((0.0, 0.0, 0.0), "m", "p_T, reference position in W")
    velocity_reference = Input((0.0, 0.0, 0.0), "m/s", "p_T', reference velocity in W")
    acceleration_reference = Input((0.0, 0.0, 0.0), "m/s2", "p_T'', reference acceleration")
    jerk_reference = Input((0.0, 0.0, 0.0), "m/s3", "j, reference jerk in W")
    position = Input((0.0, 0.0, 0.0), "m", "measured position in W")
    velocity = Input((0.0, 0.0, 0.0), "m/s", "measured velocity in W")
    quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "measured attitude B to W (w, x, y, z)")
    body_rates = Input((0.0, 0.0, 0.0), "rad/s", "measured angular velocity w in B")
    yaw = Input(0.0, "rad", "measured yaw psi_s (Z-X-Y), used for X_C")

    thrust = Output(0.0, "N", "u1 = F_des . Z_B")
    torque = Output((0.0, 0.0), "N.m", "u2 about X_B, u3 about Y_B")
    position_error = Output((0.0, 0.0, 0.0), "m", "e_p = p - p_T")
    attitude_error = Output((0.0, 0.0, 0.0), "rad", "e_R")

    def setup(self, t0: float) -> None:
        """Gains (K_R = J k_R, K_w = J k_w) and the compiled law."""
        inertia = np.array(self.model_inertia)
        constants = pack(CONSTANTS, {
            "mass": self.model_mass, "gravity": self.model_gravity,
            "position_gain": self.position_gain,
            "velocity_gain": self.velocity_gain,
            "attitude_gain": inertia * np.array(self.attitude_gain),  # K_R = J k_R
            "rate_gain": inertia * np.array(self.rate_gain),  # K_w = J k_w
            "drag_feedforward": self.drag_feedforward, "thrust_floor": self.thrust_floor,
            "max_thrust": self.max_thrust, "max_torque": self.max_torque,
            "integral_gain": self.integral_gain, "max_integral_force": self.max_integral_force,
            "attitude_integral_gain": inertia[:2] * np.array(self.attitude_integral_gain),
            "max_integral_torque": self.max_integral_torque,
            "observer_bandwidth": self.observer_bandwidth, "lift_lag": self.lift_lag})
        self.pids = {}
        self.use_law(self.law(), np.zeros(size(STATE)), constants)


INPUTS = port_layout(Se3Controller, INPUT)  # the flat input array, as declared
