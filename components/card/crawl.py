"""Ground locomotion: the drive limit, the legs fitted to the crawl speed, the crawl numerics.

docs/robot.md section 5 gives the crawl's facts (5.4 cm/s top speed, "a maximum throttle of half
the hover throttle"), section 8 the side-view model (components/plant/crawl.py,
components/models/crawl_model.py) and section 10 the card's reading of the drive limit and its
calibration of the legs, which the paper leaves open.

Ground-mode drive limit. Read literally on the throttle map, thr = 0.553 / 2 = 0.277 flaps at
4.5 Hz: the modules then shake the body with 22 mN radially (6 % of the weight) and the side
model below does not move at all, against the measured 5.4 cm/s. The ground controller
(docs/robot.md section 4) commands frequencies, f_left = o_d + o_psi: the limit is read as half
the hover flapping frequency, 8.64 Hz, throttle 0.353 on the map. (Half the hover PWM above the
dead zone, thr 0.378, would give 9.9 Hz.) Consequences followed through: the crawl speed is
calibrated at 8.64 Hz and the crawl endurance is that of two modules at 8.64 Hz.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.mass_budget import INERTIA, LEG_MASS, MODULE_HEIGHT
from components.card.quantity import Count, Quantities, Quantity, card_names
from components.card.vehicle import (ARM_ANGLE, ARM_LENGTH, HOVER_FREQUENCY, LEG_HEIGHT, MASS,
                                     REAR_LEG_RAISE, STANDARD_GRAVITY, THROTTLE_MAP)
from components.models.allocation import map_throttle

_SECTION_10 = "docs/robot.md section 10"
GROUND_MAX_FREQUENCY = Quantity(HOVER_FREQUENCY / 2.0, "Hz",
                                "ground-mode drive limit of the left and right modules (8.64)",
                                _SECTION_10 + ": half the hover flapping frequency",
                                valid=ranges.above(0.0, "the top of the ground drive"))
GROUND_MAX_THROTTLE = Quantity(float(map_throttle(GROUND_MAX_FREQUENCY, THROTTLE_MAP)), "1",
                               "throttle at the ground-mode drive limit (0.353)", _SECTION_10)
# Side model (crawl_model.py): half the body per front leg. Pitch inertia from the mass budget,
# Iyy = 8.34e-5 kg.m2: radius of gyration sqrt(Iyy / m) = 4.7 cm (docs/robot.md section 8.1:
# "near 6 cm" was the first study's own layout; the modules far out set it).
CRAWL_ONSET_FREQUENCY = Quantity(7.4, "Hz", "the side model's onset of motion",
                                 "crawl calibration (tests/test_crawl.py)")

# Calibration (the paper gives none of the values below). Fitted together by an evolution
# strategy on the side model (steady runs: 1.5 s settling, 1 s mean, dt 1e-4 s; 14 frequencies a
# candidate): beta, the hip and force heights, the rod diameters, the support sags and the two
# damping ratios, to the targets: 5.4 cm/s at GROUND_MAX_FREQUENCY, 5.4 +- 0.3 cm/s over 0.9-1.0
# of it, no mean speed below -0.05 cm/s anywhere in the range. No speed scale anywhere. Result
# (tests/test_crawl.py, crawl-map): no motion up to 7.4 Hz (the forcing cannot unload the feet:
# |v| < 0.05 cm/s), onset 7.4-7.6 Hz, 5.0-5.8 cm/s over 7.7-8.6 Hz, 5.3 cm/s at 8.64 Hz. The fit
# lands in a lightly damped regime (a rocking resonance near 2 f): the modules' forcing at
# 8.64 Hz is only just enough to break the feet loose (the radial force in the side plane,
# 41 mN, is below the friction of the loaded feet, 48 mN, until the legs resonate).
# Heights above the centre of mass (the module plane is at +3.4 mm, the front feet at -36.6 mm):
# the hips lie inside the bottom bracket (-5.6..+4.4 mm); the force enters 4 mm below the
# bracket's box of the mass budget, at the lower end of the bracket arms holding the supports.
_FIT = "crawl calibration to 5.4 cm/s at the drive limit (docs/robot.md section 10)"
CRAWL_HIP_HEIGHT = Quantity(-5.13e-3, "m", "legs leave the brackets this high", _FIT,
                            valid=ranges.any_real("a signed height above the centre of mass"))
CRAWL_FORCE_HEIGHT = Quantity(-9.95e-3, "m",
                              "module forces (V_R) enter the body this high, at the bracket arms",
                              _FIT,
                              valid=ranges.any_real("a signed height above the centre of mass"))
CRAWL_LEG_INCLINATION = Quantity(math.radians(16.17), "rad",
                                 "beta: front legs tilted backward (foot behind the hip)", _FIT,
                                 valid=ranges.between(-math.pi / 2.0, math.pi / 2.0,
                                                      "a leg leans less than flat",
                                                      low_strict=True, high_strict=True))
# Legs: carbon rods (pultruded, E = 135 GPa) on compliant supports. Across the chord (hip to
# foot) a rod bends as a cantilever, k = 3 E I / l^3, I = pi d^4 / 64; along it the rod is rigid
# and the support gives way: k = static load / support sag. Diameters and sags are fitted.
LEG_ROD_MODULUS = Quantity(135e9, "Pa", "Young's modulus of the leg rods", "pultruded carbon")
FRONT_LEG_ROD_DIAMETER = Quantity(0.3684e-3, "m", "front leg rod diameter",
                                  _FIT + ": k = 10.4 N/m, 2.3x below its buckling load")
REAR_LEG_ROD_DIAMETER = Quantity(0.4414e-3, "m", "rear leg rod diameter", _FIT + ": k = 32.8 N/m")
FRONT_LEG_SUPPORT_SAG = Quantity(0.841e-3, "m", "front leg support sag under W / 3",
                                 _FIT + ": k = 145 N/m")
REAR_LEG_SUPPORT_SAG = Quantity(0.1621e-3, "m", "rear leg support sag under W / 3",
                                _FIT + ": k = 754 N/m")
_FRONT_FOOT_Z = MODULE_HEIGHT - LEG_HEIGHT  # m, front feet below the centre of mass
_FRONT_CHORD = (CRAWL_HIP_HEIGHT - _FRONT_FOOT_Z) / math.cos(CRAWL_LEG_INCLINATION)  # m, 32.7 mm
_REAR_CHORD = CRAWL_HIP_HEIGHT - _FRONT_FOOT_Z - REAR_LEG_RAISE  # m, 28.5 mm


def _rod_bending_stiffness(diameter: float, length: float) -> float:
    """Tip stiffness (N/m) of a clamped carbon rod, 3 E I / l^3."""
    return 3.0 * LEG_ROD_MODULUS * math.pi * diameter ** 4 / 64.0 / length ** 3


_LEG_LOAD = MASS * STANDARD_GRAVITY / 3.0  # N, each leg at rest (feet at the centroid's corners)
_ROD = "cantilever rod, 3 E I / l^3"
_SUPPORT = "static load / support sag"
FRONT_LEG_BENDING_STIFFNESS = Quantity(
    _rod_bending_stiffness(FRONT_LEG_ROD_DIAMETER, _FRONT_CHORD), "N/m", "front leg, across", _ROD,
    valid=ranges.above(0.0, "a leg springs back"))
REAR_LEG_BENDING_STIFFNESS = Quantity(
    _rod_bending_stiffness(REAR_LEG_ROD_DIAMETER, _REAR_CHORD), "N/m", "rear leg, across", _ROD,
    valid=ranges.above(0.0, "a leg springs back"))
FRONT_LEG_AXIAL_STIFFNESS = Quantity(_LEG_LOAD / FRONT_LEG_SUPPORT_SAG, "N/m", "front leg, along",
                                     _SUPPORT, valid=ranges.above(0.0, "a leg springs back"))
REAR_LEG_AXIAL_STIFFNESS = Quantity(_LEG_LOAD / REAR_LEG_SUPPORT_SAG, "N/m", "rear leg, along",
                                    _SUPPORT, valid=ranges.above(0.0, "a leg springs back"))
# Damping ratios (c = 2 zeta sqrt(k N / g) per leg), fitted: low, as in carbon rods and flexure
# supports (loss factors ~1 %); rubber supports would damp the gait out.
LEG_SUPPORT_DAMPING_RATIO = Quantity(0.00473, "1",
                                     "damping ratio along the legs (compliant supports)", _FIT,
                                     valid=ranges.at_least(0.0, "a damping ratio; 0: undamped"))
LEG_ROD_DAMPING_RATIO = Quantity(0.0083, "1", "damping ratio across the legs (carbon rods)", _FIT,
                                 valid=ranges.at_least(0.0, "a damping ratio; 0: undamped"))
# Moving mass at a foot: a clamped rod's equivalent tip mass, 33/140 of the leg's 0.5 g budget.
FRONT_FOOT_MASS = Quantity(33.0 / 140.0 * LEG_MASS, "kg", "moving mass at a front foot",
                           "a clamped rod's equivalent tip mass",
                           valid=ranges.above(0.0, "a moving foot has mass"))
REAR_FOOT_MASS = Quantity(33.0 / 140.0 * LEG_MASS, "kg", "moving mass at the rear foot",
                          "a clamped rod's equivalent tip mass",
                          valid=ranges.above(0.0, "a moving foot has mass"))
CRAWL_FOOT_RADIUS = Quantity(0.5e-3, "m", "foot contact circle", "rod tip with its bead of glue",
                             valid=ranges.above(0.0, "a foot touches the ground with a circle"))
# Planar motion from the two sides (docs/robot.md section 8.5). Feet at (a, +-w/2) and (-b, 0)
# from the centre of mass (a = L cos 60 = b / 2, w = 2 L sin 60), each with the same mean friction
# gradient c along and across (equal loads, W / 3 each). Yaw balance of a steady turn r with
# side speeds v_L, v_R: (w / 2) c (v_R - v_L) = r [c w^2 / 2 + c (2 a^2 + b^2)], and the lateral
# forces cancel (2 a = b: the centre of mass is the feet's centroid), so r = (v_R - v_L) / b_eff
# with b_eff = w + 2 (2 a^2 + b^2) / w = 2 sqrt(3) L = 2 w = 0.28 m: the rear foot's drag halves
# the turn of a two-track vehicle.
CRAWL_YAW_TRACK = Quantity(4.0 * ARM_LENGTH * math.sin(ARM_ANGLE), "m",
                           "b_eff in r = (v_R - v_L) / b_eff", _SECTION_10,
                           valid=ranges.above(0.0, "r = (v_R - v_L) / b_eff divides by it"))
# Lag: the side speeds are means over the last beat, so the planar motion is not resolved
# faster than one beat period at the drive limit.
CRAWL_SPEED_LAG = Quantity(1.0 / GROUND_MAX_FREQUENCY, "s", "tau: first-order lag of v and r",
                           _SECTION_10 + ": one beat at the drive limit, 0.116 s",
                           valid=ranges.TIME_CONSTANT)
# Numerics (docs/robot.md section 8.3): step 1e-4 s (here 2e-4, 1e-4 and 5e-5 s agree within
# ~2 %, the beat mean's own scatter; tests/test_crawl.py); collision slop 1e-5 m; 6 solver
# iterations (6, 10 and 20 give the same speeds to 0.01 cm/s, 4 do not); beat means sampled
# every 5 ms (the same speeds and loads as every 1 ms: 23 samples a beat at the limit), window
# at most 0.5 s.
_NUMERICS = "docs/robot.md section 8.3"
CRAWL_STEP = Quantity(1.0e-4, "s", "pymunk step (at most)", _NUMERICS, valid=ranges.STEP)
CRAWL_SOLVER_ITERATIONS = Count(6, "1", "pymunk solver iterations", _NUMERICS,
                                valid=ranges.at_least(1, "pymunk solves at least once a step"))
CRAWL_COLLISION_SLOP = Quantity(1.0e-5, "m", "pymunk allowed penetration",
                                "docs/robot.md section 8.4",
                                valid=ranges.at_least(0.0, "a penetration depth; 0: none allowed"))
CRAWL_SAMPLE_INTERVAL = Quantity(5.0e-3, "s", "beat-mean sampling", "23 samples a beat",
                                 valid=ranges.above(0.0, "samples follow one another"))
CRAWL_MAX_AVERAGE_WINDOW = Quantity(0.5, "s", "longest beat-mean window (slow or stopped modules)",
                                    "design choice",
                                    valid=ranges.above(0.0, "a mean is over some time"))
# Table mode: grid (f_side, f_back) over [0, GROUND_MAX_FREQUENCY] (0.27 Hz along f_side, to
# resolve the onset), steady runs of the side model; the first build takes ~17 s, then cached.
_TABLE = "docs/robot.md section 8.6"
CRAWL_TABLE_POINTS = Quantities((33, 5), "1", "table grid points: f_side, f_back", _TABLE,
                                valid=ranges.at_least(2, "points per axis: a table spans its axis"))
CRAWL_TABLE_SETTLE = Quantity(1.5, "s", "table runs: settling", _TABLE, valid=ranges.DURATION)
CRAWL_TABLE_AVERAGE = Quantity(1.0, "s", "table runs: averaging", _TABLE,
                               valid=ranges.above(0.0, "a mean is over some time"))

__all__ = card_names(globals())
