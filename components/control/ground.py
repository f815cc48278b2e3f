"""Ground mode: two-layer PID with differential steering (docs/robot.md section 4).

Sampled every h with the inputs held, toward the target (x_T, y_T) from the pose (x, y, psi)::

    d = |(x_T - x, y_T - y)|,  psi_T = atan2(y_T - y, x_T - x)           (distance, bearing)
    e_psi = wrap(psi_T - (psi + psi_f))                                    (heading error)
    o_d = PID_distance(d),  o_psi = PID_heading(e_psi)                     (the two layers)
    f_left = o_d - o_psi,  f_right = o_d + o_psi,  f_back = 0              (differential)

psi_f is the crawling direction in B: the robot crawls along -X_B (the front legs' inclination
beta points their feet backward, toward +X_B), so psi_f = pi. docs/robot.md's "f_left = o_d + o_psi,
f_right = o_d - o_psi (signs as the frame requires)" is written here for this frame: more output
on the right module turns the robot counter-clockwise (docs/robot.md section 5), toward a target on
its left, where e_psi > 0. The back module is off. When a side would exceed the drive limit
``max_frequency`` (half the hover frequency, robot card), both sides come down together, so
the differential (the steering) is kept before the common drive, as the flight mixer keeps the
torques; then both are clipped to [0, max_frequency]. Both PIDs take D on the measurement (of
-d and -e_psi), so a new target gives no derivative kick. Within ``arrival_radius`` of the
target it counts as reached: both sides off, both PIDs reset, ``arrived`` = 1 (closer than
the body's own size the bearing swings with every millimetre and would pivot the robot about
the target).

The target is an input: set it per phase for waypoint following, or wire a ``GroundPath``'s
look-ahead point for path following (pure pursuit). The pose is an input too: motion capture
(measured position and yaw) or the estimator. The frequency commands go to a
``FrequencyDrive`` (the inverse throttle map). The law runs compiled (``components.control``).
"""
from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import INPUT, Input, Output, Parameter
from components.control.sampled import SampledController, law_symbols
from components.models.pid import Pid, gains_layout, sample
from components.layout import Layout, pack, port_layout, size, slices

STATE: Layout = (("distance", Pid.size(1)), ("heading", Pid.size(1)))  # of the two PIDs
CONSTANTS: Layout = (("max_frequency", 1), ("forward_heading", 1), ("arrival_radius", 1))


def differential(drive: ca.SX, turn: ca.SX, limit: ca.SX) -> tuple[ca.SX, ca.SX]:
    """(f_left, f_right) = (o_d - o_psi, o_d + o_psi), lowered together below the limit, in
    [0, limit]."""
    excess = ca.fmax(drive + ca.fabs(turn) - limit, 0.0)
    left, right = drive - turn - excess, drive + turn - excess
    return ca.fmin(ca.fmax(left, 0.0), limit), ca.fmin(ca.fmax(right, 0.0), limit)


@functools.lru_cache(maxsize=1)
def ground_law() -> ca.Function:
    """(PID states, inputs, h, constants, distance gains, heading gains) -> (states, outputs)."""
    law = law_symbols(STATE, INPUTS, CONSTANTS, gains_layout(1), gains_layout(1))
    u, s, c, h = law.inputs, law.state, law.constants, law.h
    distance_gains, heading_gains = law.gains
    dx, dy = u["target"][0] - u["position"][0], u["target"][1] - u["position"][1]
    distance = ca.hypot(dx, dy)
    bearing = ca.atan2(dy, dx)  # psi_T
    travel = u["yaw"] + c["forward_heading"]
    error = ca.atan2(ca.sin(bearing - travel), ca.cos(bearing - travel))  # wrapped to (-pi, pi]
    drive, distance_state = sample(distance_gains, s["distance"], 0.0, -distance, h)  # o_d
    turn, heading_state = sample(heading_gains, s["heading"], 0.0, -error, h)  # o_psi
    left, right = differential(drive, turn, c["max_frequency"])
    arrived = distance < c["arrival_radius"]
    state = ca.if_else(arrived, ca.DM.zeros(law.arguments[0].numel()),
                       ca.vertcat(distance_state, heading_state))  # reached: PIDs reset
    outputs = ca.vertcat(0.0, ca.if_else(arrived, 0.0, left), ca.if_else(arrived, 0.0, right),
                         distance, error, ca.if_else(arrived, 1.0, 0.0))
    return ca.Function("ground_law", law.arguments, [state, outputs])


class GroundController(SampledController):
    """Distance and heading PIDs -> left/right module frequencies (docs/robot.md section 4)."""

    law = staticmethod(ground_law)
    state_layout = STATE

    distance_kp = Parameter(robot.GROUND_DISTANCE_KP, tunable=True)
    distance_ki = Parameter(0.0, "Hz/(m.s)", "distance loop I", tunable=True, valid=ranges.GAIN)
    distance_kd = Parameter(0.0, "Hz.s/m", "distance loop D (on the distance)", tunable=True,
                            valid=ranges.GAIN)
    heading_kp = Parameter(robot.GROUND_HEADING_KP, tunable=True)
    heading_ki = Parameter(robot.GROUND_HEADING_KI, tunable=True)
    heading_kd = Parameter(0.0, "Hz.s/rad", "heading loop D (on the heading error)",
                           tunable=True, valid=ranges.GAIN)
    derivative_filter = Parameter(robot.CONTROL_DERIVATIVE_FILTER)
    max_frequency = Parameter(robot.GROUND_MAX_FREQUENCY)
    forward_heading = Parameter(math.pi, "rad", "psi_f: crawling direction in B from +X_B",
                                valid=ranges.ANGLE)
    arrival_radius = Parameter(robot.GROUND_ARRIVAL_RADIUS)

    target = Input((0.0, 0.0), "m", "target point (x_T, y_T) in W")
    position = Input((0.0, 0.0, 0.0), "m", "measured position in W (z unused)")
    yaw = Input(0.0, "rad", "measured yaw (Z-X-Y)")

    frequency_command = Output((0.0, 0.0, 0.0), "Hz", "back (0), left, right module frequency")
    distance = Output(0.0, "m", "d, distance to the target")
    heading_error = Output(0.0, "rad", "e_psi, bearing of the target minus crawling heading")
    arrived = Output(0.0, "1", "1 while the target is within arrival_radius")

    def setup(self, t0: float) -> None:
        """The two PIDs on one state array and the compiled law."""
        state = np.zeros(size(STATE))
        top = self.max_frequency
        self._distance_pid = Pid(self.distance_kp, self.distance_ki, self.distance_kd,
                                 self.derivative_filter, 0.0, top, state)
        self._heading_pid = Pid(self.heading_kp, self.heading_ki, self.heading_kd,
                                self.derivative_filter, -top, top, state,
                                slices(STATE)["heading"].start)
        self.pids = {"distance": self._distance_pid, "heading": self._heading_pid}
        constants = pack(CONSTANTS, {"max_frequency": top,
                                     "forward_heading": self.forward_heading,
                                     "arrival_radius": self.arrival_radius})
        self.use_law(self.law(), state, constants, self._distance_pid.gains,
                     self._heading_pid.gains)


INPUTS = port_layout(GroundController, INPUT)  # the flat input array, as declared
