"""Planning around axis-aligned box obstacles by adding waypoints (``plan``).

A box is inflated by the clearance on every side (a cube, not a sphere: a point outside the
inflated box is at least the clearance away from the box). The method, simple and robust:

1. Detours: every straight leg between consecutive waypoints that crosses an inflated box gets
   two waypoints, its entry and exit points moved out onto the face of the box that deflects
   the leg least (a face across the leg, never one along it), until no leg crosses a box. The
   waypoints then form a polyline clear of every box.
2. Refinement: solve the minimum-snap trajectory (fixed durations, or optimised time
   allocation), sample it densely (samples at most MARGIN / 2 apart) and find the deepest sample
   inside a box inflated by clearance + MARGIN. Add the midpoint of that segment's straight leg
   (clear, being on the polyline) as a waypoint and solve again, until no sample intrudes. As
   the waypoints thicken, the trajectory closes in on the polyline.

Between samples the path moves less than MARGIN / 2, so a path with every sample outside the
box inflated by clearance + MARGIN keeps at least clearance + MARGIN / 2 away from the box.
Detour points never go below the lowest given waypoint (boxes standing on the ground are passed
over or around, not under) nor into another inflated box. With fixed durations each added
waypoint splits its segment's duration (detours in proportion to the leg lengths, refinements in
halves), so the duration given per original leg is kept.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from components.planning.minsnap import (DEFAULT_TIME_WEIGHT, REST, EndState, PlanningError,
                                         bounded_samples, minimum_snap, nominal_durations,
                                         optimise_durations)
from components.planning.trajectory import Trajectory

MARGIN = 1.0e-3  # m, detection band beyond the clearance (sampling resolution of the check)
MAX_DETOURS = 16  # legs detoured around a box before giving up
MAX_REFINEMENTS = 24  # midpoints added before giving up
COARSE_SAMPLES = 256  # per segment, to measure its length before the dense check
PARALLEL_SINE = 0.1  # 1, faces within ~6 deg of the direction of a leg are no detour


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in W: its low and high corners (m)."""

    low: tuple[float, float, float]
    high: tuple[float, float, float]

    def inflated(self, margin: float) -> "Box":
        """The box grown by ``margin`` on every side."""
        return Box(tuple(v - margin for v in self.low), tuple(v + margin for v in self.high))

    def depth(self, points: np.ndarray) -> np.ndarray:
        """How far each point is inside, to the nearest face (m); <= 0 outside."""
        points = np.asarray(points, dtype=float)
        inside = np.minimum(points - self.low, np.asarray(self.high) - points)
        return np.min(inside, axis=-1)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of each point to the box (m): outside, to the box's nearest point;
        inside, minus the depth (how far to the nearest face)."""
        points = np.asarray(points, dtype=float)
        beyond = np.maximum(np.maximum(np.asarray(self.low) - points,
                                       points - np.asarray(self.high)), 0.0)
        return np.linalg.norm(beyond, axis=-1) - np.maximum(self.depth(points), 0.0)

    def chord(self, start: np.ndarray, end: np.ndarray) -> tuple[float, float] | None:
        """Fractions (entry, exit) of the straight leg inside the box; None when it misses."""
        step = end - start
        entry, exit_ = 0.0, 1.0
        for axis, delta in enumerate(step):
            if abs(delta) <= 0.0:
                continue
            bounds = sorted(((self.low[axis] - start[axis]) / delta,
                             (self.high[axis] - start[axis]) / delta))
            entry, exit_ = max(entry, bounds[0]), min(exit_, bounds[1])
        if exit_ <= entry or self.depth(start + 0.5 * (entry + exit_) * step) <= 0.0:
            return None
        return entry, exit_

    def faces_across(self, point: np.ndarray, direction: np.ndarray) -> list[tuple[int, float]]:
        """(axis, bound) of the faces to move ``point`` onto, the least deflection first.

        A move is scored by its length over the sine of its angle to the (unit) direction of
        travel: a move along the leg does not deflect it, so such faces are left out.
        """
        scored = []
        for axis in range(len(point)):
            across = math.sqrt(max(1.0 - float(direction[axis]) ** 2, 0.0))
            if across <= PARALLEL_SINE:
                continue
            for bound in (self.low[axis], self.high[axis]):
                scored.append((abs(bound - point[axis]) / across, len(scored), axis, bound))
        return [(axis, bound) for _, _, axis, bound in sorted(scored)]


def plan(waypoints: np.ndarray, durations: np.ndarray | None = None,
         obstacles: tuple[Box, ...] = (), clearance: float = 0.0,
         time_weight: float = DEFAULT_TIME_WEIGHT, start: EndState = REST,
         end: EndState = REST) -> Trajectory:
    """Minimum-snap trajectory through the waypoints, clear of the obstacles.

    Without ``durations`` the time allocation is optimised with ``time_weight``.
    """
    points = np.asarray(waypoints, dtype=float)
    blocked = blocking(points, obstacles, clearance)
    if blocked:
        raise PlanningError(f"waypoint {blocked[0][0]} lies inside obstacle {blocked[0][1]} "
                            f"inflated by the clearance {clearance:g} m")
    detected = tuple(box.inflated(clearance + MARGIN) for box in obstacles)
    fixed = durations is not None
    times = np.asarray(durations, dtype=float) if fixed else nominal_durations(points)
    points, times = detour(points, times, detected)
    if not fixed:
        times = nominal_durations(points)
    for _ in range(MAX_REFINEMENTS + 1):
        trajectory = (minimum_snap(points, times, start, end) if fixed else
                      optimise_durations(points, time_weight, start, end, times))
        segment = intruding_segment(trajectory, detected)
        if segment is None:
            return trajectory
        points, times = _bisect(points, trajectory.durations, segment)
    raise PlanningError(f"could not clear the obstacles with {MAX_REFINEMENTS} added waypoints")


def signed_box_distance(point: Any, low: Any, high: Any) -> Any:
    """``Box.signed_distance`` of one point on CasADi symbols (a compiled law's clearance):
    the distance outside the box, minus the depth inside it."""
    beyond = ca.fmax(ca.fmax(low - point, point - high), 0.0)
    depth = ca.mmin(ca.fmin(point - low, high - point))
    return ca.norm_2(beyond) - ca.fmax(depth, 0.0)


def blocking(points: np.ndarray, obstacles: tuple[Box, ...], clearance: float
             ) -> list[tuple[int, int]]:
    """(waypoint, obstacle) index pairs of waypoints inside an obstacle inflated by clearance."""
    return [(int(i), k) for k, box in enumerate(obstacles)
            for i in np.flatnonzero(box.inflated(clearance + MARGIN).depth(points) > 0.0)]


def detour(points: np.ndarray, durations: np.ndarray, boxes: tuple[Box, ...]
           ) -> tuple[np.ndarray, np.ndarray]:
    """Waypoints and durations with every leg that crosses a box detoured over a face."""
    floor = float(points[:, 2].min())
    for _ in range(MAX_DETOURS):
        crossing = _first_crossing(points, boxes)
        if crossing is None:
            return points, durations
        leg, box = crossing
        added = _detour_points(points, leg, boxes, box, floor)
        points, durations = _insert(points, durations, leg, added)
    if _first_crossing(points, boxes) is not None:
        raise PlanningError(f"could not route the legs around the obstacles in {MAX_DETOURS} "
                            "detours")
    return points, durations


def _first_crossing(points: np.ndarray, boxes: tuple[Box, ...]) -> tuple[int, int] | None:
    """(leg, box) of the first leg that crosses a box."""
    for leg in range(len(points) - 1):
        for index, box in enumerate(boxes):
            if box.chord(points[leg], points[leg + 1]) is not None:
                return leg, index
    return None


def _detour_points(points: np.ndarray, leg: int, boxes: tuple[Box, ...], index: int,
                   floor: float) -> list[np.ndarray]:
    """Entry and exit of the leg through box ``index`` moved onto its best free face."""
    start, end, box = points[leg], points[leg + 1], boxes[index]
    entry, exit_ = box.chord(start, end)
    step = end - start
    ends = [start + entry * step, start + exit_ * step]
    if np.linalg.norm(ends[1] - ends[0]) < MARGIN:  # a corner clipped: one point is enough
        ends = [0.5 * (ends[0] + ends[1])]
    target = box.inflated(MARGIN)  # MARGIN beyond the detection box
    for axis, bound in target.faces_across(np.mean(ends, axis=0), step / np.linalg.norm(step)):
        moved = [np.where(np.arange(len(p)) == axis, bound, p) for p in ends]
        if all(p[2] >= floor and all(b.depth(p) <= 0.0 for b in boxes) for p in moved):
            return moved
    raise PlanningError(f"no detour around obstacle {index} from {_point(start)} to "
                        f"{_point(end)} that is free of the other obstacles and not below the "
                        "lowest waypoint")


def _point(point: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.3g}" for v in point) + "]"


def _insert(points: np.ndarray, durations: np.ndarray, leg: int, added: list[np.ndarray]
            ) -> tuple[np.ndarray, np.ndarray]:
    """Waypoints with ``added`` inside ``leg``; its duration split by the new legs' lengths."""
    chain = np.vstack([points[leg], *added, points[leg + 1]])
    lengths = np.maximum(np.linalg.norm(np.diff(chain, axis=0), axis=1), MARGIN)
    split = durations[leg] * lengths / lengths.sum()
    return (np.insert(points, leg + 1, added, axis=0),
            np.concatenate((durations[:leg], split, durations[leg + 1:])))


def _bisect(points: np.ndarray, durations: np.ndarray, segment: int
            ) -> tuple[np.ndarray, np.ndarray]:
    """Waypoints with the midpoint of one leg added; its duration halved."""
    middle = 0.5 * (points[segment] + points[segment + 1])
    half = durations[segment] / 2.0
    return (np.insert(points, segment + 1, middle, axis=0),
            np.concatenate((durations[:segment], [half, half], durations[segment + 1:])))


def dense_times(trajectory: Trajectory, spacing: float = MARGIN / 2.0) -> np.ndarray:
    """Sample times with the path at most about ``spacing`` apart (each segment measured)."""
    starts, counts = trajectory.breaks[:-1], []
    for start, duration in zip(starts, trajectory.durations):
        coarse = trajectory.position(start + duration * np.linspace(0.0, 1.0, COARSE_SAMPLES))
        length = float(np.sum(np.linalg.norm(np.diff(coarse, axis=0), axis=1)))
        counts.append(max(COARSE_SAMPLES, math.ceil(length / spacing) + 1))
    bounded_samples(sum(counts), f"checking the obstacles every {spacing:g} m")
    return np.concatenate([start + duration * np.linspace(0.0, 1.0, count) for start, duration,
                           count in zip(starts, trajectory.durations, counts)])


def intruding_segment(trajectory: Trajectory, boxes: tuple[Box, ...]) -> int | None:
    """The segment of the deepest sample inside a box; None when every sample is clear."""
    if not boxes:
        return None
    times = dense_times(trajectory)
    depths = np.max([box.depth(trajectory.position(times)) for box in boxes], axis=0)
    deepest = int(np.argmax(depths))
    if depths[deepest] <= 0.0:
        return None
    segment = np.searchsorted(trajectory.breaks, times[deepest], side="right") - 1
    return int(min(segment, trajectory.segment_count - 1))
