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
"""
from __future__ import annotations

import bisect
import math
from typing import Any, Mapping

import numpy as np

from components.base import Component, Input, Output, Parameter
from components.documents.errors import Location
from components.planning.spec import flyable, parse_plan_text, read_plan
from components.planning.trajectory import Trajectory

DERIVATIVES = ("position_reference", "velocity_reference", "acceleration_reference",
               "jerk_reference")


class Reference(Component):
    """Replays a planned minimum-snap trajectory: reference position to jerk, and done."""

    plan = Parameter("", "", "plan file (YAML: waypoints, durations, obstacles, clearance, ...)",
                     is_path=True)
    plan_text = Parameter("", "", "the plan inline as YAML or JSON text (instead of a plan "
                          "file; the one given last counts)", alternative_to=("plan",))
    start_time = Parameter(0.0, "s", "the trajectory starts this long after 'go' first holds")

    go = Input(1.0, "1", "at or above 0.5 the trajectory's clock runs (unwired: from t0); a "
               "mission's flight profile starts it once the robot is up")

    position_reference = Output((0.0, 0.0, 0.0), "m", "p_T, reference position in W")
    velocity_reference = Output((0.0, 0.0, 0.0), "m/s", "p_T', reference velocity in W")
    acceleration_reference = Output((0.0, 0.0, 0.0), "m/s2", "p_T'', reference acceleration")
    jerk_reference = Output((0.0, 0.0, 0.0), "m/s3", "p_T''', reference jerk in W")
    done = Output(0.0, "1", "1 once the trajectory has ended, else 0")

    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse a missing, doubled, bad or infeasible plan before the run."""
        flyable_plan(parameters, where)

    def setup(self, t0: float) -> None:
        """Read and solve the plan (a bad plan raises with file, line and key)."""
        self.trajectory, self.stretch = flyable_plan(self.parameters_view,
                                                     self.parameter_places())
        self._t0 = t0
        self._matrices = derivative_matrices(self.trajectory, len(DERIVATIVES))
        self._starts = list(self.trajectory.breaks[:-1])
        self._durations = self.trajectory.durations.tolist()
        self._powers = np.arange(self._matrices.shape[2])
        first = self.index(DERIVATIVES[0])
        self._values = slice(first.start, first.start + 3 * len(DERIVATIVES))
        self._done = self.index("done")
        self._go = self.index("go")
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


def flyable_plan(parameters: Mapping[str, Any], where: Mapping[str, Location]
                 ) -> tuple[Trajectory, float]:
    """The plan of Reference parameters solved and feasible (and the re-timing's stretch);
    ScenarioError at the plan's place when it is missing, given twice, bad or infeasible."""
    plan, text = parameters["plan"], parameters["plan_text"]
    if bool(plan) == bool(text.strip()):
        raise where["plan"].error("expected the plan either as a file (plan) or inline "
                                  "(plan_text)" + (", not both" if plan else ""))
    if plan:
        return flyable(read_plan(plan), Location(plan, 0, ""))
    return flyable(parse_plan_text(text, where["plan_text"]), where["plan_text"])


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
