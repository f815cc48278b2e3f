"""Rotations: unit quaternions (w, x, y, z, body to world), R_BW and Z-X-Y Euler angles.

Euler order Z-X-Y from world to body (ROBOT.md section 2): R_BW = Rz(yaw) Rx(roll) Ry(pitch),
so roll = asin(R[2,1]), pitch = atan2(-R[2,0], R[2,2]), yaw = atan2(-R[0,1], R[1,1]).

Arithmetic runs on Python floats: on 3- and 4-vectors that is several times faster than on numpy
scalars, and these run in every sensor step. The cores (``matrix_entries``, ``product``,
``turned``, ``yaw_of``) take and return tuples, for the hot paths (``matrix_entries`` and
``product``, plain arithmetic, take CasADi symbols too); ``rotation_matrix`` wraps one for numpy.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

Floats = Sequence[float]


def _floats(v: np.ndarray | tuple) -> list[float]:
    return np.asarray(v, dtype=float).tolist()


# ----- float cores --------------------------------------------------------------------------------
def matrix_entries(q: Floats) -> tuple[float, ...]:
    """R_BW of a unit quaternion (w, x, y, z) as nine floats, row by row."""
    w, x, y, z = q
    return (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))


def product(a: Floats, b: Floats) -> tuple[float, float, float, float]:
    """Hamilton product a (x) b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def exponential(v: Floats) -> tuple[float, float, float, float]:
    """exp of a rotation vector (axis times angle) as a unit quaternion."""
    x, y, z = v
    angle = math.sqrt(x * x + y * y + z * z)
    s = math.sin(0.5 * angle) / angle if angle > 1e-12 else 0.5
    return (math.cos(0.5 * angle), s * x, s * y, s * z)


def turned(q: Floats, rotation_vector: Floats) -> tuple[float, float, float, float]:
    """q (x) exp(rotation_vector), normalised: a rotation expressed in the body frame."""
    w, x, y, z = product(q, exponential(rotation_vector))
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    return (w / norm, x / norm, y / norm, z / norm)


def yaw_of(q: Floats) -> float:
    """Z-X-Y yaw of a unit quaternion: atan2(-R[0,1], R[1,1])."""
    w, x, y, z = q
    return math.atan2(-2 * (x * y - w * z), 1 - 2 * (x * x + z * z))


# ----- numpy API ----------------------------------------------------------------------------------
def rotation_matrix(q: np.ndarray) -> np.ndarray:
    """R_BW of a unit quaternion (w, x, y, z): body vectors to world vectors."""
    return np.array(matrix_entries(_floats(q))).reshape(3, 3)










def euler_zxy(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw of R = Rz(yaw) Rx(roll) Ry(pitch)."""
    (_, r01, _), (_, r11, _), (r20, r21, r22) = R.tolist()
    return math.asin(min(1.0, max(-1.0, r21))), math.atan2(-r20, r22), math.atan2(-r01, r11)


def from_euler_zxy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion of R = Rz(yaw) Rx(roll) Ry(pitch)."""
    cz, sz = math.cos(yaw / 2), math.sin(yaw / 2)
    cx, sx = math.cos(roll / 2), math.sin(roll / 2)
    cy, sy = math.cos(pitch / 2), math.sin(pitch / 2)
    return np.array([cz * cx * cy - sz * sx * sy, cz * sx * cy - sz * cx * sy,
                     cz * cx * sy + sz * sx * cy, sz * cx * cy + cz * sx * sy])


def tilt_from_gravity(specific_force: np.ndarray, yaw: float) -> np.ndarray:
    """Attitude at rest: roll and pitch that put the measured specific force along Z_W.

    At rest f_B = R^T g Z_W, the third row of R: (-cos roll sin pitch, sin roll,
    cos roll cos pitch) times g.
    """
    fx, fy, fz = specific_force / math.sqrt(specific_force @ specific_force)
    return from_euler_zxy(math.asin(min(1.0, max(-1.0, fy))), math.atan2(-fx, fz), yaw)
