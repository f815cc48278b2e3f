"""The mass budget: the robot's parts, their inertias, and the points placed from them.

A budget of uniform boxes summing to the measured 37.4 g (docs/robot.md sections 1 and 10;
the roll-plane study's ~8e-5 kg.m2 of roll inertia, section 9.2, checks it). Each item is a box
repeated at the given directions: (what, mass kg each, directions rad, radius m, height m above
the module plane, box edges m: radial, tangential, vertical). Its mass properties (parallel-axis
theorem) give the inertia tensor and the centre of mass, which sets where the module plane, the
feet and the module tips sit in the body frame B.
"""
from __future__ import annotations

import math

from components import ranges
from components.models.contact_points import ring
from components.card.quantity import Count, Quantities, Quantity, card_names
from components.card.vehicle import (ARM_LENGTH, FOOT_RADIUS, LEG_HEIGHT, MODULE_DIRECTIONS,
                                     MODULE_TIP_OFFSET, REAR_LEG_RAISE, WING_CHORD, WING_SPAN)

WING_PAIR_MASS = Quantity(0.7e-3, "kg", "one module's wing pair",
                          "mass budget: 5 um polyester film, carbon stiffeners")
LEG_MASS = Quantity(0.5e-3, "kg", "one leg (front legs each, the rear leg)",
                    "mass budget: carbon rod")
_HUB = (0.0,)
MASS_BUDGET = (
    ("module drive: coreless motor 2.5 g, two-stage gears and double crank-rocker 1.7 g",
     4.2e-3, MODULE_DIRECTIONS, ARM_LENGTH, 0.0, (0.012, 0.012, 0.030)),
    ("module wing pair at mid-stroke: 5 um polyester film, carbon stiffeners",
     WING_PAIR_MASS, MODULE_DIRECTIONS, ARM_LENGTH, 0.004, (WING_CHORD, WING_SPAN, 0.0)),
    ("module frame and bottom bracket with sliding slots",
     2.3e-3, MODULE_DIRECTIONS, ARM_LENGTH, -0.004, (0.020, 0.020, 0.010)),
    ("battery: 380 mAh 1S LiPo pouch, 35 x 20 x 6 mm (cells of this size weigh 9-10 g)",
     9.5e-3, _HUB, 0.0, -0.010, (0.035, 0.020, 0.006)),
    ("avionics: STM32 board, MPU6500, SPL06, optical flow, Bluetooth, SBUS receiver",
     2.6e-3, _HUB, 0.0, 0.006, (0.030, 0.025, 0.003)),
    ("frame: carbon arms from the hub to the modules",
     0.6e-3, MODULE_DIRECTIONS, ARM_LENGTH / 2.0, 0.0, (ARM_LENGTH, 0.003, 0.003)),
    ("wiring and connectors", 0.4e-3, _HUB, 0.0, 0.0, (0.010, 0.010, 0.010)),
    ("front legs: curved elastic carbon rods", LEG_MASS, MODULE_DIRECTIONS[1:], FOOT_RADIUS,
     -LEG_HEIGHT / 2.0, (0.002, 0.002, LEG_HEIGHT)),
    ("rear leg: carbon rod, raised by dH", LEG_MASS, MODULE_DIRECTIONS[:1], FOOT_RADIUS,
     -(LEG_HEIGHT - REAR_LEG_RAISE) / 2.0, (0.002, 0.002, LEG_HEIGHT - REAR_LEG_RAISE)),
)
# 3 x 7.2 g = 21.6 g of modules; battery 9.5, avionics 2.6, frame 1.8, wiring 0.4, legs 1.5: 37.4 g
MODULE_ITEMS = Count(3, "1", "the first items of MASS_BUDGET, which make up the modules",
                     "mass budget")


