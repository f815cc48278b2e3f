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

import math
from typing import Sequence

import numpy as np


class Polyline:
    """A planar path through ``vertices`` (n x 2), closed back to the first when ``closed``."""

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
        self._unrolled = _Unrolled(self)

    def point_at(self, s: float) -> np.ndarray:
        """The point at arc length s (wrapped on a loop, clamped to the ends on an open path)."""
        local = s % self.length if self.closed else min(max(s, 0.0), self.length)
        k = min(int(np.searchsorted(self.cumulative, local, side="right")) - 1,
                len(self.lengths) - 1)
        return self.starts[k] + self.edges[k] * ((local - self.cumulative[k]) / self.lengths[k])

    def project(self, point: Sequence[float], near: float, reach: float) -> tuple[float, float]:
        """Nearest point to ``point`` whose arc length is within ``reach`` of ``near``.

        Returns its arc length (unwrapped on a loop, next to ``near``) and the signed offset of
        ``point`` from the path (positive to the left of the direction of travel). Only the
        segments within reach are searched.
        """
        point = np.asarray(point, dtype=float)[:2]
        segments, shift = self._unrolled.window(near, reach)
        starts, edges, lengths = (u[segments] for u in (self._unrolled.starts,
                                                         self._unrolled.edges,
                                                         self._unrolled.lengths))
        offset = point - starts
        along = np.clip(np.einsum("ij,ij->i", offset, edges) / lengths ** 2, 0.0, 1.0)
        s = self._unrolled.cumulative[segments] + along * lengths + shift
        miss = point - (starts + edges * along[:, None])
        distance = np.einsum("ij,ij->i", miss, miss)
        distance[np.abs(s - near) > reach] = np.inf
        k = int(np.argmin(distance))
        if not np.isfinite(distance[k]):  # nothing within reach: stay at the guess
            k = int(np.argmin(np.abs(s - near)))
        left = edges[k, 0] * offset[k, 1] - edges[k, 1] * offset[k, 0] >= 0.0  # on the line: +
        return float(s[k]), float(np.hypot(*miss[k]) if left else -np.hypot(*miss[k]))


class _Unrolled:
    """A polyline's segments laid out three laps long (one on an open path), so the segments
    within reach of an arc length are one slice, found by bisection."""

    def __init__(self, path: Polyline) -> None:
        copies = 3 if path.closed else 1
        self.period = path.length if path.closed else 0.0
        self.starts = np.tile(path.starts, (copies, 1))
        self.edges = np.tile(path.edges, (copies, 1))
        self.lengths = np.tile(path.lengths, copies)
        first = -path.length if path.closed else 0.0
        self.cumulative = np.concatenate([path.cumulative[:-1] + first + lap * path.length
                                          for lap in range(copies)])

    def window(self, near: float, reach: float) -> tuple[slice, float]:
        """The slice of segments overlapping [near - reach, near + reach] and the arc length
        to add to theirs (whole laps, on a loop, whose reach is at most half a lap: one copy
        of each point)."""
        shift = self.period * math.floor(near / self.period) if self.period else 0.0
        reach = min(reach, self.period / 2.0) if self.period else reach
        local = near - shift
        low = max(int(np.searchsorted(self.cumulative, local - reach, side="right")) - 1, 0)
        high = int(np.searchsorted(self.cumulative, local + reach, side="right"))
        return slice(low, max(high, low + 1)), shift


def figure_eight(half_length: float, half_width: float, centre: Sequence[float],
                 vertices: int) -> np.ndarray:
    """Vertices of the Gerono figure-8 (module docstring), starting at its centre."""
    if half_length <= 0.0 or half_width <= 0.0 or vertices < 8:
        raise ValueError("a figure-8 needs a positive size and at least 8 vertices")
    t = np.linspace(0.0, 2.0 * math.pi, vertices, endpoint=False)
    return np.column_stack([centre[0] + half_length * np.sin(t),
                            centre[1] + half_width * np.sin(2.0 * t)])
