"""The hand-built robot's departures from its drawing, and how large each may be.

The defaults are the ideal robot (identical modules, the centre of mass where the mass budget
puts it, the IMU square on the body): every figure of the card holds with them. The
``*_TOLERANCE`` values are the half-ranges a build may take, each with its source; the hover
build-spread study (``scenarios/sweeps/hover_build_spread.yaml``, docs/robot.md section 11)
samples them. The assembly imbalance's yaw torque, the vibration amplitudes and the arm angle
are card values of their own concerns (``disturbances``, ``motor``, ``vehicle``).
"""
from __future__ import annotations

import math

from components import ranges
from components.card.mass_budget import MASS_BUDGET
from components.card.quantity import Quantities, Quantity, card_names
from components.card.vehicle import ARM_LENGTH, MASS

_FACTOR = ranges.above(0.0, "a factor on a module's nominal figure")


def _budget_mass(item: str) -> float:
    """The mass of the mass budget's item whose description starts with ``item``."""
    return next(mass for description, mass, *_ in MASS_BUDGET if description.startswith(item))


MODULE_LIFT_FACTOR = Quantities((1.0, 1.0, 1.0), "1",
                                "each module's lift per hertz over k_F (back, left, right)",
                                "ideal robot: three identical modules (docs/robot.md section 1)",
                                _FACTOR)
MOTOR_CONSTANT_FACTOR = Quantities((1.0, 1.0, 1.0), "1",
                                   "each module's motor constant k_e = k_t over the card's",
                                   "ideal robot: three identical motors", _FACTOR)
COM_OFFSET = Quantities((0.0, 0.0, 0.0), "m",
                        "centre of mass in B from where the mass budget puts it",
                        "ideal robot: the mass budget's centre of mass", ranges.COORDINATE)
IMU_MOUNTING_ANGLES = Quantities((0.0, 0.0, 0.0), "rad",
                                 "IMU frame from B: Z-X-Y roll, pitch, yaw of the board",
                                 "ideal robot: the IMU square on the body", ranges.ANGLE)

# Lift: the paper measures one module; the wings are cut from 5 um film and their carbon
# stiffeners glued by hand, so no two are alike. Assumed +-5 % in lift at a given frequency.
LIFT_TOLERANCE = Quantity(0.05, "1", "half-range of a module's lift factor",
                          "assumed: hand-made film wings (docs/robot.md section 11)",
                          ranges.FRACTION)
# Motor: coreless micro motors of this class are sold with their no-load speed within +-10 %,
# and at a given voltage the no-load speed is 1 / k_e.
MOTOR_CONSTANT_TOLERANCE = Quantity(0.10, "1", "half-range of a motor's constant factor",
                                    "coreless micro-motor datasheets: no-load speed +-10 %",
                                    ranges.FRACTION)
# Centre of mass: the battery (9.5 g) and the avionics (2.6 g) placed by hand within +-2 mm, the
# wiring (0.4 g) anywhere along an arm (+-L/2): (9.5 x 2 + 2.6 x 2 + 0.4 x 40.4) g.mm / 37.4 g
# = 1.08 mm at worst, per axis in the module plane.
COM_TOLERANCE = Quantity((_budget_mass("battery") * 2e-3 + _budget_mass("avionics") * 2e-3
                          + _budget_mass("wiring") * ARM_LENGTH / 2.0) / MASS, "m",
                         "half-range of the centre of mass's offset in X_B and Y_B",
                         "mass budget: parts placed by hand (docs/robot.md section 11)",
                         ranges.LIMIT)
# IMU: the flight board sits on foam tape on the hub; 0.5 mm more tape under one edge of its
# 20 mm mounting span tilts it by atan(0.5 / 20) = 1.4 deg, and the MPU-6500's own cross-axis
# sensitivity (+-2 %, datasheet) is another 1.1 deg: 2.5 deg per axis at worst.
IMU_MOUNTING_TOLERANCE = Quantity(math.atan(0.5 / 20.0) + math.asin(0.02), "rad",
                                  "half-range of each IMU mounting angle",
                                  "board on foam tape; MPU-6500 datasheet cross-axis 2 %",
                                  ranges.LIMIT)
# Arm angle: the arms sit in a printed hub by hand, +-1 deg (the model keeps the left and
# right arms symmetric about X_B, so the error is one angle).
ARM_ANGLE_TOLERANCE = Quantity(math.radians(1.0), "rad", "half-range of the arm angle",
                               "assumed: arms glued into a printed hub", ranges.LIMIT)
# Vibration: the card's amplitudes are quasi-steady estimates (motor card); taken as good to a
# factor of 2 either way, and the frame's flexibility may carry more of it to the IMU.
VIBRATION_FACTOR_RANGE = Quantity(2.0, "1", "factor either way on the vibration amplitudes",
                                  "assumed: estimates, not measurements (docs/robot.md 10)",
                                  ranges.at_least(1.0, "a factor either way"))

__all__ = card_names(globals())
