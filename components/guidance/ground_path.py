"""A path on the ground for ground mode (docs/robot.md section 4): look-ahead target and progress.

Fed with a position, the component keeps the arc length s of the nearest point of the path
(``planning.polyline``: searched within ``search_reach`` of the last s, so it stays on its own
branch where a figure-8 crosses itself) and outputs:

    target = P(a),  a = s + look_ahead  the look-ahead point the ground controller steers to
    crosstrack_error = signed distance to the path, positive to the left of travel
    progress = s - s_0                  arc length covered since the start (m)
    laps = floor(progress / L)          completed laps of a closed path (0 on an open one)
    done = 1 once a reaches the end of an open path (the target stays there)
    lag = a - s                         arc length from the follower to the target (m)

Pacing (``pace`` > 0, m/s): the target no longer leads the follower but moves along the path on
its own, a = s_0 + look_ahead + pace (t - t_0): it starts where the look-ahead point starts and
advances at the pace from the start, a moving carrot. The ground controller's distance loop then
holds the follower a few centimetres behind it (where its drive turns full), so ``lag`` stays
near that stand-off while the follower keeps the pace and grows once it cannot. With ``pace`` = 0
(the default) ``lag`` is the constant look_ahead.

A scenario can use it twice: fed with the measured pose, as the ground controller's path
follower (pure pursuit of the look-ahead point), and fed with the airframe's true position, as
the referee of the tracking metrics. The path is a ``shape``: "figure8" (the Gerono figure-8 of
``size`` = half-length, half-width around ``centre``, ``vertices`` points) or "polyline"
(``waypoints``: YAML text of a list of [x, y], ``closed`` to loop back).
"""
from __future__ import annotations

import math

import numpy as np
import yaml

from components import ranges
from components.card import robot
from components.base import Component, Input, Output, Parameter
from components.models.polyline import Polyline, figure_eight

SHAPES = ("figure8", "polyline")


class GroundPath(Component):
    """Pure-pursuit look-ahead point, cross-track error and progress along a planar path."""

    shape = Parameter("figure8", "", 'the path: "figure8" or "polyline"',
                      valid=ranges.one_of(*SHAPES))
    size = Parameter(robot.FIGURE_EIGHT_SIZE)
    centre = Parameter((0.0, 0.0), "m", "figure8: where it crosses itself (x, y in W)",
                       valid=ranges.COORDINATE)
    vertices = Parameter(400, "1", "figure8: points of the polyline it is drawn with",
                         valid=ranges.at_least(8, "fewer draw no figure-8"))
    waypoints = Parameter("", "m", 'polyline: YAML list of [x, y] in W, e.g. "[[0, 0], [1, 0]]"',
                          valid=ranges.any_text("YAML, read when the path is built"))
    closed = Parameter(False, "", "polyline: loop back from the last waypoint to the first")
    look_ahead = Parameter(robot.GROUND_LOOK_AHEAD)
    search_reach = Parameter(robot.GROUND_PATH_SEARCH_REACH)
    pace = Parameter(0.0, "m/s", "pacing: the target advances along the path at this speed from "
                                 "the start (0: it leads the follower by look_ahead)",
                     valid=ranges.at_least(0.0, "the target moves forward along the path"))

    position = Input((0.0, 0.0, 0.0), "m", "follower position in W (z unused)")

    target = Output((0.0, 0.0), "m", "look-ahead (or paced) point on the path (x, y in W)",
                    depends_on=("position",))
    crosstrack_error = Output(0.0, "m", "signed distance to the path (left of travel +)",
                              depends_on=("position",))
    progress = Output(0.0, "m", "arc length covered since the start", depends_on=("position",))
    laps = Output(0.0, "1", "completed laps of a closed path", depends_on=("position",))
    done = Output(0.0, "1", "1 once the target has reached the end of an open path",
                  depends_on=("position",))
    lag = Output(0.0, "m", "arc length from the follower to the target (look_ahead unless paced)",
                 depends_on=("position",))

    def setup(self, t0: float) -> None:
        """Build the polyline; the start is projected at initialisation."""
        self.path = Polyline(*self._vertices())
        self._x = self.index("position").start  # x, then y
        self._s = self._start = None
        self._t0 = t0

    def initialize(self) -> None:
        """Project the start: near the path's beginning when it is within reach of it (where a
        figure-8 crosses itself, the branch that starts there), else over the whole path."""
        position = self._position()
        self._s, offset = self.path.project(position, 0.0, self.search_reach)
        if abs(offset) > self.search_reach:
            self._s, offset = self.path.project(position, 0.0, self.path.length)
        self._start = self._s
        self._publish(offset, self._t0)

    def do_step(self, t: float, h: float) -> None:
        """Follow the nearest point from the last one and publish the outputs at t + h."""
        self._s, offset = self.path.project(self._position(), self._s, self.search_reach)
        self._publish(offset, t + h)

    def _position(self) -> tuple[float, float]:
        """The follower's (x, y), as floats."""
        return self.inputs.item(self._x), self.inputs.item(self._x + 1)

    def _aim(self, t: float) -> float:
        """a, the target's arc length at time t: the moving carrot when paced, else the
        look-ahead point."""
        if self.pace > 0.0:
            return self._start + self.look_ahead + self.pace * (t - self._t0)
        return self._s + self.look_ahead

    def _publish(self, offset: float, t: float) -> None:
        """Every output (in their declared order) at the current nearest point and time t."""
        aim = self._aim(t)
        progress = self._s - self._start
        laps = math.floor(progress / self.path.length) if self.path.closed else 0.0
        done = float(not self.path.closed and aim >= self.path.length)
        self.outputs[:] = (*self.path.point_at(aim), offset, progress, laps, done,
                           aim - self._s)

    def _vertices(self) -> tuple[np.ndarray, bool]:
        """The path's vertices and whether it is closed, from the parameters."""
        if self.shape == "figure8":
            return figure_eight(*self.size, self.centre, self.vertices), True
        try:
            points = yaml.safe_load(self.waypoints)
            return np.asarray(points, dtype=float).reshape(-1, 2), self.closed
        except (yaml.YAMLError, ValueError, TypeError) as error:
            raise ValueError(f"GroundPath: 'waypoints' must be a YAML list of [x, y] pairs, "
                             f"got {self.waypoints!r}") from error
