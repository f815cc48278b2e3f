"""Allocation of lift and roll/pitch torque to the three modules (docs/robot.md section 2).

Plain functions, for the Mixer component and for any controller that needs the same math. The
saturation and the throttle map's inverse are written in CasADi (the Mixer compiles them). The
module positions (for
the allocation matrix and the airframe) and the throttle map's inverse (for the mixer and the
robot card) are written here once.
Module positions in B: back f1 at (+L, 0), left f2 at (-L cos a, -L sin a), right f3 at
(-L cos a, +L sin a); each lift k_F f_k acts along +Z_B, so its torque is r_k x F_k =
(y_k F_k, -x_k F_k, 0). Stacking total lift and the X_B, Y_B torques gives

    u = [[ kF,       kF,            kF          ],
         [ 0,      -sin(a) kF L,   sin(a) kF L  ],
         [ -kF L,   cos(a) kF L,   cos(a) kF L  ]] @ [f1, f2, f3]
"""
from __future__ import annotations

from typing import Any, Sequence

import casadi as ca
import numpy as np

from components.models.frames import maths_of


def module_positions(arm_length: float, arm_angle: float, height: float = 0.0) -> np.ndarray:
    """(x, y, z) of the back, left and right module centres in B (m), one row each.

    Exactly mirror-symmetric about X_B. (The card's mass budget sets its parts, feet and tips on
    rings at the directions 0, pi + a and pi - a: the same points but for the last bit, as
    cos(pi + a) and -cos(a) differ there.)
    """
    return np.reshape(module_points(arm_length, arm_angle, height), (3, 3))


def module_points(arm_length: Any, arm_angle: Any, height: Any = 0.0) -> tuple[Any, ...]:
    """The module centres of ``module_positions`` flattened, on floats or CasADi symbols."""
    m = maths_of(arm_length, arm_angle)
    x_side, y_side = -arm_length * m.cos(arm_angle), arm_length * m.sin(arm_angle)
    return (arm_length, 0.0, height, x_side, -y_side, height, x_side, y_side, height)


def lift_torque_matrix(positions: np.ndarray) -> np.ndarray:
    """Matrix from module lifts (N) along +Z_B at these (x, y, ...) points in B to
    [u1 (N), u2 (N.m), u3 (N.m)]: each lift's r x F = (y F, -x F, 0), stacked."""
    x, y = np.asarray(positions)[:, 0], np.asarray(positions)[:, 1]
    return np.vstack([np.ones(len(x)), y, -x])


def allocation_matrix(lift_per_hz: float, arm_length: float, arm_angle: float) -> np.ndarray:
    """Matrix from module frequencies (Hz) to [u1 (N), u2 (N.m), u3 (N.m)]: u = r x F stacked."""
    return lift_per_hz * lift_torque_matrix(module_positions(arm_length, arm_angle))


def split(frequencies: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Collective (mean, Hz) and differential part of the frequencies (sums to 0: torque only)."""
    collective = ca.sum1(frequencies) / frequencies.numel()
    return collective, frequencies - collective


def saturated(frequencies: ca.SX, low: ca.SX, high: ca.SX) -> ca.SX:
    """Frequencies inside [low, high] keeping roll and pitch before total lift.

    The differential part alone makes the torque (equal frequencies make none). First the
    collective moves as little as possible to fit the range; only when the differential spread
    itself exceeds the range is it scaled down, which keeps the torque's direction.
    """
    collective, differential = split(frequencies)
    spread = ca.mmax(differential) - ca.mmin(differential)
    scaled = differential * ((high - low) / spread)
    collective = ca.fmin(ca.fmax(collective, low - ca.mmin(differential)),
                         high - ca.mmax(differential))
    return ca.if_else(spread > high - low, low - ca.mmin(scaled) + scaled,
                      collective + differential)


def map_throttle(frequency: ca.SX | float,
                 coefficients: ca.SX | Sequence[float]) -> ca.SX | ca.DM:
    """Throttle on the throttle map's rising branch that gives ``frequency`` (Hz).

    f = a2 thr^2 + a1 thr + a0 solved for thr: (-a1 + sqrt(D)) / (2 a2), D = a1^2 - 4 a2 (a0 - f);
    1 for f at or above the map's peak (its vertex, 24.53 Hz with the card's map), which the map
    cannot exceed at its supply voltage. Symbols or numbers (then a 1 x 1 DM).
    """
    a2, a1, a0 = coefficients[0], coefficients[1], coefficients[2]
    discriminant = a1 * a1 - 4.0 * a2 * (a0 - frequency)
    rising = (-a1 + ca.sqrt(ca.fmax(discriminant, 0.0))) / (2.0 * a2)
    return ca.if_else(discriminant > 0.0, rising, 1.0)


def throttle_of(frequency: ca.SX, coefficients: ca.SX) -> ca.SX:
    """Inverse of the throttle map (``map_throttle``) in [0, 1], per frequency; 0 for f <= 0."""
    throttle = map_throttle(frequency, coefficients)
    return ca.fmin(ca.fmax(ca.if_else(frequency > 0.0, throttle, 0.0), 0.0), 1.0)
