"""Rotations, written once: unit quaternions (w, x, y, z, body to world), R_BW and Z-X-Y Euler.

Euler order Z-X-Y from world to body (docs/robot.md section 2): R_BW = Rz(yaw) Rx(roll)
Ry(pitch), whose bottom row is [-cos(roll) sin(pitch), sin(roll), cos(roll) cos(pitch)], so
roll = asin(R[2][1]), pitch = atan2(-R[2][0], R[2][2]), yaw = atan2(-R[0][1], R[1][1]).

The functions on scalars take Python floats and CasADi symbols alike: the arithmetic is plain
and the elementary functions are math's on floats, CasADi's on symbols (``maths_of``, which the
geometry of the other models uses too). The compiled laws call them on symbols; the sensors call
them on floats in every step, which on 3- and 4-vectors is several times faster than numpy, and
math several times faster than CasADi.
Vectors are sequences of scalars (``ca.vertsplit`` of a CasADi vector) and a matrix R is read by
rows, R[i][j] (``matrix_rows``, or a numpy array). ``rotation``, ``quaternion_rate`` and ``vee``
work on CasADi vectors and matrices; ``rotation`` of numbers is a DM, so
``np.array(rotation(q))`` is R_BW as a numpy array.
"""
from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any, Sequence

import casadi as ca
import numpy as np

Scalar = Any  # a float or a CasADi scalar expression
Quaternion = tuple[Scalar, Scalar, Scalar, Scalar]
Rows = Sequence[Sequence[Scalar]]  # a 3 x 3 matrix, R[i][j]

# Least cos^2(roll) in the Z-X-Y yaw rate: at roll +-90 deg the yaw is undefined; the floor keeps
# the yaw rate finite there (callers clip what they derive from it).
GIMBAL_LOCK_COS2 = 1.0e-6
SMALL_ANGLE = 1.0e-12  # rad: below it exp takes sin(angle / 2) / angle at its limit, 1/2


def _choose(condition: bool, if_true: float, if_false: float) -> float:
    return if_true if condition else if_false


# math's elementary functions under CasADi's names, for floats
_FLOAT_MATHS = SimpleNamespace(sqrt=math.sqrt, sin=math.sin, cos=math.cos, asin=math.asin,
                               atan2=math.atan2, fmin=min, fmax=max, if_else=_choose)


def maths_of(*values: Scalar) -> Any:
    """The elementary functions for these values: math's when all are floats, else CasADi's."""
    for value in values:
        if not isinstance(value, float):
            return ca
    return _FLOAT_MATHS


