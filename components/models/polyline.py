"""Planar paths on the ground as polylines with arc length (ground mode, docs/robot.md section 4).

A path is a sequence of vertices in W (x, y), open or closed (a loop). Positions along it are
arc lengths s; on a loop s is unwrapped (s + k L is the same point after k more laps), so a
follower's progress counts laps. ``nearest_point`` finds the nearest point within a reach of arc
length around a guess: on a figure-8, whose branches cross, the nearest point over the whole
path could jump to the other branch; the window keeps the follower on its own branch. It and
``point_on`` are CasADi expressions over the path's table of rows, for a component's compiled
law (``guidance.ground_path``); ``Polyline.project`` and ``point_at`` evaluate the same
expressions on numbers.

The figure-8 is the lemniscate of Gerono stretched to a half-length a and half-width w::

    x = x_0 + a sin(t),   y = y_0 + w sin(2 t),   t in [0, 2 pi)

crossing itself at the centre (t = 0 and pi), heading along (a, 2 w) at t = 0, the first lobe
(x > x_0) counter-clockwise and the second clockwise.
"""
from __future__ import annotations

import functools
import math
from typing import Sequence

import casadi as ca
import numpy as np


ROW = 6  # a segment's row: start x, y, edge x, y, length, arc length at its start


class Polyline:
    """A planar path through ``vertices`` (n x 2), closed back to the first when ``closed``.

    ``rows`` lays its segments out three laps long on a loop (one lap on an open path), a row
    per segment (``ROW``), so that the segments within reach of an arc length are consecutive:
    the table the projection (``nearest_point``) and ``point_on`` read, in a compiled law or
    here through their CasADi Functions (``project``, ``point_at``)."""

    def __init__(self, vertices: Sequence[Sequence[float]], closed: bool) -> None:
        points = np.asarray(vertices, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 2:
            raise ValueError("a path needs at least 2 vertices (x, y)")
        if closed and not np.allclose(points[0], points[-1]):
            points = np.vstack([points, points[:1]])
        edges = np.diff(points, axis=0)
        lengths = np.hypot(edges[:, 0], edges[:, 1])
        keep = lengths > 0.0  # repeated vertices carry no direction
        if not keep.any():
            raise ValueError("a path needs two distinct vertices")
        self.closed = closed
        starts, edges, lengths = points[:-1][keep], edges[keep], lengths[keep]
        self.cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.cumulative[-1])
        self.segments = len(lengths)
        copies = 3 if closed else 1
        laps = np.concatenate([self.cumulative[:-1] + (lap - (copies > 1)) * self.length
                               for lap in range(copies)])
        self.rows = np.column_stack([np.tile(starts, (copies, 1)), np.tile(edges, (copies, 1)),
                                     np.tile(lengths, copies), laps])
        self.period = self.length if closed else 0.0  # the arc length of one lap, on a loop
        self.table = ca.DM(self.rows.ravel())  # the rows as the Functions below read them

    def window(self, reach: float) -> int:
        """The most rows the segments within ``reach`` of any arc length take (on a loop the
        reach is at most half a lap), one more for a window that starts on a row's end."""
        reach = min(reach, self.period / 2.0) if self.closed else reach
        starts = self.rows[:, 5]
        ends = np.append(starts[1:], starts[-1] + self.rows[-1, 4])
        last = np.searchsorted(starts, ends + 2.0 * reach, side="right")
        return int(min(np.max(last - np.arange(len(starts))) + 1, len(starts)))

    def project(self, point: Sequence[float], near: float, reach: float) -> tuple[float, float]:
        """Nearest point to ``point`` whose arc length is within ``reach`` of ``near``
        (``nearest_point``): its arc length and the signed offset of ``point`` from the path."""
        function = _projection(len(self.rows), self.window(reach))
        s, offset = function(self.table, point[0], point[1], near, reach, self.period)
        return float(s), float(offset)

    def point_at(self, s: float) -> tuple[float, float]:
        """The point at arc length s (``point_on``)."""
        x, y = _point(len(self.rows), self.segments)(self.table, s, self.length)
        return float(x), float(y)


