"""Position hold (remote-control mode): position PID -> velocity PID -> tilt and lift (docs/robot.md
section 4).

Sampled every h with the inputs held, per world axis (x, y, z)::

    v_sp = PID_position(p_sp - p) + v_ff                 (limited: horizontal speed, climb rate)
    a = PID_velocity(v_sp - v)                            (limited: tilt, vertical acceleration)
    a_C = Rz(-psi) [a_x, a_y]                             (rotated by the measured yaw)
    F = [a_Cx, a_Cy, g + a_z]                             (desired specific lift in C)
    phi_sp = atan2(-F_y, F_z) ,  theta_sp = atan2(F_x, sqrt(F_y^2 + F_z^2))
    u1 = m (g + a_z) / (cos phi_sp cos theta_sp)          (gravity feed-forward, tilt compensation)

The lift direction of R = Rz(psi) Rx(phi) Ry(theta) in the yaw frame C is [sin theta,
-sin phi cos theta, cos phi cos theta] (docs/robot.md section 2), which the two atan2 invert. There
is no yaw control, so the horizontal acceleration is turned into C by the measured yaw, and
the allocation follows the yaw. The horizontal acceleration is limited as a vector to
(g + a_z) tan(max_tilt), so the tilt of Z_B stays within max_tilt in any direction; the tilt
compensation uses the commanded tilt (no attitude input is needed).

Altitude hold by climb rate (piloted VTOL): while ``climb_rate_mode`` >= 0.5 the altitude
target starts at the measured altitude and integrates ``climb_rate_setpoint``, which is also
the vertical velocity feed-forward; the target stays within max_climb_rate / k_p,z of the
measured altitude, so the position loop never asks for more than the climb-rate limit.
``RemoteControl.mode`` (1 altitude hold, 2 position hold) may be wired to ``climb_rate_mode``.

The law runs compiled (``position_law``, ``components.control``): its helpers below take CasADi
symbols (``tilt_setpoints`` floats too).
"""
from __future__ import annotations

import functools
import math
import sys
from typing import Any, Sequence

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import INPUT, Input, Output, Parameter, model_of
from components.control.sampled import SampledController, law_symbols
from components.models.pid import Pid, gains_layout, sample
from components.layout import Layout, pack, port_layout, size, slices, split

CLIMB_MODE_THRESHOLD = 0.5  # climb_rate_mode at or above it: climb-rate altitude hold
STATE: Layout = (("position", Pid.size(3)), ("velocity", Pid.size(3)),  # the two PIDs
                 ("altitude", 1), ("climbing", 1))  # the climb-rate target, 1 while it runs
CONSTANTS: Layout = (("mass", 1), ("gravity", 1), ("tan_tilt", 1), ("max_tilt", 1),
                     ("max_speed", 1), ("max_climb", 1), ("max_thrust", 1))

_POSITION_KP = (robot.POSITION_KP, robot.POSITION_KP, robot.VERTICAL_POSITION_KP)
_VELOCITY_KP = (robot.POSITION_VELOCITY_KP,) * 2 + (robot.VERTICAL_VELOCITY_KP,)
_VELOCITY_KI = (robot.POSITION_VELOCITY_KI,) * 2 + (robot.VERTICAL_VELOCITY_KI,)


def tilt_setpoints(acceleration: Sequence[Any], yaw: Any, gravity: Any) -> tuple[Any, Any]:
    """Z-X-Y roll and pitch whose lift direction is along [a_x, a_y, g + a_z], yaw psi."""
    cos_yaw, sin_yaw = ca.cos(yaw), ca.sin(yaw)
    forward = cos_yaw * acceleration[0] + sin_yaw * acceleration[1]  # a_C = Rz(-psi) a
    left = -sin_yaw * acceleration[0] + cos_yaw * acceleration[1]
    up = gravity + acceleration[2]
    return ca.atan2(-left, up), ca.atan2(forward, ca.hypot(left, up))


