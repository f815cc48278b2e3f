"""The flight profile of a mission: take-off climb, the planned path, landing descent
(docs/robot.md 7.5: crawl, take off, fly, land, "with no change of structure or posture").

Between the planned reference (``Reference``) and the trajectory controller (``Se3Controller``),
it shapes what the controller follows in each mode of the mode supervisor (``mode`` input: 0
idle, 1 crawl, 2 takeoff, 3 fly, 4 land, 5 righting):

    on the ground (idle, crawl, righting)   p_T = the measured position, at rest
    takeoff and fly, climbing               p_T(t) = p_0 + s (p_plan(0) - p_0),  s = (t - t_0) / T
                                            T = (z_plan(0) - z_0) / climb_rate, from the spot p_0
                                            where the take-off began; p_T' = (p_plan(0) - p_0) / T
    fly, once up                            p_T = the planned path, started (``go`` = 1) when the
                                            climb reaches the plan's first point
    land                                    (x, y) the plan's last point, z_T falls at
                                            descent_rate to the landing floor

The mode is read as the supervisor holds it (its state at the end of its last step; no
direct feedthrough is declared on it, which would tie the supervisor, this profile and the
flight stack into one loop): a switch reaches the reference one communication step later.

The climb ends exactly on the plan's first point, so the hand-over to the path has no step in
position; the path starts at rest, so none in velocity either. Landing starts above the
plan's end (the path ends at rest there) and descends below the ground plane, so the law
presses the feet down until the supervisor sees the touch-down and cuts the drive. Velocity
steps at the ramps' ends (a climb or descent rate, at most 0.5 m/s) are left to the
controller, as a pilot's climb-rate command is.

Each step is one compiled law (``profile_law``), which the master fuses with the laws around
it.
"""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from components.base import Component, Input, Output, Parameter, StateOutput
from components.card import robot
from components.codegen import ComponentStep
from components.law import Law
from components.layout import Layout, port_layout, size, split

IDLE, CRAWL, TAKEOFF, FLY, LAND, RIGHTING = range(6)  # the mode supervisor's numbering
_ZERO3 = (0.0, 0.0, 0.0)


