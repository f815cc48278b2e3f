"""Planar paths on the ground as polylines with arc length (ground mode, docs/robot.md section 4).

A path is a sequence of vertices in W (x, y), open or closed (a loop). Positions along it are
arc lengths s; on a loop s is unwrapped (s + k L is the same point after k more laps), so a
follower's progress counts laps. ``project`` finds the nearest point within a reach of arc
length around a guess: on a figure-8, whose branches cross, the nearest point over the whole
path could jump to the other branch; the window keeps the follower on its own branch.

The figure-8 is the lemniscate of Gerono stretched to a half-length a and half-width w::

    x = x_0 + a sin(t),   y = y_0 + w sin(2 t),   t in [0, 2 pi)

crossing itself at the centre (t = 0 and pi), heading along (a, 2 w) at t = 0, the first lobe
(x > x_0) counter-clockwise and the second clockwise.
"""
from __future__ import annotations

import bisect
import math
from typing import Sequence

import numpy as np


class Polyline:
    """A planar path through ``vertices`` (n x 2), closed back to the first when ``closed``.

    Its queries run once per step of a follower, so they walk plain float tuples (one per
    segment: start x, y, edge x, y, length, arc length at its start) found by bisection."""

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
        self.starts, self.edges, self.lengths = points[:-1][keep], edges[keep], lengths[keep]
        self.cumulative = np.concatenate([[0.0], np.cumsum(self.lengths)])
        self.length = float(self.cumulative[-1])
        self._segments = segment_rows(self.starts, self.edges, self.lengths, self.cumulative[:-1])
        self._cumulative = self.cumulative.tolist()
        self._unrolled = _Unrolled(self)

    def point_at(self, s: float) -> tuple[float, float]:
        """The point at arc length s (wrapped on a loop, clamped to the ends on an open path)."""
        local = s % self.length if self.closed else min(max(s, 0.0), self.length)
        k = min(bisect.bisect_right(self._cumulative, local) - 1, len(self._segments) - 1)
        x, y, edge_x, edge_y, length, start = self._segments[k]
        along = (local - start) / length
        return x + edge_x * along, y + edge_y * along

    def project(self, point: Sequence[float], near: float, reach: float) -> tuple[float, float]:
        """Nearest point to ``point`` whose arc length is within ``reach`` of ``near``.

        Returns its arc length (unwrapped on a loop, next to ``near``) and the signed offset of
        ``point`` from the path (positive to the left of the direction of travel). Only the
        segments within reach are searched; the first nearest wins a tie.
        """
        x, y = float(point[0]), float(point[1])
        segments, shift = self._unrolled.window(near, reach)
        best = closest = None  # (segment, along, s): the nearest within reach; the closest in s
        best_distance = closest_gap = math.inf
        for segment in segments:
            start_x, start_y, edge_x, edge_y, length, start = segment
            along = min(max(((x - start_x) * edge_x + (y - start_y) * edge_y) / (length * length),
                            0.0), 1.0)
            s = start + along * length + shift
            miss_x, miss_y = x - (start_x + edge_x * along), y - (start_y + edge_y * along)
            distance, gap = miss_x * miss_x + miss_y * miss_y, abs(s - near)
            if gap <= reach:
                if distance < best_distance:
                    best, best_distance = (segment, along, s), distance
            elif best is None and gap < closest_gap:
                closest, closest_gap = (segment, along, s), gap
        # nothing within reach: stay at the guess
        (start_x, start_y, edge_x, edge_y, _, _), along, s = best or closest
        miss = math.hypot(x - (start_x + edge_x * along), y - (start_y + edge_y * along))
        left = edge_x * (y - start_y) - edge_y * (x - start_x) >= 0.0  # on the line: +
        return s, miss if left else -miss


def segment_rows(starts: np.ndarray, edges: np.ndarray, lengths: np.ndarray,
                 cumulative: np.ndarray) -> list[tuple[float, ...]]:
    """One float tuple per segment: start x, y, edge x, y, length, arc length at its start."""
    return [tuple(row) for row in np.column_stack([starts, edges, lengths, cumulative]).tolist()]


class _Unrolled:
    """A polyline's segments laid out three laps long (one on an open path), so the segments
    within reach of an arc length are one slice, found by bisection."""

    def __init__(self, path: Polyline) -> None:
        copies = 3 if path.closed else 1
        self.period = path.length if path.closed else 0.0
        first = -path.length if path.closed else 0.0
        cumulative = np.concatenate([path.cumulative[:-1] + first + lap * path.length
                                     for lap in range(copies)])
        self.segments = segment_rows(np.tile(path.starts, (copies, 1)),
                                     np.tile(path.edges, (copies, 1)),
                                     np.tile(path.lengths, copies), cumulative)
        self.cumulative = cumulative.tolist()

    def window(self, near: float, reach: float) -> tuple[list[tuple[float, ...]], float]:
        """The segments overlapping [near - reach, near + reach] and the arc length to add to
        theirs (whole laps, on a loop, whose reach is at most half a lap: one copy of each
        point)."""
        shift = self.period * math.floor(near / self.period) if self.period else 0.0
        reach = min(reach, self.period / 2.0) if self.period else reach
        local = near - shift
        low = max(bisect.bisect_right(self.cumulative, local - reach) - 1, 0)
        high = bisect.bisect_right(self.cumulative, local + reach)
        return self.segments[low:max(high, low + 1)], shift


def figure_eight(half_length: float, half_width: float, centre: Sequence[float],
                 vertices: int) -> np.ndarray:
    """Vertices of the Gerono figure-8 (module docstring), starting at its centre."""
    if half_length <= 0.0 or half_width <= 0.0 or vertices < 8:
        raise ValueError("a figure-8 needs a positive size and at least 8 vertices")
    t = np.linspace(0.0, 2.0 * math.pi, vertices, endpoint=False)
    return np.column_stack([centre[0] + half_length * np.sin(t),
                            centre[1] + half_width * np.sin(2.0 * t)])
