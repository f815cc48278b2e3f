"""Differential flatness of the flight: the body rates a reference jerk asks for.

Written once for the SE(3) controller (its w_des, on CasADi symbols) and the trajectory
feasibility check (on arrays of samples). A vector is passed as its three components, each a
scalar (a float or a CasADi symbol) or an array with one value per sample, so the same
expression serves both.
"""
from __future__ import annotations

from typing import Any, Sequence

Components = Sequence[Any]  # (x, y, z): floats, CasADi scalars or arrays of samples


def _dot(a: Components, b: Components) -> Any:
    """a . b, component by component."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def rates_from_jerk(x_b: Components, y_b: Components, z_b: Components, jerk: Components,
                    thrust: Any, mass: Any) -> tuple[list[Any], Any, Any]:
    """h_w and the body rates p, q that the jerk j asks for at thrust u1, the body axes X_B, Y_B,
    Z_B given in W (docs/robot.md section 4)::

        h_w = m / u1 (j - (Z_B . j) Z_B) ,  p = -h_w . Y_B ,  q = h_w . X_B
    """
    along = _dot(z_b, jerk)  # Z_B . j
    h_w = [mass / thrust * (jerk[i] - along * z_b[i]) for i in range(3)]
    return h_w, -_dot(h_w, y_b), _dot(h_w, x_b)
