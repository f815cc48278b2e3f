"""Remote-control mode attitude controller: roll/pitch angle PID -> body-rate PID (docs/robot.md
section 4).

Per axis (roll about X_B, pitch about Y_B), sampled every h with the inputs held::

    [phi', theta']_des = PID_angle([phi, theta]_sp - [phi, theta])          (angle loop)
    [p, q]_des = W(phi, theta) [phi', theta', psi']                           (Z-X-Y kinematics)
    [p', q']_des = PID_rate([p, q]_des - [p, q])                              (rate loop)
    [u2, u3] = [I_xx p'_des, I_yy q'_des]                                     (torque = I w')
    u1 = clip(thrust_command, 0, max_thrust)

The Z-X-Y body rates are p = cos(theta) phi' - cos(phi) sin(theta) psi', q = theta' +
sin(phi) psi' (docs/robot.md section 2). There is no yaw control, so the yaw rate psi' in that map
is the measured one, psi' = (cos(theta) r - sin(theta) p) / cos(phi): under passive yaw drift the
rate setpoints then follow the turning frame instead of fighting it. The rate loop's output
limit is the torque authority over the inertia, so its anti-windup acts on the real saturation.
Left out: the gyroscopic term w x (I w) (docs/robot.md's cascade has none; with the yaw drift r it
couples p and q by (I_zz - I_yy) q r, which the rate loop rejects as a disturbance).
"""
from __future__ import annotations

import functools
from typing import Any, Sequence

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import INPUT, Input, Output, Parameter, model_of
from components.control.sampled import SampledController, law_symbols
from components.models.frames import zxy_yaw_rate
from components.models.pid import Pid, gains_layout, sample
from components.layout import Layout, pack, port_layout, size, slices, split

STATE: Layout = (("angle", Pid.size(2)), ("rate", Pid.size(2)))  # of the two PIDs
CONSTANTS: Layout = (("inertia", 2), ("max_thrust", 1))


def body_rate_setpoint(euler_rates: Sequence[Any], roll: Any, pitch: Any,
                       body_rates: Sequence[Any]) -> list[Any]:
    """[p, q] for Z-X-Y Euler rates [phi', theta'] with the measured yaw rate psi' (on floats
    and on CasADi symbols alike)."""
    cos_roll, sin_roll = ca.cos(roll), ca.sin(roll)
    cos_pitch, sin_pitch = ca.cos(pitch), ca.sin(pitch)
    bottom_row = (-cos_roll * sin_pitch, sin_roll, cos_roll * cos_pitch)  # of R, Z-X-Y
    yaw_rate = zxy_yaw_rate(bottom_row, body_rates)
    return [cos_pitch * euler_rates[0] - cos_roll * sin_pitch * yaw_rate,
            euler_rates[1] + sin_roll * yaw_rate]


@functools.lru_cache(maxsize=1)
def attitude_law() -> ca.Function:
    """(PID states, inputs, h, constants, angle gains, rate gains) -> (PID states, outputs)."""
    law = law_symbols(STATE, INPUTS, CONSTANTS, gains_layout(2), gains_layout(2))
    u, s, c, h, (angle_gains, rate_gains) = law.inputs, law.state, law.constants, law.h, law.gains
    roll, pitch, rates = u["roll"], u["pitch"], u["body_rates"]
    setpoint = ca.vertcat(u["roll_setpoint"], u["pitch_setpoint"])
    euler_rates, angle_state = sample(angle_gains, s["angle"], setpoint, ca.vertcat(roll, pitch),
                                      h)  # angle loop
    rate_sp = ca.vertcat(*body_rate_setpoint(ca.vertsplit(euler_rates), roll, pitch,
                                             ca.vertsplit(rates)))  # Z-X-Y kinematics
    limit = split(angle_gains, gains_layout(2))  # the angle loop's output range
    rate_sp = ca.fmin(ca.fmax(rate_sp, limit["lower"]), limit["upper"])
    angular_acceleration, rate_state = sample(rate_gains, s["rate"], rate_sp, rates[:2],
                                              h)  # rate loop
    torque = c["inertia"] * angular_acceleration  # [u2, u3] = I w'_des
    thrust = ca.fmin(ca.fmax(u["thrust_command"], 0.0), c["max_thrust"])  # u1
    return ca.Function("attitude_law", law.arguments,
                       [ca.vertcat(angle_state, rate_state), ca.vertcat(thrust, torque)])


class AttitudeController(SampledController):
    """Roll/pitch angle PID -> rate PID, torques per unit inertia (docs/robot.md section 4)."""

    law = staticmethod(attitude_law)
    state_layout = STATE

    model_inertia = Parameter(robot.ROLL_PITCH_INERTIA,
                              description=model_of("inertia", "I_xx, I_yy"))
    angle_kp = Parameter((robot.ATTITUDE_ANGLE_KP,) * 2,
                         description="angle loop P, roll and pitch", tunable=True)
    angle_ki = Parameter((0.0, 0.0), "1/s2", "angle loop I", tunable=True,
                         valid=ranges.FLIGHT_GAIN)
    angle_kd = Parameter((0.0, 0.0), "1", "angle loop D (on the angle)", tunable=True,
                         valid=ranges.FLIGHT_GAIN)
    rate_kp = Parameter((robot.ATTITUDE_RATE_KP,) * 2, description="rate loop P", tunable=True)
    rate_ki = Parameter((robot.ATTITUDE_RATE_KI,) * 2, description="rate loop I", tunable=True)
    rate_kd = Parameter((robot.ATTITUDE_RATE_KD,) * 2, description="rate loop D (on the rate)",
                        tunable=True)
    derivative_filter = Parameter(robot.CONTROL_DERIVATIVE_FILTER)
    max_rate = Parameter(robot.MAX_BODY_RATE)
    max_torque = Parameter(robot.MAX_TORQUE)
    max_thrust = Parameter(robot.FULL_LIFT, description="limit of u1")

    roll_setpoint = Input(0.0, "rad", "roll setpoint (Z-X-Y Euler)")
    pitch_setpoint = Input(0.0, "rad", "pitch setpoint (Z-X-Y Euler)")
    thrust_command = Input(0.0, "N", "total lift command u1")
    roll = Input(0.0, "rad", "measured roll (Z-X-Y Euler)")
    pitch = Input(0.0, "rad", "measured pitch (Z-X-Y Euler)")
    body_rates = Input((0.0, 0.0, 0.0), "rad/s", "measured angular velocity in B")

    thrust = Output(0.0, "N", "u1, total lift")
    torque = Output((0.0, 0.0), "N.m", "u2 about X_B, u3 about Y_B")

    def setup(self, t0: float) -> None:
        """Build the two PIDs on one state array and the compiled law."""
        rate_limit = np.array(self.max_rate)
        accel_limit = np.array(self.max_torque) / np.array(self.model_inertia)
        state = np.zeros(size(STATE))
        self._angle_pid = Pid(self.angle_kp, self.angle_ki, self.angle_kd,
                              self.derivative_filter, -rate_limit, rate_limit, state)
        self._rate_pid = Pid(self.rate_kp, self.rate_ki, self.rate_kd, self.derivative_filter,
                             -accel_limit, accel_limit, state, slices(STATE)["rate"].start)
        self.pids = {"angle": self._angle_pid, "rate": self._rate_pid}
        constants = pack(CONSTANTS, {"inertia": self.model_inertia, "max_thrust": self.max_thrust})
        self.use_law(self.law(), state, constants, self._angle_pid.gains,
                     self._rate_pid.gains)


INPUTS = port_layout(AttitudeController, INPUT)  # the flat input array, as declared