def limit_norm(x: ca.SX, y: ca.SX, limit: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The horizontal vector (x, y) scaled down to the limit when longer (direction kept)."""
    norm = ca.sqrt(x * x + y * y)
    scale = ca.if_else(norm > limit, limit / norm, 1.0)
    return x * scale, y * scale


def clip(value: ca.SX, limit: ca.SX) -> ca.SX:
    """value within +-limit."""
    return ca.fmin(ca.fmax(value, -limit), limit)


def climb_target(u: dict, s: dict, kp_z: ca.SX, max_climb: ca.SX, h: ca.SX
                 ) -> tuple[ca.SX, ca.SX]:
    """The altitude target at this sample, and the target after integrating the climb rate
    over h; it starts at the measured altitude and keeps on the leash max_climb / k_p,z."""
    altitude = u["position"][2]
    start = ca.if_else(s["climbing"] > 0.5, s["altitude"], altitude)
    leash = max_climb / ca.fmax(kp_z, sys.float_info.epsilon)
    target = ca.fmin(ca.fmax(start, altitude - leash), altitude + leash)
    return target, target + u["climb_rate_setpoint"] * h


@functools.lru_cache(maxsize=1)
def position_law() -> ca.Function:
    """(state, inputs, h, constants, position gains, velocity gains) -> (state, outputs)."""
    law = law_symbols(STATE, INPUTS, CONSTANTS, gains_layout(3), gains_layout(3))
    u, s, c, h, (position_gains, velocity_gains) = (law.inputs, law.state, law.constants, law.h,
                                                    law.gains)
    climbing = u["climb_rate_mode"] >= CLIMB_MODE_THRESHOLD
    target, altitude = climb_target(u, s, split(position_gains, gains_layout(3))["kp"][2],
                                    c["max_climb"], h)
    p_sp, v_ff = u["position_setpoint"], u["velocity_feedforward"]
    p_sp = ca.vertcat(p_sp[:2], ca.if_else(climbing, target, p_sp[2]))
    v_ff = ca.vertcat(v_ff[:2], ca.if_else(climbing, u["climb_rate_setpoint"], v_ff[2]))
    command, position_state = sample(position_gains, s["position"], p_sp, u["position"], h)
    v_sp = command + v_ff  # v_sp = PID_position(p_sp - p) + v_ff, limited
    v_sp = ca.vertcat(*limit_norm(v_sp[0], v_sp[1], c["max_speed"]), clip(v_sp[2], c["max_climb"]))
    a, velocity_state = sample(velocity_gains, s["velocity"], v_sp, u["velocity"],
                               h)  # a = PID_velocity(v_sp - v), limited
    gravity = c["gravity"]
    a = ca.vertcat(*limit_norm(a[0], a[1], (gravity + a[2]) * c["tan_tilt"]), a[2])
    roll, pitch = (clip(angle, c["max_tilt"]) for angle in tilt_setpoints(
        ca.vertsplit(a), u["yaw"], gravity))  # phi_sp, theta_sp of F in the yaw frame C
    lift = c["mass"] * (gravity + a[2]) / (ca.cos(roll) * ca.cos(pitch))  # u1, tilt compensated
    outputs = ca.vertcat(roll, pitch, ca.fmin(ca.fmax(lift, 0.0), c["max_thrust"]))
    return ca.Function("position_law", law.arguments, [ca.vertcat(
        position_state, velocity_state, ca.if_else(climbing, altitude, s["altitude"]),
        ca.if_else(climbing, 1.0, 0.0)), outputs])


class PositionController(SampledController):
    """Position -> velocity PID -> tilt and lift, yaw-rotated (docs/robot.md section 4)."""

    law = staticmethod(position_law)
    state_layout = STATE

    model_mass = Parameter(robot.MASS, description=model_of("mass"))
    model_gravity = Parameter(robot.STANDARD_GRAVITY, description=model_of("gravity"))
    position_kp = Parameter(_POSITION_KP, description="position loop P (x, y, z)", tunable=True)
    position_ki = Parameter((0.0, 0.0, 0.0), "1/s2", "position loop I", tunable=True,
                            valid=ranges.FLIGHT_GAIN)
    position_kd = Parameter((0.0, 0.0, 0.0), "1", "position loop D (on the position)",
                            tunable=True, valid=ranges.FLIGHT_GAIN)
    velocity_kp = Parameter(_VELOCITY_KP, description="velocity loop P (x, y, z)", tunable=True)
    velocity_ki = Parameter(_VELOCITY_KI, description="velocity loop I", tunable=True)
    velocity_kd = Parameter((0.0, 0.0, 0.0), "1", "velocity loop D (on the velocity)",
                            tunable=True, valid=ranges.FLIGHT_GAIN)
    derivative_filter = Parameter(robot.CONTROL_DERIVATIVE_FILTER)
    max_tilt = Parameter(robot.MAX_TILT)
    max_horizontal_speed = Parameter(robot.MAX_HORIZONTAL_SPEED)
    max_climb_rate = Parameter(robot.MAX_CLIMB_RATE)
    max_vertical_acceleration = Parameter(robot.MAX_VERTICAL_ACCELERATION)
    max_thrust = Parameter(robot.FULL_LIFT, description="limit of the lift command")

    position_setpoint = Input((0.0, 0.0, 0.0), "m", "position setpoint in W")
    velocity_feedforward = Input((0.0, 0.0, 0.0), "m/s", "velocity feed-forward in W")
    climb_rate_setpoint = Input(0.0, "m/s", "climb rate (used while climb_rate_mode >= 0.5)")
    climb_rate_mode = Input(0.0, "1", ">= 0.5: altitude follows climb_rate_setpoint")
    position = Input((0.0, 0.0, 0.0), "m", "measured position in W")
    velocity = Input((0.0, 0.0, 0.0), "m/s", "measured velocity in W")
    yaw = Input(0.0, "rad", "measured yaw (Z-X-Y)")

    roll_setpoint = Output(0.0, "rad", "roll setpoint (Z-X-Y)")
    pitch_setpoint = Output(0.0, "rad", "pitch setpoint (Z-X-Y)")
    thrust_command = Output(0.0, "N", "lift command u1")

    def setup(self, t0: float) -> None:
        """The two PIDs on one state array, the limits and the compiled law."""
        speed = np.array([self.max_horizontal_speed] * 2 + [self.max_climb_rate])
        tilt_accel = self.model_gravity * math.tan(self.max_tilt)
        accel = np.array([tilt_accel] * 2 + [self.max_vertical_acceleration])
        state = np.zeros(size(STATE))
        self._position_pid = Pid(self.position_kp, self.position_ki, self.position_kd,
                                 self.derivative_filter, -speed, speed, state)
        self._velocity_pid = Pid(self.velocity_kp, self.velocity_ki, self.velocity_kd,
                                 self.derivative_filter, -accel, accel, state,
                                 slices(STATE)["velocity"].start)
        self.pids = {"position": self._position_pid, "velocity": self._velocity_pid}
        constants = pack(CONSTANTS, {
            "mass": self.model_mass, "gravity": self.model_gravity,
            "tan_tilt": math.tan(self.max_tilt),
            "max_tilt": self.max_tilt, "max_speed": self.max_horizontal_speed,
            "max_climb": self.max_climb_rate, "max_thrust": self.max_thrust})
        self.use_law(self.law(), state, constants, self._position_pid.gains,
                     self._velocity_pid.gains)

    @property
    def _altitude(self) -> float:
        """The climb-rate altitude target (m)."""
        return float(self._law.state[slices(STATE)["altitude"]][0])


INPUTS = port_layout(PositionController, INPUT)  # the flat input array, as declared
