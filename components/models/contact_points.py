"""Where the body touches the ground: the feet under the modules and the module tips, in B.

The arms point from +X_B in the directions 0 (back), pi + a (left) and pi - a (right)
(docs/robot.md section 2). The legs hang from the bottom brackets under the module centres
(docs/robot.md section 5): the two front legs under the left and right modules reach
``leg_height`` below the module plane, the rear leg under the back module is raised by dH
(``rear_leg_raise``). The module tips lie in the module plane ``tip_offset`` past the module
centres along the arms. Every point follows the arm and leg geometry, so a changed arm or leg
moves them with it; the robot card derives its mass budget's rings with the same ``ring``.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

from components.models.frames import maths_of


def module_directions(arm_angle: float) -> tuple[float, float, float]:
    """Directions of the back, left and right arms from +X_B (rad)."""
    return (0.0, math.pi + arm_angle, math.pi - arm_angle)


def ring(radius: Any, height: Any, directions: Sequence[Any]) -> tuple[Any, ...]:
    """Points (x, y, z flattened) at ``radius`` and ``height`` in B, one per direction (floats,
    or CasADi symbols for a compiled law)."""
    return tuple(v for d in directions
                 for v in (radius * maths_of(radius, d).cos(d),
                           radius * maths_of(radius, d).sin(d), height))


def foot_positions(arm_length: float, arm_angle: float, module_height: float,
                   leg_height: float, rear_leg_raise: float) -> tuple[float, ...]:
    """(x, y, z) of the left front, right front and rear feet in B (m), flattened."""
    back, left, right = module_directions(arm_angle)
    front_height = module_height - leg_height
    return (ring(arm_length, front_height, (left, right))
            + ring(arm_length, front_height + rear_leg_raise, (back,)))


def tip_positions(arm_length: float, arm_angle: float, module_height: float,
                  tip_offset: float) -> tuple[float, ...]:
    """(x, y, z) of the back, left and right module tips in B (m), flattened."""
    return ring(arm_length + tip_offset, module_height, module_directions(arm_angle))
