"""Self-righting: the striking wings, the roll-plane numerics, the hand-over and the righting
controller's choices (docs/robot.md sections 4 and 9; components/plant/righting.py,
components/control/righting.py).

The paper gives no value for any of these. The wing's compliance and tip mass follow from its
spar and the mass budget; the thresholds and the drive are design choices derived from the
robot's own geometry, each next to its value. None of them is fitted to a righting time: the
righting time is a prediction of the model (docs/robot.md section 10 gives its figures).
"""
from __future__ import annotations

import math

from components import ranges
from components.card.crawl import LEG_ROD_DAMPING_RATIO, LEG_ROD_MODULUS
from components.card.mass_budget import INERTIA, MODULE_HEIGHT, WING_PAIR_MASS
from components.card.motor import WING_LENGTH
from components.card.quantity import Count, Quantities, Quantity, card_names
from components.card.supervisor import TIPOVER_ANGLE
from components.card.vehicle import (ARM_LENGTH, HOVER_FREQUENCY, LEG_HEIGHT, MASS,
                                     MODULE_SPACING, STANDARD_GRAVITY)

# ----- the striking wing (components/models/righting_model.py) -------------------------------
# The stroke plane: the wing pair's box of the mass budget sits 4 mm above the module plane.
WING_STROKE_HEIGHT = Quantity(MODULE_HEIGHT + 0.004, "m", "stroke plane above the centre of mass",
                              "mass budget: the wing pair 4 mm above the module plane",
                              valid=ranges.any_real("a signed height above the centre of mass"))
# A wing pressed on the ground along its stroke bends its leading-edge spar as a cantilever from
# the hinge: k = 3 E I / l^3, I = pi d^4 / 64, a 1 mm pultruded carbon rod (DelFly-type wings
# carry a leading-edge rod of about this size; assumed) over the 70 mm wing: 58 N/m.
WING_SPAR_DIAMETER = Quantity(1.0e-3, "m", "leading-edge spar rod of a wing",
                              "assumed: a DelFly-type wing's carbon leading-edge rod")
WING_TIP_STIFFNESS = Quantity(3.0 * LEG_ROD_MODULUS * math.pi * WING_SPAR_DIAMETER ** 4 / 64.0
                              / WING_LENGTH ** 3, "N/m",
                              "a wing's stiffness along its stroke at the tip (58)",
                              "cantilever spar, 3 E I / l^3",
                              valid=ranges.above(0.0, "a wing springs back"))
# Moving mass at the tip: a clamped rod's equivalent tip mass, 33/140 of one wing (half a pair).
WING_TIP_MASS = Quantity(33.0 / 140.0 * WING_PAIR_MASS / 2.0, "kg",
                         "a striking wing's moving mass at its tip (0.08 g)",
                         "a clamped rod's equivalent tip mass",
                         valid=ranges.above(0.0, "a moving tip has mass"))
# Damping c = 2 zeta sqrt(k m_tip) with the carbon rods' ratio of the legs (the least damping
# the spar can have: the film's air damping adds to it).
WING_TIP_DAMPING = Quantity(2.0 * LEG_ROD_DAMPING_RATIO * math.sqrt(WING_TIP_STIFFNESS
                                                                    * WING_TIP_MASS),
                            "N.s/m", "a wing's damping along its stroke at the tip",
                            "the carbon rods' damping ratio (crawl calibration)",
                            valid=ranges.at_least(0.0, "damping takes energy out; 0: none"))
WING_TIP_RADIUS = Quantity(0.5e-3, "m", "contact circle of a wing tip on the ground",
                           "the spar's tip: half its 1 mm rod",
                           valid=ranges.above(0.0, "a tip touches the ground with a circle"))

# ----- roll-plane numerics (docs/robot.md section 9.3) -----------------------------------------
RIGHTING_STEP = Quantity(1.0e-4, "s", "pymunk step of the roll-plane model",
                         "docs/robot.md section 9.3: 2e-4 to 2.5e-5 s agree", valid=ranges.STEP)
RIGHTING_SOLVER_ITERATIONS = Count(10, "1", "pymunk solver iterations of the roll-plane model",
                                   "docs/robot.md section 8.3: 10 were enough",
                                   valid=ranges.at_least(1, "the solver iterates at least once"))
RIGHTING_COLLISION_SLOP = Quantity(1.0e-5, "m", "pymunk collision slop of the roll-plane model",
                                   "docs/robot.md section 8.4: near 1e-5 m",
                                   valid=ranges.at_least(0.0, "an allowed overlap"))
# The module drive stands 30 mm tall, centred on the module plane (the mass budget's box): its
# top outer corner keeps a body lying on its side from rolling over its module tips onto its
# back (their height above the centre of mass is only 3.4 mm).
MODULE_TOP_HEIGHT = Quantity(MODULE_HEIGHT + 0.015, "m",
                             "top of the module drives above the centre of mass",
                             "mass budget: the drive's 30 mm box centred on the module plane",
                             valid=ranges.any_real("a signed height above the centre of mass"))
RIGHTING_CONTACT_RADIUS = Quantity(0.5e-3, "m", "contact circle of a foot or module tip",
                                   "as the crawl's feet (rod tip with its bead of glue)",
                                   valid=ranges.above(0.0, "a contact is a small circle"))

# ----- hand-over (docs/robot.md section 9.4) ---------------------------------------------------
HANDIN_TILT = Quantity(TIPOVER_ANGLE, "rad", "tilt from upright beyond which the body on the "
                       "ground is handed to the roll plane", "the supervisor's tip-over angle",
                       valid=ranges.between(0.0, math.pi, "a tilt from upright"))
