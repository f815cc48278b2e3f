"""The airframe's drag and ground contact, derived from the vehicle's facts.

Drag D = -c_D (v - wind), linear in airspeed (flapping wings: flapping counter-force), is
calibrated to the max level speed (docs/robot.md section 3): at the max tilt that holds altitude
at full lift, T cos(theta) = m g, so the horizontal thrust sqrt(T^2 - (m g)^2) equals c_D v_max.
With T = 3 x 0.1775 = 0.5325 N and m g = 0.3668 N: theta = 46.5 deg, horizontal thrust
0.386 N, c_D = 0.386 N / 5.5 m/s = 0.0702 N.s/m (time constant m / c_D = 0.53 s).

Ground contact at each foot and module tip: a Kelvin-Voigt normal force while below z = 0 plus
LuGre friction (components/models/rigid_body.py): a bristle spring sigma_0 and damper sigma_1
that stick until mu N and slide with Coulomb's mu N beyond it.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.quantity import Quantity, card_names
from components.card.vehicle import FULL_LIFT, MASS, MAX_LEVEL_SPEED, STANDARD_GRAVITY

DRAG_COEFFICIENT = Quantity(
    math.sqrt(FULL_LIFT ** 2 - (MASS * STANDARD_GRAVITY) ** 2) / MAX_LEVEL_SPEED, "N.s/m",
    "c_D: linear drag per airspeed", "docs/robot.md section 3: 5.5 m/s max level speed",
    valid=ranges.at_least(0.0, "drag opposes the airspeed; 0: none"))

CONTACT_SINK = Quantity(1.0e-3, "m", "static sink of each foot resting on three feet",
                        "design choice")
CONTACT_STIFFNESS = Quantity(MASS * STANDARD_GRAVITY / (3.0 * CONTACT_SINK), "N/m",
                             "ground stiffness per contact point (122)", "the contact sink",
                             valid=ranges.above(0.0, "the ground holds the feet up; the resting "
                                                     "sink divides by it"))
# critical damping of the vertical bounce on three feet, m z'' = -3 k z - 3 c z' with zeta = 1:
# c = 2 sqrt(3 k m) / 3 = 2.47 N.s/m per point (natural frequency sqrt(3 k / m) = 99 rad/s)
CONTACT_DAMPING = Quantity(2.0 * math.sqrt(CONTACT_STIFFNESS * MASS / 3.0), "N.s/m",
                           "ground damping per contact point",
                           "critical damping of the bounce on three feet",
                           valid=ranges.at_least(0.0, "damping takes energy out; 0: none"))
FRICTION_COEFFICIENT = Quantity(0.4, "1", "Coulomb friction mu of a foot on the ground",
                                "dry carbon leg tip on a table or floor: typically 0.3-0.5",
                                valid=ranges.at_least(0.0, "friction opposes sliding; 0: none"))
# Bristles: the tangential stiffness and damping of a sticking foot are the normal ones (the leg
# tip sinks and shears the same small patch): on three feet the body sways 99 rad/s in the plane
# and 122 rad/s in yaw (3 sigma_0 L^2 / Izz), critically damped, and holds a sub-friction force
# F with a deflection F / (3 sigma_0) (2.6 mN: 7 um) and no slip. (A regularised Coulomb law,
# mu N s / sqrt(s^2 + v_eps^2), creeps at v_eps F / (mu N): with v_eps = 1 cm/s, 0.02-0.04 cm/s
# backward under the tilted lift of the ground gait, which docs/robot.md section 5 says never
# happens.) r_max: the fastest bristle rate the RK4 step resolves, 2 / AIRFRAME_STEP (RK4's
# real-axis limit is 2.78 / h).
BRISTLE_STIFFNESS = Quantity(CONTACT_STIFFNESS, "N/m",
                             "LuGre sigma_0: tangential stiffness of a sticking contact",
                             "the normal contact stiffness",
                             valid=ranges.above(0.0, "a sticking contact holds on a spring; the "
                                                     "bristle rate divides by it"))
BRISTLE_DAMPING = Quantity(CONTACT_DAMPING, "N.s/m",
                           "LuGre sigma_1: tangential damping of a sticking contact",
                           "the normal contact damping",
                           valid=ranges.at_least(0.0, "damping takes energy out; 0: none"))
AIRFRAME_STEP = Quantity(1.0e-3, "s", "fixed RK4 step of the airframe (1 kHz)", "design choice",
                         valid=ranges.STEP)
BRISTLE_MAX_RATE = Quantity(2.0 / AIRFRAME_STEP, "1/s",
                            "r_max: fastest bristle rate (as the RK4 step resolves)",
                            "the RK4 step's stability",
                            valid=ranges.above(0.0, "a bristle relaxes at a finite rate"))

__all__ = card_names(globals())