# ----- quaternions ------------------------------------------------------------------------------
def matrix_rows(q: Sequence[Scalar]) -> tuple[tuple[Scalar, ...], ...]:
    """R_BW of a unit quaternion (w, x, y, z), row by row: body vectors to world vectors."""
    w, x, y, z = q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def rotation(q: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM:
    """R_BW of a unit quaternion (a CasADi or numpy 4-vector) as a CasADi 3 x 3 matrix."""
    return ca.vertcat(*(ca.horzcat(*row) for row in matrix_rows(ca.vertsplit(q))))


def product(a: Sequence[Scalar], b: Sequence[Scalar]) -> Quaternion:
    """Hamilton product a (x) b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def quaternion_rate(q: ca.SX, rates: ca.SX) -> ca.SX:
    """q' = 1/2 q (x) (0, w) for body rates w (CasADi vectors)."""
    w, v = q[0], q[1:4]
    return 0.5 * ca.vertcat(-ca.dot(v, rates), w * rates + ca.cross(v, rates))


def exponential(v: Sequence[Scalar]) -> Quaternion:
    """exp of a rotation vector (axis times angle) as a unit quaternion."""
    x, y, z = v
    m = maths_of(x, y, z)
    angle = m.sqrt(x * x + y * y + z * z)
    # sin(angle / 2) / angle; the fmax keeps the branch not taken finite on floats
    s = m.if_else(angle > SMALL_ANGLE, m.sin(0.5 * angle) / m.fmax(angle, SMALL_ANGLE), 0.5)
    return (m.cos(0.5 * angle), s * x, s * y, s * z)


def turned(q: Sequence[Scalar], rotation_vector: Sequence[Scalar]) -> Quaternion:
    """q (x) exp(rotation_vector), normalised: a rotation expressed in the body frame."""
    w, x, y, z = product(q, exponential(rotation_vector))
    norm = maths_of(w, x, y, z).sqrt(w * w + x * x + y * y + z * z)
    return (w / norm, x / norm, y / norm, z / norm)


# ----- Z-X-Y Euler angles -----------------------------------------------------------------------
def from_euler_zxy(roll: Scalar, pitch: Scalar, yaw: Scalar) -> Quaternion:
    """Quaternion of R = Rz(yaw) Rx(roll) Ry(pitch)."""
    m = maths_of(roll, pitch, yaw)
    cz, sz = m.cos(yaw / 2), m.sin(yaw / 2)
    cx, sx = m.cos(roll / 2), m.sin(roll / 2)
    cy, sy = m.cos(pitch / 2), m.sin(pitch / 2)
    return (cz * cx * cy - sz * sx * sy, cz * sx * cy - sz * cx * sy,
            cz * cx * sy + sz * sx * cy, sz * cx * cy + cz * sx * sy)


def _roll_pitch(bottom_row: Sequence[Scalar]) -> tuple[Scalar, Scalar]:
    """Roll and pitch of R's bottom row [-cos(roll) sin(pitch), sin(roll), cos(roll) cos(pitch)]."""
    r20, r21, r22 = bottom_row
    m = maths_of(r20, r21, r22)
    return m.asin(m.fmin(1, m.fmax(-1, r21))), m.atan2(-r20, r22)


def _yaw(R: Rows) -> Scalar:
    """yaw = atan2(-R[0][1], R[1][1])."""
    return maths_of(R[0][1], R[1][1]).atan2(-R[0][1], R[1][1])


def euler_zxy(R: Rows) -> tuple[Scalar, Scalar, Scalar]:
    """Roll, pitch, yaw of R = Rz(yaw) Rx(roll) Ry(pitch)."""
    return (*_roll_pitch(R[2]), _yaw(R))


def yaw_of(q: Sequence[Scalar]) -> Scalar:
    """Z-X-Y yaw of a unit quaternion."""
    return _yaw(matrix_rows(q))


def tilt_from_gravity(specific_force: np.ndarray, yaw: float) -> np.ndarray:
    """Attitude at rest: roll and pitch that put the measured specific force along Z_W.

    At rest f_B = R^T g Z_W: g times the bottom row of R.
    """
    bottom_row = specific_force / math.sqrt(specific_force @ specific_force)
    return np.array(from_euler_zxy(*_roll_pitch(bottom_row), yaw))


def zxy_yaw_rate(bottom_row: Sequence[Scalar], body_rates: Sequence[Scalar]) -> Scalar:
    """psi' of R = Rz(psi) Rx(phi) Ry(theta) from the body rates [p, q, r].

    With the bottom row of R, [-cos(phi) sin(theta), sin(phi), cos(phi) cos(theta)], the
    kinematics p = cos(theta) phi' - cos(phi) sin(theta) psi', r = sin(theta) phi' +
    cos(phi) cos(theta) psi' give cos^2(phi) psi' = R_zz r + R_zx p.
    """
    cos2_roll = ca.fmax(1.0 - bottom_row[1] ** 2, GIMBAL_LOCK_COS2)
    return (bottom_row[2] * body_rates[2] + bottom_row[0] * body_rates[0]) / cos2_roll


def vee(skew: ca.SX) -> ca.SX:
    """The vector of a skew-symmetric matrix (inverse of the hat map)."""
    return ca.vertcat(skew[2, 1], skew[0, 2], skew[1, 0])
