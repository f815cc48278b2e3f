"""Trajectory sources for trajectory mode (docs/robot.md section 4): the planned reference p_T(t).

``Reference`` replays a minimum-snap plan (``components.planning``): the plan, a plan file or the
same keys inline, is solved once in setup(); each step then samples the trajectory at the end of
the step. Before ``start_time`` it holds the first waypoint, after the end the last one, at rest.
The plan is checked before a run (``check_parameters``): a missing, bad or infeasible plan
(against the robot card's limits, after re-timing when it says ``retime: true``) is refused at
its place. ``plan`` and ``plan_text`` are alternatives: the one given last counts, so
``--set reference.plan=FILE`` flies FILE instead of a scenario's inline plan.
For the replay each segment's polynomials and their derivatives are folded in setup into one
matrix on the powers of the segment time s = (t - t_i) / T_i, so a sample is one product:
d^r p / dt^r = sum_k c_k k! / (k - r)! s^(k - r) / T_i^r. The replay is one compiled law
(``replay_law``), which the master may fuse with the other laws of its macro step.

``clearance`` measures the flown path against the plan's own obstacles: the signed distance from
the ``position`` input (wire the true position) to the nearest box, negative inside one (minus
the depth); FAR_CLEARANCE when the plan has none (outputs stay finite). It is sampled at the
reference's own rate. A scenario's clearance metric reads it, so a scenario that flies another
plan measures against its own boxes. It depends on ``position`` alone and the reference on
``go`` alone, so wiring the flown position back adds no algebraic loop.
"""
from __future__ import annotations

import functools
import math
from typing import Any, Mapping

import casadi as ca
import numpy as np

from components import ranges
from components.base import Component, Input, Output, Parameter
from components.codegen import ComponentStep
from components.documents.errors import Location
from components.law import Law
from components.layout import Layout, pack, size, split
from components.planning.obstacles import signed_box_distance
from components.planning.spec import PlanSpec, flyable, parse_plan_text, read_plan
from components.planning.trajectory import COEFFICIENTS, Trajectory

FAR_CLEARANCE = 1.0e6  # m, the clearance reported without obstacles (or farther from them)
DERIVATIVES = ("position_reference", "velocity_reference", "acceleration_reference",
               "jerk_reference")


