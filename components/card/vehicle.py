"""The robot's measured facts and the layout the card builds on them.

The facts are the prototype's (docs/robot.md section 1: mass, modules, lift, throttle map, loop
rates; sections 3 and 5: top flight and crawl speeds). The layout (wing, arm, legs) is the
card's choice where the paper gives none (docs/robot.md section 10). The lift line and the
hover point follow from the facts in a line each. Heights here are above the module plane (the
plane of the three module centres); ``mass_budget`` moves every point into the body frame B
(origin at the centre of mass).

Frames: world W with Z up; body B with Z_B up through the lift, X_B towards the back module
(docs/robot.md section 2).
"""
from __future__ import annotations

import math

from components import ranges
from components.models.contact_points import module_directions
from components.card.quantity import Count, Quantities, Quantity, card_names
from components.models.allocation import map_throttle

STANDARD_GRAVITY = Quantity(9.80665, "m/s2", "g, gravitational acceleration",
                            "standard gravity (docs/robot.md section 10)",
                            valid=ranges.at_least(0.0, "gravity pulls down, along -Z_W; 0: "
                                                       "weightless"))
GRAM_FORCE = Quantity(STANDARD_GRAVITY / 1000.0, "N", "one gram-force",
                      "standard gravity (docs/robot.md section 10)")

# ----- vehicle (docs/robot.md section 1) ------------------------------------------------------
MASS = Quantity(0.0374, "kg", "m, total mass", "docs/robot.md section 1: 37.4 g",
                valid=ranges.above(0.0, "a body has mass"))
MODULE_COUNT = Count(3, "1", "flapping-wing modules: back (f1), left (f2), right (f3)",
                     "docs/robot.md section 1: 120 deg apart")
ARM_ANGLE = Quantity(math.radians(60.0), "rad", "a, the left arm from +X_B",
                     "docs/robot.md section 2: equal frequencies give no pitch torque",
                     valid=ranges.between(0.0, math.pi, "the side arms stand off X_B: at 0 or pi "
                                                        "the allocation is singular",
                                                        low_strict=True, high_strict=True))
STROKE_AMPLITUDE = Quantity(math.radians(130.0), "rad", "flapping stroke amplitude",
                            "docs/robot.md section 1")
GEAR_RATIO = Quantity(25.4, "1", "motor turns per crank turn",
                      "docs/robot.md section 1: two-stage gears 1:25.4",
                      valid=ranges.above(0.0, "the gears turn the crank with the motor"))

# ----- lift (docs/robot.md section 1) ---------------------------------------------------------
MAX_FREQUENCY = Quantity(25.1, "Hz", "a module's maximum flapping frequency",
                         "docs/robot.md section 1",
                         valid=ranges.above(0.0, "the top of the commands to a module that flaps"))
MAX_LIFT = Quantity(18.1 * GRAM_FORCE, "N", "a module's maximum cycle-mean lift",
                    "docs/robot.md section 1: 18.1 gf = 0.1775 N")
# k_F from the max point (the paper's K_F = 0.0195 has no consistent SI unit):
# 0.1775 N / 25.1 Hz = 7.07e-3 N/Hz
LIFT_PER_HZ = Quantity(MAX_LIFT / MAX_FREQUENCY, "N/Hz",
                       "k_F: cycle-mean lift per flapping frequency",
                       "docs/robot.md section 10: the max point",
                       valid=ranges.above(0.0, "the wings lift as they flap; the mixer divides "
                                               "by it"))
# throttle -> frequency at constant supply voltage: f = -41.56 thr^2 + 80.69 thr - 14.64
THROTTLE_MAP = Quantities((-41.56, 80.69, -14.64), "Hz",
                          "coefficients of thr^2, thr, 1 of the throttle map f(thr)",
                          "docs/robot.md section 1",
                          valid=ranges.any_real("coefficients of a polynomial"))
THROTTLE_MAP_ZERO = Quantity(float(map_throttle(0.0, THROTTLE_MAP)), "1",
                             "throttle below which the map gives no flapping (0.2026)",
                             "docs/robot.md section 1: zero below thr ~0.203")
MIN_FREQUENCY = Quantity(0.0, "Hz", "lowest frequency command: a module at rest", "definition",
                         valid=ranges.at_least(0.0, "a module flaps one way; 0: at rest"))
