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
d^r p / dt^r = sum_k c_k k! / (k - r)! s^(k - r) / T_i^r.

``clearance`` measures the flown path against the plan's own obstacles: the signed distance from
the ``position`` input (wire the true position) to the nearest box, negative inside one (minus
the depth); FAR_CLEARANCE when the plan has none (outputs stay finite). It is sampled at the
reference's own rate. A scenario's clearance metric reads it, so a scenario that flies another
plan measures against its own boxes. It depends on ``position`` alone and the reference on
``go`` alone, so wiring the flown position back adds no algebraic loop.
"""
from __future__ import annotations

import bisect
import math
from typing import Any, Mapping

import numpy as np

from components import ranges
from components.base import Component, Input, Output, Parameter
from components.documents.errors import Location
from components.planning.obstacles import clearance_to
from components.planning.spec import PlanSpec, flyable, parse_plan_text, read_plan
from components.planning.trajectory import Trajectory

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
        """Read and solve the plan (a bad plan raises with file, line and key)."""
        spec, place = plan_of(self.parameters_view, self.parameter_places())
        self.trajectory, self.stretch = flyable(spec, place)
        self._obstacles = spec.obstacles
        self._t0 = t0
        self._matrices = derivative_matrices(self.trajectory, len(DERIVATIVES))
        self._starts = list(self.trajectory.breaks[:-1])
        self._durations = self.trajectory.durations.tolist()
        self._powers = np.arange(self._matrices.shape[2])
        first = self.index(DERIVATIVES[0])
        self._values = slice(first.start, first.start + 3 * len(DERIVATIVES))
        self._done = self.index("done")
        self._go = self.index("go")
        self._position, self._clearance = self.index("position"), self.index("clearance")
        self._begin: float | None = None  # when 'go' first held

    def initialize(self) -> None:
        """Reference at t0."""
        self._publish(self._t0)

    def do_step(self, t: float, h: float) -> None:
        """Reference at t + h."""
        self._publish(t + h)

    def _publish(self, t: float) -> None:
        if self._begin is None and self.inputs[self._go] >= 0.5:
            self._begin = t
        begin = math.inf if self._begin is None else self._begin
        elapsed = t - begin - self.start_time
        segment = min(max(bisect.bisect_right(self._starts, elapsed) - 1, 0),
                      len(self._starts) - 1)
        s = min(max((elapsed - self._starts[segment]) / self._durations[segment], 0.0), 1.0)
        values = self._matrices[segment] @ s ** self._powers
        if not 0.0 <= elapsed <= self.trajectory.duration:
            values[3:] = 0.0  # at rest before and after the path
        self.outputs[self._values] = values
        self.outputs[self._done] = 1.0 if elapsed >= self.trajectory.duration else 0.0
        self.outputs[self._clearance] = min(
            clearance_to(self.inputs[self._position], self._obstacles), FAR_CLEARANCE)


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