# An edge's two modules touch the ground 140 mm apart along the axis; an axis tilted 20 deg
# lifts one end 48 mm, more than the 45 mm the lower modules stand out: the body then rests on
# one module (a corner), which no roll about an edge describes.
HANDIN_MAX_AXIS_TILT = Quantity(math.radians(20.0), "rad",
                                "largest tilt of the tipping axis from horizontal at hand-in",
                                "an axis tilted more rests the body on a corner",
                                valid=ranges.between(0.0, math.pi / 2.0, "a tilt of an axis"))
UPRIGHT_TOLERANCE = Quantity(math.radians(10.0), "rad",
                             "upright within this tilt with its feet down: righted",
                             "docs/robot.md section 9.4",
                             valid=ranges.between(0.0, math.pi / 2.0, "a tilt from upright"))

# ----- the righting controller (components/control/righting.py) --------------------------------
# The tipping geometry the controller plans with: the pivot is the lower front foot, at
# (u, w) = (L cos 60 deg, module plane - leg height) in the roll plane (docs/robot.md 9.1).
RIGHTING_PIVOT = Quantities((ARM_LENGTH * math.cos(MODULE_SPACING / 2.0), MODULE_HEIGHT - LEG_HEIGHT),
                            "m", "(u, w) of the foot the body tips over in the roll plane",
                            "the leg layout (docs/robot.md section 9.1)",
                            valid=ranges.any_real("coordinates in the roll plane"))
STATIC_TIPPING_ANGLE = Quantity(math.atan2(RIGHTING_PIVOT[0], -RIGHTING_PIVOT[1]), "rad",
                                "tilt from upright at which the centre of mass passes over the "
                                "feet's edge (47.8 deg): beyond it the body falls onto its side",
                                "atan(P_u / |P_w|) of the pivot foot (docs/robot.md section 9.1)",
                                valid=ranges.between(0.0, math.pi / 2.0, "a tilt from upright"))
FAR_PIVOT = Quantities((-ARM_LENGTH, MODULE_HEIGHT - LEG_HEIGHT), "m",
                       "(u, w) of the far foot in the roll plane", "the leg layout",
                       valid=ranges.any_real("coordinates in the roll plane"))
ROLL_INERTIA = Quantity((INERTIA[0] + INERTIA[4]) / 2.0, "kg.m2",
                        "inertia about a tipping axis (any horizontal axis of B: Ixx ~ Iyy)",
                        "mass budget: (Ixx + Iyy) / 2",
                        valid=ranges.above(0.0, "a body's moment of inertia is positive"))


def _barrier(pivot: tuple[float, float], start: float) -> float:
    """m g (|P| - h(beta)) from plane angle ``start`` over pivot P (J)."""
    u, w = pivot
    height = -(u * math.sin(start) + w * math.cos(start))
    return MASS * STANDARD_GRAVITY * (math.hypot(u, w) - height)


# Energy margin. Cut at E_roll >= (1 + M) E_barrier: the body crosses the tipping point with
# M E_barrier to spare, falls onto its feet gaining m g (|P| - |w_P|) = 6.6 mJ and meets the
# far barrier, m g (|P_far| - |w_P|) = 19 mJ, with at most 6.6 mJ + M x 5.2 mJ (lying flat on
# its side). M = 1/2 keeps that under half the far barrier (9.2 mJ): the other half is the margin
# for the body's own speed and the wings still turning after the cut.
_LYING = -math.pi / 2.0
RIGHTING_ENERGY_MARGIN = Quantity(0.5, "1", "M: cut power at roll energy (1 + M) x barrier",
                                  "the landing's energy under half the far barrier",
                                  valid=ranges.at_least(0.0, "a margin over the barrier"))
NEAR_BARRIER = Quantity(_barrier(RIGHTING_PIVOT, _LYING), "J",
                        "barrier from lying flat on its side (beta = -90 deg) to the tipping point (5.2 mJ)",
                        "the tipping geometry")
FAR_BARRIER = Quantity(_barrier(FAR_PIVOT, 0.0), "J",
                       "barrier from upright over the far foot (19 mJ)", "the tipping geometry")
# The drive: the modules' working point, the hover frequency (throttle 0.55), neither the
# gentle ground drive nor full power; not chosen for a righting time.
RIGHTING_DRIVE_FREQUENCY = Quantity(HOVER_FREQUENCY, "Hz",
                                    "frequency command of the two modules on the ground",
                                    "the modules' working point, the hover frequency",
                                    valid=ranges.above(0.0, "a driven module flaps"))
# Retry: after a cut, at rest on its side again. The roll rate of a strike is several rad/s;
# 0.3 rad/s is far above the gyro's noise (0.01 rad/s) and held for 0.15 s, longer than the
# bounce of the body on its contacts (63 ms, the supervisor card).
RIGHTING_REST_RATE = Quantity(0.3, "rad/s", "roll rate under which the body is at rest",
                              "far above the gyro noise, far below a strike's rate",
                              valid=ranges.above(0.0, "a rate"))
RIGHTING_REST_TIME = Quantity(0.15, "s", "at rest this long before the next attempt",
                              "longer than the contact bounce", valid=ranges.DURATION)
# An attempt that has not reached its cut after 2 s (35 strokes at the drive) is stuck: a
# stalled wing that cannot lift the body. Power off, rest, try again.
RIGHTING_ATTEMPT_TIME = Quantity(2.0, "s", "longest powered time of one attempt",
                                 "35 strokes at the drive frequency",
                                 valid=ranges.above(0.0, "an attempt lasts"))

__all__ = card_names(globals())