def nearest_point(table: ca.MX, rows: int, window: int, x: ca.MX, y: ca.MX, near: ca.MX,
                  reach: ca.MX, period: ca.MX) -> tuple[ca.MX, ca.MX]:
    """The nearest point to (x, y) among the segments' nearest points whose arc length lies
    within ``reach`` of ``near``: its arc length (unwrapped on a loop, next to ``near``) and the
    signed offset of (x, y) from the path (positive to the left of the direction of travel).

    ``table`` is a ``Polyline``'s ``rows`` (flat, row after row), ``period`` its lap (0 on an
    open path, where the reach is not bounded; on a loop it is at most half a lap, so each
    point counts once). The rows searched are those whose segments overlap [near - reach,
    near + reach] on the lap of ``near`` (at least one), ``window`` at most, in order
    (``_segment_search``, one row a turn). The first nearest within reach wins a tie; when none
    lies within reach, the one closest in arc length does.
    """
    looped = period > 0.0
    shift = ca.if_else(looped, period * ca.floor(near / ca.if_else(looped, period, 1.0)), 0.0)
    reach = ca.if_else(looped, ca.fmin(reach, period / 2.0), reach)
    starts = table[ca.Slice(ROW - 1, rows * ROW, ROW)]
    first = ca.fmax(ca.sum1(starts <= near - shift - reach) - 1.0, 0.0)
    stop = ca.fmax(ca.sum1(starts <= near - shift + reach), first + 1.0)
    turns = ca.DM(range(window)).T
    searched = ca.reshape(table[_row_indices(first + turns, rows)], ROW, window)
    start = ca.vertcat(0.0, ca.inf, ca.inf, ca.DM.zeros(2 * len(CANDIDATE)))
    found = _segment_search().mapaccum(window)(start, searched, first + turns < stop, x, y,
                                               near, reach, shift)[:, -1]
    best, closest = found[3:3 + len(CANDIDATE)], found[3 + len(CANDIDATE):]
    start_x, start_y, edge_x, edge_y, along, s = ca.vertsplit(
        ca.if_else(found[0] > 0.5, best, closest))
    miss = ca.hypot(x - (start_x + edge_x * along), y - (start_y + edge_y * along))
    left = edge_x * (y - start_y) - edge_y * (x - start_x) >= 0.0  # on the line: +
    return s, ca.if_else(left, miss, -miss)


CANDIDATE = ("start_x", "start_y", "edge_x", "edge_y", "along", "s")  # a point the search keeps


@functools.lru_cache(maxsize=1)
def _segment_search() -> ca.Function:
    """One turn of ``nearest_point``'s search: (found, best distance, closest gap, best
    candidate, closest candidate; a row, whether it is searched, x, y, near, reach, shift) ->
    the same five after the row. On the row's segment the point nearest (x, y) is the foot of
    the perpendicular, clamped to the segment; it becomes the best when it lies within reach and
    nearer than the best so far, the closest when it lies beyond reach, none has been found
    within it and it is closer in arc length than the closest so far."""
    kept = ca.SX.sym("kept", 3 + 2 * len(CANDIDATE))
    row, searched = ca.SX.sym("row", ROW), ca.SX.sym("searched")
    x, y, near, reach, shift = (ca.SX.sym(name) for name in ("x", "y", "near", "reach", "shift"))
    found, best_distance, closest_gap = kept[0], kept[1], kept[2]
    start_x, start_y, edge_x, edge_y, length, start = ca.vertsplit(row)
    along = ca.fmin(ca.fmax(((x - start_x) * edge_x + (y - start_y) * edge_y)
                            / (length * length), 0.0), 1.0)
    s = start + along * length + shift
    miss_x, miss_y = x - (start_x + edge_x * along), y - (start_y + edge_y * along)
    distance, gap = miss_x * miss_x + miss_y * miss_y, ca.fabs(s - near)
    better = ca.logic_and(ca.logic_and(searched, gap <= reach), distance < best_distance)
    nearer = ca.logic_and(ca.logic_and(searched, gap > reach),
                          ca.logic_and(found < 0.5, gap < closest_gap))
    candidate = ca.vertcat(start_x, start_y, edge_x, edge_y, along, s)
    best, closest = kept[3:3 + len(CANDIDATE)], kept[3 + len(CANDIDATE):]
    return ca.Function("segment_search", [kept, row, searched, x, y, near, reach, shift], [
        ca.vertcat(ca.if_else(better, 1.0, found), ca.if_else(better, distance, best_distance),
                   ca.if_else(nearer, gap, closest_gap), ca.if_else(better, candidate, best),
                   ca.if_else(nearer, candidate, closest))])