class Reference(Component):
    """Replays a planned minimum-snap trajectory: reference position to jerk, and done; measures
    the flown position's clearance to the plan's obstacles."""

    plan = Parameter("", "", "plan file (YAML: waypoints, durations, obstacles, clearance, ...)",
                     is_path=True)
    plan_text = Parameter("", "", "the plan inline as YAML or JSON text (instead of a plan "
                          "file; the one given last counts)", alternative_to=("plan",),
                          valid=ranges.any_text("a plan, checked before the run"))
    start_time = Parameter(0.0, "s", "the trajectory starts this long after 'go' first holds",
                           valid=ranges.DURATION)

    go = Input(1.0, "1", "at or above 0.5 the trajectory's clock runs (unwired: from t0); a "
               "mission's flight profile starts it once the robot is up")
    position = Input((0.0, 0.0, 0.0), "m", "the flown position in W, measured by clearance "
                     "(unwired: the origin's)")

    position_reference = Output((0.0, 0.0, 0.0), "m", "p_T, reference position in W",
                                depends_on=("go",))
    velocity_reference = Output((0.0, 0.0, 0.0), "m/s", "p_T', reference velocity in W",
                                depends_on=("go",))
    acceleration_reference = Output((0.0, 0.0, 0.0), "m/s2", "p_T'', reference acceleration",
                                    depends_on=("go",))
    jerk_reference = Output((0.0, 0.0, 0.0), "m/s3", "p_T''', reference jerk in W",
                            depends_on=("go",))
    done = Output(0.0, "1", "1 once the trajectory has ended, else 0", depends_on=("go",))
    clearance = Output(FAR_CLEARANCE, "m", "signed distance from position to the nearest of "
                       "the plan's obstacles (negative inside; 1e6 without obstacles)",
                       depends_on=("position",))

    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse a missing, doubled, bad or infeasible plan before the run."""
        flyable(*plan_of(parameters, where))

    def setup(self, t0: float) -> None:
        """Read and solve the plan (a bad plan raises with file, line and key), fold it into the
        replay law's constants."""
        spec, place = plan_of(self.parameters_view, self.parameter_places())
        self.trajectory, self.stretch = flyable(spec, place)
        self._obstacles = spec.obstacles
        self._clock = np.zeros(2)  # started (1 once go held), begin (the time it first held)
        self._time = np.array([t0, 0.0])  # the step's start and size, set for each step
        segments, boxes = self.trajectory.segment_count, len(self._obstacles)
        self._constants = pack(replay_constants(segments, boxes), {
            "start_time": self.start_time, "duration": self.trajectory.duration,
            "starts": self.trajectory.breaks[:-1], "durations": self.trajectory.durations,
            "matrices": derivative_matrices(self.trajectory, len(DERIVATIVES)).ravel(order="F"),
            "boxes": [corner for box in self._obstacles for corner in (box.low, box.high)]})
        self._step = ComponentStep(replay_law(segments, boxes),
                                   self._clock, self._time, self._constants)

    def initialize(self) -> None:
        """Reference at t0 (a step of size 0 from t0)."""
        self._step(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """Reference at t + h."""
        self._time[:] = t, h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The replay law over h is the whole step; the master writes each step's start t."""
        self._time[1] = h
        return Law(self._step, time=self._time)


@functools.lru_cache(maxsize=None)
def replay_law(segments: int, boxes: int) -> ca.Function:
    """The replay of a plan of ``segments`` polynomial segments among ``boxes`` obstacles:
    (clock, inputs, (t, h), constants) -> (clock, outputs), sampled at t + h.

    clock = (started, begin): the path's clock starts at ``begin``, the first sample with
    go >= 0.5. The segment of the
    elapsed time e = t + h - begin - start_time is the last that starts at or before it (the first
    before the path); s = (e - t_i) / T_i clipped to [0, 1]; the derivatives are the segment's
    matrix times [1, s, .., s^7], zero beyond position outside [0, duration]. The clearance is
    the least signed distance to a box (FAR_CLEARANCE at most).
    """
    clock, go, position = ca.SX.sym("clock", 2), ca.SX.sym("go"), ca.SX.sym("position", 3)
    time = ca.SX.sym("time", 2)
    orders = len(DERIVATIVES)
    layout = replay_constants(segments, boxes)
    constants = ca.SX.sym("c", size(layout))
    c = split(constants, layout)
    start_time, duration, starts, durations = (c[name] for name in ("start_time", "duration",
                                                                     "starts", "durations"))
    matrices = ca.reshape(c["matrices"], segments, orders * 3 * COEFFICIENTS)
    t = time[0] + time[1]
    starting = ca.logic_and(clock[0] < 0.5, go >= 0.5)
    started = ca.if_else(starting, 1.0, clock[0])
    begin = ca.if_else(starting, t, clock[1])
    elapsed = ca.if_else(started > 0.5, t - begin - start_time, -1.0)
    values = _segment_values(matrices, starts, durations, segments - 1, elapsed, orders)
    for segment in range(segments - 2, -1, -1):
        values = ca.if_else(elapsed < starts[segment + 1],
                            _segment_values(matrices, starts, durations, segment, elapsed,
                                            orders), values)
    on_path = ca.logic_and(elapsed >= 0.0, elapsed <= duration)
    moving = ca.vertcat(values[:3], ca.if_else(on_path, values[3:], ca.DM.zeros(3 * orders - 3)))
    done = ca.if_else(elapsed >= duration, 1.0, 0.0)
    clearance = FAR_CLEARANCE
    for box in range(boxes):
        corners = c["boxes"][6 * box:6 * box + 6]
        clearance = ca.fmin(clearance, signed_box_distance(position, corners[:3], corners[3:]))
    outputs = ca.vertcat(moving, done, clearance)
    return ca.Function("replay_law", [clock, ca.vertcat(go, position), time, constants],
                       [ca.vertcat(started, begin), outputs])


def replay_constants(segments: int, boxes: int) -> Layout:
    """The replay law's constants: the start time and the path's duration, each segment's start
    and duration, the segments' derivative matrices (column-major) and each box's corners."""
    return (("start_time", 1), ("duration", 1), ("starts", segments), ("durations", segments),
            ("matrices", segments * len(DERIVATIVES) * 3 * COEFFICIENTS), ("boxes", 6 * boxes))


def _segment_values(matrices: ca.SX, starts: ca.SX, durations: ca.SX, segment: int,
                    elapsed: ca.SX, orders: int) -> ca.SX:
    """The derivatives 0..orders-1 of the three axes on ``segment`` at ``elapsed``."""
    s = ca.fmin(ca.fmax((elapsed - starts[segment]) / durations[segment], 0.0), 1.0)
    powers = ca.vertcat(*(s ** k for k in range(COEFFICIENTS)))
    matrix = ca.reshape(matrices[segment, :], orders * 3, COEFFICIENTS)
    return matrix @ powers


def plan_of(parameters: Mapping[str, Any], where: Mapping[str, Location]
            ) -> tuple[PlanSpec, Location]:
    """The plan that Reference parameters give and where it was written; ScenarioError at the
    plan's place when it is missing, given twice or bad."""
    plan, text = parameters["plan"], parameters["plan_text"]
    if bool(plan) == bool(text.strip()):
        raise where["plan"].error("expected the plan either as a file (plan) or inline "
                                  "(plan_text)" + (", not both" if plan else ""))
    if plan:
        return read_plan(plan), Location(plan, 0, "")
    return parse_plan_text(text, where["plan_text"]), where["plan_text"]


def derivative_matrices(trajectory: Trajectory, orders: int) -> np.ndarray:
    """Per segment, the (orders x 3, 8) matrix from [1, s, .., s^7] to the derivatives 0..orders-1
    of the three axes (rows: order-major, then x, y, z)."""
    segments, axes, count = trajectory.coefficients.shape
    matrices = np.zeros((segments, orders * axes, count))
    for segment, (coefficients, duration) in enumerate(zip(trajectory.coefficients,
                                                           trajectory.durations)):
        for order in range(orders):
            for power in range(count - order):
                k = power + order
                factor = math.factorial(k) / math.factorial(power) / duration ** order
                matrices[segment, order * axes:(order + 1) * axes, power] = (
                    coefficients[:, k] * factor)
    return matrices
