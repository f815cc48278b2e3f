"""The roll plane of a robot lying on an edge (docs/robot.md section 9.1), and its hand-over.

The three module arms point from +X_B in the directions d_k (``module_directions``). Between
two adjacent modules lies an *edge*; its outward normal n (in the module plane, on the
bisector of the two arms) points down when the robot lies on that edge. The roll plane is
spanned by n and Z_B; the tipping axis e = n x Z_B is normal to it, and roll about e is an
exact sub-motion of the body (the body is mirror-symmetric about the plane). A point of B
projects to plane coordinates (u, w) = (p . n, p . Z_B): both modules of the edge to
u = L cos 60 deg, the third to u = -L.

World side of the plane (pymunk's x, y): h along the ground in the plane, and height z. With
e' the horizontal unit vector along the tipping axis, h = Z_W x e', so that (h, Z_W, e') is
right-handed and a counter-clockwise plane angle is a rotation about +e'. The plane angle
beta is the angle of n from h: 0 upright (n horizontal), -90 deg lying on the edge
(n = -Z_W).

Hand-in (``hand_in``): the edge whose normal points most nearly down is picked; when its
tipping axis is tilted from horizontal by more than a limit, the body rests on a corner, not
on an edge, and the hand-in is refused. The attitude is levelled onto the plane by the
smallest rotation that lays e horizontal (``PlaneFrame.levelled``); a roll of the plane body
by beta - beta_0 is then the 3D rotation about e' by that angle, the yaw of the body's heading
unchanged (``PlaneFrame.attitude``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from components.models.contact_points import module_directions
from components.models.frames import matrix_rows, product

Z_W = np.array([0.0, 0.0, 1.0])
EDGE_MODULES = ((0, 1), (0, 2), (1, 2))  # back-left, back-right, left-right: actuator columns


def edge_normals(arm_angle: float) -> np.ndarray:
    """Outward unit normals in B of the back-left, back-right and left-right edges (3 x 3)."""
    arms = [np.array([math.cos(d), math.sin(d), 0.0]) for d in module_directions(arm_angle)]
    normals = [arms[i] + arms[j] for i, j in EDGE_MODULES]
    return np.array([n / np.linalg.norm(n) for n in normals])


def plane_point(point: Sequence[float], normal: np.ndarray) -> tuple[float, float]:
    """(u, w) of a point of B in the roll plane of the edge with outward normal ``normal``."""
    return float(np.dot(point, normal)), float(point[2])


def nearest_edge(rotation: np.ndarray, arm_angle: float) -> tuple[int, float]:
    """The edge (0..2) whose normal points most nearly down, and its tipping axis's tilt from
    horizontal (rad)."""
    normals = edge_normals(arm_angle)
    downward = normals @ rotation.T @ Z_W  # the world height of each normal
    edge = int(np.argmin(downward))
    axis = rotation @ np.cross(normals[edge], Z_W)
    return edge, math.asin(min(1.0, abs(axis[2])))


@dataclass(frozen=True)
class PlaneFrame:
    """Where a roll plane lies in W: its edge, the world axes h and e', the levelled attitude
    at hand-in and its plane angle."""

    edge: int
    normal: np.ndarray  # n in B
    along: np.ndarray  # h in W
    axis: np.ndarray  # e' in W, horizontal
    levelled: tuple[float, float, float, float]  # quaternion B to W with e horizontal
    angle: float  # beta of the levelled attitude

    def attitude(self, angle: float) -> tuple[float, float, float, float]:
        """The 3D attitude at plane angle ``angle``: the levelled one turned about e'."""
        half = 0.5 * (angle - self.angle)
        turn = (math.cos(half), *(math.sin(half) * self.axis))
        w, x, y, z = product(turn, self.levelled)
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        return (w / norm, x / norm, y / norm, z / norm)

    def to_plane(self, vector: np.ndarray) -> tuple[float, float]:
        """A world vector's (h, z) parts."""
        return float(vector @ self.along), float(vector[2])

    def to_world(self, along: float, height: float) -> np.ndarray:
        """The world vector with parts (h, z) in the plane."""
        return along * self.along + height * Z_W


def roll_plane(rotation: np.ndarray, normal: np.ndarray) -> tuple[float, np.ndarray]:
    """Plane angle beta of the edge with outward normal ``normal`` (in B) at attitude
    ``rotation`` (R_BW), and e', the horizontal unit vector along its tipping axis in W."""
    axis = rotation @ np.cross(normal, Z_W)
    axis = axis - axis[2] * Z_W
    axis /= max(float(np.linalg.norm(axis)), 1e-12)
    n_world = rotation @ normal
    return math.atan2(float(n_world[2]), float(n_world @ np.cross(Z_W, axis))), axis


def hand_in(quaternion: Sequence[float], arm_angle: float,
            max_axis_tilt: float) -> PlaneFrame | None:
    """The roll plane of the edge nearest down, None when its axis is tilted beyond the limit."""
    rotation = np.array(matrix_rows(tuple(float(q) for q in quaternion)))
    edge, tilt = nearest_edge(rotation, arm_angle)
    if tilt > max_axis_tilt:
        return None
    normal = edge_normals(arm_angle)[edge]
    _, axis = roll_plane(rotation, normal)
    levelled = product(_shortest_turn(rotation @ np.cross(normal, Z_W), axis),
                       tuple(float(q) for q in quaternion))
    angle, _ = roll_plane(np.array(matrix_rows(levelled)), normal)
    return PlaneFrame(edge, normal, np.cross(Z_W, axis), axis, levelled, angle)


def _shortest_turn(start: np.ndarray, end: np.ndarray) -> tuple[float, float, float, float]:
    """The quaternion of the smallest rotation taking unit vector ``start`` to ``end``."""
    cross = np.cross(start, end)
    w = 1.0 + float(start @ end)
    norm = math.sqrt(w * w + float(cross @ cross))
    return (w / norm, *(cross / norm))