def point_on(table: ca.MX, rows: int, segments: int, s: ca.MX, length: ca.MX
             ) -> tuple[ca.MX, ca.MX]:
    """The point at arc length s of a ``Polyline`` of ``segments`` segments whose ``rows`` (flat,
    ``rows`` of them) are ``table``: wrapped on a loop (three laps of rows), clamped to the ends
    of an open path (one lap)."""
    closed = rows > segments
    first_lap = segments if closed else 0  # the row at arc length 0
    local = s - length * ca.floor(s / length) if closed else ca.fmin(ca.fmax(s, 0.0), length)
    lap = table[ca.Slice(first_lap * ROW + ROW - 1, (first_lap + segments) * ROW, ROW)]
    passed = ca.fmin(ca.fmax(ca.sum1(lap <= local) - 1.0, 0.0), segments - 1.0)
    start_x, start_y, edge_x, edge_y, segment_length, start = _row(table, rows,
                                                                    first_lap + passed)
    along = (local - start) / segment_length
    return start_x + edge_x * along, start_y + edge_y * along


def _row_indices(index: ca.MX, rows: int) -> ca.MX:
    """Where the values of rows ``index`` (a row vector, each clamped to the last row) lie in a
    flat table, row after row."""
    at = ca.repmat(ca.fmin(index, rows - 1.0) * ROW, ROW, 1) + ca.repmat(ca.DM(range(ROW)), 1,
                                                                         index.shape[1])
    return ca.vec(at)


def _row(table: ca.MX, rows: int, index: ca.MX) -> list[ca.MX]:
    """The six values of row ``index`` (clamped to the last row) of a flat table."""
    return ca.vertsplit(table[_row_indices(index, rows)])


@functools.lru_cache(maxsize=None)
def _projection(rows: int, window: int) -> ca.Function:
    table = ca.MX.sym("table", rows * ROW)
    x, y, near, reach, period = (ca.MX.sym(name) for name in ("x", "y", "near", "reach",
                                                              "period"))
    return ca.Function("nearest_point", [table, x, y, near, reach, period],
                       list(nearest_point(table, rows, window, x, y, near, reach, period)))


@functools.lru_cache(maxsize=None)
def _point(rows: int, segments: int) -> ca.Function:
    table, s, length = ca.MX.sym("table", rows * ROW), ca.MX.sym("s"), ca.MX.sym("length")
    return ca.Function("point_on", [table, s, length],
                       list(point_on(table, rows, segments, s, length)))


def figure_eight(half_length: float, half_width: float, centre: Sequence[float],
                 vertices: int) -> np.ndarray:
    """Vertices of the Gerono figure-8 (module docstring), starting at its centre."""
    if half_length <= 0.0 or half_width <= 0.0 or vertices < 8:
        raise ValueError("a figure-8 needs a positive size and at least 8 vertices")
    t = np.linspace(0.0, 2.0 * math.pi, vertices, endpoint=False)
    return np.column_stack([centre[0] + half_length * np.sin(t),
                            centre[1] + half_width * np.sin(2.0 * t)])
