"""A path on the ground for ground mode (docs/robot.md section 4): look-ahead target and progress.

Fed with a position, the component keeps the arc length s of the nearest point of the path
(``models.polyline.nearest_point``: searched within ``search_reach`` of the last s, so it stays
on its own branch where a figure-8 crosses itself) and outputs:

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

Each step is one compiled law (``path_law``: the search over the rows within reach, at most the
path's ``window`` of them, then the target), so the master fuses it with the laws around it
(``components.law``); the start is projected in ``initialize``.
"""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np
import yaml

from components import ranges
from components.card import robot
from components.base import Component, Input, Output, Parameter
from components.codegen import ComponentStep
from components.law import Law
from components.layout import Layout, pack, size, slices, split
from components.models.polyline import ROW, Polyline, figure_eight, nearest_point, point_on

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
        """Build the polyline and bind the compiled law (``path_law``); the start is projected
        at initialisation."""
        self.path = self.polyline()
        self._x = self.index("position").start  # x, then y
        self._s = np.zeros(1)  # the arc length of the nearest point
        self._time = np.array([t0, 0.0])  # the step's start and size, set for each step
        layout = path_constants(len(self.path.rows))
        self._start = slices(layout)["start"]
        self._constants = pack(layout, {
            "rows": self.path.rows.ravel(), "period": self.path.period,
            "length": self.path.length, "reach": self.search_reach,
            "look_ahead": self.look_ahead, "pace": self.pace, "start": 0.0, "t0": t0})
        self._step = ComponentStep(
            path_law(len(self.path.rows), self.path.segments, self.path.window(self.search_reach)),
            self._s, self._time, self._constants)

    def initialize(self) -> None:
        """Project the start: near the path's beginning when it is within reach of it (where a
        figure-8 crosses itself, the branch that starts there), else over the whole path; the
        outputs at t0 then follow from there (a step of size 0)."""
        position = self.inputs.item(self._x), self.inputs.item(self._x + 1)
        start, offset = self.path.project(position, 0.0, self.search_reach)
        if abs(offset) > self.search_reach:
            start, _ = self.path.project(position, 0.0, self.path.length)
        self._s[0] = self._constants[self._start] = start
        self._time[1] = 0.0
        self._step(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """Follow the nearest point from the last one and publish the outputs at t + h."""
        self._time[:] = t, h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The path law over h is the whole step; the master writes each step's start t."""
        self._time[1] = h
        return Law(self._step, time=self._time)

    def polyline(self) -> Polyline:
        """The path its parameters give (no setup needed: the plots draw it)."""
        return Polyline(*self._vertices())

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


def path_constants(rows: int) -> Layout:
    """The path law's constants: the polyline's rows (``Polyline.rows``, flat), its lap (0 on an
    open path) and length, the search reach, the look-ahead, the pace, s_0 and t_0."""
    return (("rows", rows * ROW), ("period", 1), ("length", 1), ("reach", 1), ("look_ahead", 1),
            ("pace", 1), ("start", 1), ("t0", 1))


@functools.lru_cache(maxsize=None)
def path_law(rows: int, segments: int, window: int) -> ca.Function:
    """The follower on a polyline of ``segments`` segments laid out in ``rows`` rows, searched
    ``window`` rows at a time: (s, position, (t, h), constants) -> (s, outputs) at t + h, as
    the module docstring writes them (the nearest point: ``polyline.nearest_point``; the
    target: ``polyline.point_on``)."""
    near, position, time = ca.MX.sym("s"), ca.MX.sym("position", 3), ca.MX.sym("time", 2)
    constants = ca.MX.sym("c", size(path_constants(rows)))
    c = split(constants, path_constants(rows))
    s, offset = nearest_point(c["rows"], rows, window, position[0], position[1], near,
                              c["reach"], c["period"])
    aim = ca.if_else(c["pace"] > 0.0,
                     c["start"] + c["look_ahead"] + c["pace"] * (time[0] + time[1] - c["t0"]),
                     s + c["look_ahead"])
    progress = s - c["start"]
    closed = rows > segments
    laps = ca.floor(progress / c["length"]) if closed else ca.MX(0.0)
    done = ca.MX(0.0) if closed else ca.if_else(aim >= c["length"], 1.0, 0.0)
    target = point_on(c["rows"], rows, segments, aim, c["length"])
    return ca.Function("path_law", [near, position, time, constants],
                       [s, ca.vertcat(*target, offset, progress, laps, done, aim - s)])