# hover: each module carries a third of the weight, 0.1223 N = 12.47 gf, at 17.29 Hz and
# throttle 0.553 on the map (docs/robot.md section 1's checks: ~12.5 gf, ~17.3 Hz, ~0.55)
HOVER_LIFT = Quantity(MASS * STANDARD_GRAVITY / MODULE_COUNT, "N",
                      "a module's lift at hover, a third of the weight", "docs/robot.md section 10")
HOVER_FREQUENCY = Quantity(HOVER_LIFT / LIFT_PER_HZ, "Hz", "flapping frequency at hover",
                           "docs/robot.md section 10: 17.29 Hz")
HOVER_THROTTLE = Quantity(float(map_throttle(HOVER_FREQUENCY, THROTTLE_MAP)), "1",
                          "throttle at hover on the map", "docs/robot.md section 10: 0.553")
FULL_LIFT = Quantity(MODULE_COUNT * MAX_LIFT, "N", "lift of the three modules at full lift",
                     "docs/robot.md section 1: 54.2 gf", valid=ranges.LIMIT)

# ----- loop rates (docs/robot.md section 1) ---------------------------------------------------
CONTROL_RATE = Quantity(100.0, "Hz", "control loop rate", "docs/robot.md section 1")
SENSOR_RATE = Quantity(200.0, "Hz", "sensor sampling rate", "docs/robot.md section 1")

# ----- top speeds (docs/robot.md sections 3, 5) -----------------------------------------------
MAX_LEVEL_SPEED = Quantity(5.5, "m/s", "maximum level flight speed, the drag model's target",
                           "docs/robot.md section 3")
MAX_CRAWL_SPEED = Quantity(0.054, "m/s", "top crawl speed", "docs/robot.md section 5: 5.4 cm/s")

# ----- geometry (docs/robot.md sections 1, 2, 5) ----------------------------------------------
WING_SPAN = Quantity(0.140, "m", "tip to tip of one module's wing pair",
                     "docs/robot.md section 1: DelFly II Wing8436 based")
WING_ASPECT_RATIO = Quantity(1.75, "1", "of one wing: its length span/2 over its mean chord",
                             "docs/robot.md section 1")
WING_CHORD = Quantity(WING_SPAN / 2.0 / WING_ASPECT_RATIO, "m", "mean wing chord, 40 mm",
                      "docs/robot.md section 1: span and aspect ratio")
MODULE_SPACING = Quantity(math.radians(120.0), "rad", "angle between adjacent modules",
                          "docs/robot.md section 1: annular layout")
# Arm L: adjacent module centres sit 2 L sin(120 deg / 2) = L sqrt(3) apart; each wing pair sweeps
# a disc of radius span/2 about its module centre, and adjacent discs just clear when
# L sqrt(3) = span: L = 140 mm / sqrt(3) = 80.8 mm (the most compact layout without wing clash).
ARM_LENGTH = Quantity(WING_SPAN / (2.0 * math.sin(MODULE_SPACING / 2.0)), "m",
                      "L, module centre to centre of mass",
                      "docs/robot.md section 10: adjacent wing discs just clear",
                      valid=ranges.above(0.0, "the modules sit out on their arms; at 0 the "
                                              "feet meet"))
# Module directions from +X_B (docs/robot.md section 2): back f1 at (+L, 0), left f2 at
# (-L cos a, -L sin a), right f3 at (-L cos a, +L sin a).
MODULE_DIRECTIONS = Quantities(module_directions(ARM_ANGLE), "rad",
                               "directions of the back, left, right arms from +X_B",
                               "docs/robot.md section 2")
MODULE_TIP_OFFSET = Quantity(0.010, "m",
                             "module body (gearbox, crank) past its centre along the arm",
                             "assumed",
                             valid=ranges.at_least(0.0, "the module body reaches out past "
                                                        "its centre"))
# Legs hang from the bottom brackets under the modules: the two curved front legs under the left
# and right modules, the rear leg under the back module, raised by dH (docs/robot.md section 5).
FOOT_RADIUS = Quantity(ARM_LENGTH, "m", "feet from the centre, under the module centres",
                       "docs/robot.md section 5: legs under the bottom brackets")
LEG_HEIGHT = Quantity(0.040, "m", "front feet below the module plane",
                      "assumed: clears one mean wing chord",
                      valid=ranges.above(0.0, "the feet hang below the module plane"))
REAR_LEG_RAISE = Quantity(0.003, "m", "dH: rear foot above the front feet",
                          "assumed (docs/robot.md section 10): the resting body tilts ~1.4 deg",
                          valid=ranges.any_real("a signed height: the rear foot above (+) or below "
                                                "the front feet"))

__all__ = card_names(globals())