def _box_inertia(mass: float, direction: float, edges: tuple) -> list[list[float]]:
    """Inertia of a uniform box about its centre, its radial edge turned by direction from X_B."""
    radial, tangential, vertical = edges
    i_r = mass * (tangential ** 2 + vertical ** 2) / 12.0
    i_t = mass * (radial ** 2 + vertical ** 2) / 12.0
    i_z = mass * (radial ** 2 + tangential ** 2) / 12.0
    c, s = math.cos(direction), math.sin(direction)
    i_xy = (i_r - i_t) * c * s
    return [[i_r * c * c + i_t * s * s, i_xy, 0.0], [i_xy, i_r * s * s + i_t * c * c, 0.0],
            [0.0, 0.0, i_z]]


def _budget_parts(budget: tuple) -> list[tuple]:
    """(mass, position above the module plane, own inertia) of every single part."""
    return [(mass, ring(radius, height, (d,)), _box_inertia(mass, d, edges))
            for _, mass, directions, radius, height, edges in budget for d in directions]


def mass_properties(budget: tuple, about: tuple | None = None) -> tuple[float, tuple, tuple]:
    """Mass, centre of mass and inertia tensor (row-major, about ``about``, default the centre)."""
    parts = _budget_parts(budget)
    mass = sum(m for m, _, _ in parts)
    centre = tuple(sum(m * r[k] for m, r, _ in parts) / mass for k in range(3))
    origin = about or centre
    inertia = [[0.0] * 3 for _ in range(3)]
    for m, r, own in parts:
        d = [r[k] - origin[k] for k in range(3)]
        for i in range(3):
            for j in range(3):  # parallel-axis theorem: own + m (|d|^2 delta_ij - d_i d_j)
                inertia[i][j] += own[i][j] + m * ((d[0] ** 2 + d[1] ** 2 + d[2] ** 2) * (i == j)
                                                  - d[i] * d[j])
    return mass, centre, tuple(v for row in inertia for v in row)


_BUDGET_MASS, _CENTRE_OF_MASS, _INERTIA = mass_properties(MASS_BUDGET)
BUDGET_MASS = Quantity(_BUDGET_MASS, "kg", "sum of the mass budget (the measured 37.4 g)",
                       "mass budget")
# Ixx = 8.27e-5, Iyy = 8.34e-5 kg.m2 (docs/robot.md section 9.2: ~8e-5), 89-90 % from the
# modules; Izz = 1.61e-4 kg.m2; Ixz = -6e-8 kg.m2 from the raised rear leg.
INERTIA = Quantities(_INERTIA, "kg.m2",
                     "inertia tensor about the centre of mass in B, row-major", "mass budget",
                     valid=ranges.any_real("elements of a tensor checked whole: symmetric, "
                                           "positive definite, a body's principal moments"))
INERTIA_DIAGONAL = Quantities(_INERTIA[::4], "kg.m2", "J: Ixx, Iyy, Izz of the inertia tensor",
                              "mass budget",
                              valid=ranges.above(0.0, "a body's principal moments of inertia "
                                                      "are positive"))
CENTRE_OF_MASS_HEIGHT = Quantity(_CENTRE_OF_MASS[2], "m",
                                 "centre of mass above the module plane (-3.4 mm)",
                                 "mass budget: the battery and the legs hang low")
MODULE_HEIGHT = Quantity(-CENTRE_OF_MASS_HEIGHT, "m", "module plane above the centre of mass",
                         "mass budget",
                         valid=ranges.any_real("a signed height above the centre of mass"))
FOOT_POINTS = Quantities(
    ring(FOOT_RADIUS, MODULE_HEIGHT - LEG_HEIGHT, MODULE_DIRECTIONS[1:])
    + ring(FOOT_RADIUS, MODULE_HEIGHT - LEG_HEIGHT + REAR_LEG_RAISE, MODULE_DIRECTIONS[:1]),
    "m", "feet in B, (x, y, z) of left front, right front, rear",
    "mass budget and the leg layout (docs/robot.md section 5)")
TIP_POINTS = Quantities(ring(ARM_LENGTH + MODULE_TIP_OFFSET, MODULE_HEIGHT, MODULE_DIRECTIONS),
                        "m", "module tips in B, (x, y, z) of back, left, right",
                        "mass budget and the module layout (docs/robot.md section 2)")

__all__ = card_names(globals())