class FlightProfile(Component):
    """A mission's flight profile: take-off climb, the planned path, the landing descent."""

    climb_rate = Parameter(robot.TAKEOFF_CLIMB_RATE)
    descent_rate = Parameter(robot.LANDING_DESCENT_RATE)
    landing_floor = Parameter(robot.LANDING_FLOOR)

    mode = Input(0.0, "1", "the mode supervisor's mode (0 idle .. 5 righting)")
    position = Input(_ZERO3, "m", "measured position in W")
    planned_position = Input(_ZERO3, "m", "the planned path's p_T (its first point until go)")
    planned_velocity = Input(_ZERO3, "m/s", "the planned path's p_T'")
    planned_acceleration = Input(_ZERO3, "m/s2", "the planned path's p_T''")
    planned_jerk = Input(_ZERO3, "m/s3", "the planned path's p_T'''")

    position_reference = Output(_ZERO3, "m", "p_T for the trajectory controller",
                                depends_on=("position", "planned_position"))
    velocity_reference = Output(_ZERO3, "m/s", "p_T'",
                                depends_on=("planned_position", "planned_velocity"))
    acceleration_reference = Output(_ZERO3, "m/s2", "p_T''",
                                    depends_on=("planned_acceleration",))
    jerk_reference = Output(_ZERO3, "m/s3", "p_T'''", depends_on=("planned_jerk",))
    go = StateOutput(0.0, "1", "1 once the climb has reached the planned path: starts it")
    stage = StateOutput(0.0, "1", "0 on the ground, 1 climbing, 2 on the path, 3 descending")

    def setup(self, t0: float) -> None:
        """The profile's state (none of the stages started) and the law."""
        self._state = np.zeros(size(STATE))
        self._time = np.array([t0, 0.0])  # the step's start and size, set for each step
        self._constants = np.array([self.climb_rate, self.descent_rate, self.landing_floor])
        self._step = ComponentStep(profile_law(), self._state, self._time, self._constants)

    def initialize(self) -> None:
        """The reference at t0 (on the ground: where the robot is)."""
        self._step(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """The reference at t + h for the mode held over the step."""
        self._time[:] = t, h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The profile's law over h is the whole step; the master writes each step's start t."""
        self._time[1] = h
        return Law(self._step, time=self._time)


STATE: Layout = (("climbing", 1), ("start", 3), ("target", 3), ("climb_start", 1),
                 ("duration", 1), ("descending", 1), ("descent_z", 1), ("on_path", 1))


@functools.lru_cache(maxsize=1)
def profile_law() -> ca.Function:
    """(state, inputs, (t, h), (climb_rate, descent_rate, landing_floor)) -> (state, outputs)
    at t + h, the module docstring's profile for the mode (rounded as Python rounds: takeoff
    and fly for 1.5 <= mode < 3.5, land for 3.5 <= mode <= 4.5).

    Flying: on the path, the plan; else the climb, begun at the first sample (from the
    measured position to the plan's first point, over (z_plan - z_0) / climb_rate), whose end
    starts the path. Landing: the descent from the plan's end height (at the first sample),
    descent_rate h a step down to the landing floor. Resting: the measured position, and every
    stage forgotten."""
    state, inputs = ca.SX.sym("state", size(STATE)), ca.SX.sym("inputs", size(_INPUTS))
    time, constants = ca.SX.sym("time", 2), ca.SX.sym("constants", 3)
    climb_rate, descent_rate, floor = ca.vertsplit(constants)
    x, u = split(state, STATE), split(inputs, _INPUTS)
    t, h, mode = time[0] + time[1], time[1], u["mode"]
    planned = ca.vertcat(u["planned_position"], u["planned_velocity"],
                         u["planned_acceleration"], u["planned_jerk"])
    # round(mode) in (TAKEOFF, FLY) and == LAND, rounded as Python rounds (half to even, so
    # 1.5 is TAKEOFF and both 3.5 and 4.5 are LAND)
    flying = ca.logic_and(mode >= TAKEOFF - 0.5, mode < FLY + 0.5)
    landing = ca.logic_and(mode >= LAND - 0.5, mode <= LAND + 0.5)
    climbing, flown = _flying(x, u, t, climb_rate, planned)
    descending, descended = _landing(x, u, h, descent_rate, floor)
    resting = ca.vertcat(ca.DM.zeros(size(STATE)), u["position"], ca.DM.zeros(9), 0.0)
    stepped = ca.if_else(flying, ca.vertcat(climbing, flown),
                         ca.if_else(landing, ca.vertcat(descending, descended), resting))
    next_state, reference, stage = (stepped[:size(STATE)], stepped[size(STATE):-1],
                                    stepped[-1])
    return ca.Function("profile_law", [state, inputs, time, constants],
                       [next_state, ca.vertcat(reference, next_state[-1], stage)])


def _flying(x: dict, u: dict, t: ca.SX, climb_rate: ca.SX, planned: ca.SX
            ) -> tuple[ca.SX, ca.SX]:
    """The state and (reference, stage) while taking off or flying."""
    begun = x["climbing"] > 0.5
    start = ca.if_else(begun, x["start"], u["position"])
    target = ca.if_else(begun, x["target"], u["planned_position"])
    climb_start = ca.if_else(begun, x["climb_start"], t)
    duration = ca.if_else(begun, x["duration"],
                          ca.fmax(target[2] - start[2], 0.0) / climb_rate)
    timed = ca.if_else(duration == 0.0, 1.0, duration)
    fraction = ca.if_else(duration == 0.0, 1.0, ca.fmin((t - climb_start) / timed, 1.0))
    on_path = x["on_path"] > 0.5
    arrived = ca.logic_and(ca.logic_not(on_path), fraction >= 1.0)
    rise = target - start
    climb = ca.vertcat(start + fraction * rise, rise / timed, ca.DM.zeros(6))
    reference = ca.if_else(on_path, planned, ca.if_else(
        arrived, ca.vertcat(target, ca.DM.zeros(9)), climb))
    stage = ca.if_else(on_path, 2.0, 1.0)
    climbing = ca.if_else(on_path, x["climbing"], 1.0)
    kept = lambda name, value: ca.if_else(on_path, x[name], value)  # noqa: E731
    next_state = ca.vertcat(climbing, kept("start", start), kept("target", target),
                            kept("climb_start", climb_start), kept("duration", duration),
                            x["descending"], x["descent_z"],
                            ca.if_else(ca.logic_or(on_path, arrived), 1.0, 0.0))
    return next_state, ca.vertcat(reference, stage)


def _landing(x: dict, u: dict, h: ca.SX, descent_rate: ca.SX, floor: ca.SX
             ) -> tuple[ca.SX, ca.SX]:
    """The state and (reference, stage) while landing."""
    end = u["planned_position"]
    height = ca.if_else(x["descending"] > 0.5, x["descent_z"], end[2])
    height = ca.fmax(height - descent_rate * h, floor)
    falling = ca.if_else(height > floor, -descent_rate, 0.0)
    next_state = ca.vertcat(x["climbing"], x["start"], x["target"], x["climb_start"],
                            x["duration"], 1.0, height, x["on_path"])
    return next_state, ca.vertcat(end[0], end[1], height, 0.0, 0.0, falling, ca.DM.zeros(6),
                                  3.0)


_INPUTS: Layout = port_layout(FlightProfile, "input")
