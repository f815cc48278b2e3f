"""Disturbances: the assembly imbalance's yaw torque and the turbulence the robot flies in.

docs/robot.md section 1: with no active yaw control the yaw drifts, driven by a yaw torque M_Z
from assembly imbalance; section 10 gives the card's imbalance and the damping that bounds the
drift. The turbulence is Dryden's, at an indoor intensity for the flight scenarios.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.airframe import DRAG_COEFFICIENT
from components.card.quantity import Quantities, Quantity, card_names
from components.card.vehicle import ARM_LENGTH, MASS, MODULE_COUNT, STANDARD_GRAVITY

# Yaw torque: a module's lift tilted by delta about its arm (assembly tolerance, assumed 0.5 deg)
# has the tangential part F sin(delta) at the arm L: with the hover lift m g / 3 = 0.122 N,
# M_Z = 0.0808 m x 0.122 N x sin(0.5 deg) = 8.6e-5 N.m.
YAW_IMBALANCE_TILT = Quantity(math.radians(0.5), "rad", "one module's lift tilted about its arm",
                              "assumed assembly tolerance (docs/robot.md section 10)")
YAW_TORQUE = Quantity(ARM_LENGTH * MASS * STANDARD_GRAVITY / MODULE_COUNT
                      * math.sin(YAW_IMBALANCE_TILT), "N.m",
                      "constant imbalance torque about Z_B", "docs/robot.md section 10",
                      valid=ranges.any_real("a signed torque about Z_B"))
# Yaw damping that bounds the drift (the airframe's drag acts at the centre of mass only, so it
# does not damp yaw): the linear drag c_D carried by the modules on their tangential speed w L,
# c_yaw = c_D L^2 = 4.6e-4 N.m.s/rad: the drift settles at M_Z / c_yaw = 0.19 rad/s = 11 deg/s
# with the time constant Izz / c_yaw = 0.35 s.
YAW_DAMPING = Quantity(DRAG_COEFFICIENT * ARM_LENGTH ** 2, "N.m.s/rad",
                       "yaw drag of the modules on their tangential speed, c_D L^2",
                       "docs/robot.md section 10",
                       valid=ranges.at_least(0.0, "damping opposes the yaw rate; 0: none"))
YAW_TORQUE_VARIATION = Quantity(0.2 * YAW_TORQUE, "N.m",
                                "stationary std of the imbalance torque's slow variation",
                                "assumed: 20 % (docs/robot.md section 10)", valid=ranges.SPREAD)
YAW_TORQUE_CORRELATION_TIME = Quantity(2.0, "s", "tau of the variation (Ornstein-Uhlenbeck)",
                                       "assumed (docs/robot.md section 10)",
                                       valid=ranges.above(0.0, "the variation's dynamics divide "
                                                               "by it"))

# Turbulence: Dryden, MIL-F-8785C low-altitude form at its floor h = 10 ft (the robot flies lower):
# L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2; sigma_w = 0.1 W20,
# sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in ft); "light" W20 = 15 kt.
_DRYDEN = "Dryden, MIL-F-8785C low altitude at h = 10 ft, light turbulence"
_DRYDEN_ALTITUDE_FT = 10.0  # ft
_DRYDEN_SCALE = 0.177 + 0.000823 * _DRYDEN_ALTITUDE_FT  # 1
_FOOT = 0.3048  # m
_W20 = 15.0 * 1852.0 / 3600.0  # m/s, wind at 20 ft in light turbulence
GUST_INTENSITY = Quantities((0.1 * _W20 / _DRYDEN_SCALE ** 0.4,) * 2 + (0.1 * _W20,), "m/s",
                            "rms sigma_u, sigma_v, sigma_w (1.51, 1.51, 0.77)", _DRYDEN,
                            valid=ranges.SPREAD)
GUST_LENGTH_SCALE = Quantities((_DRYDEN_ALTITUDE_FT / _DRYDEN_SCALE ** 1.2 * _FOOT,) * 2
                               + (_DRYDEN_ALTITUDE_FT * _FOOT,), "m",
                               "L_u, L_v, L_w (23.0, 23.0, 3.05)", _DRYDEN,
                               valid=ranges.above(0.0, "an eddy has a size; the shaping "
                                                       "filters divide by it"))
# Dryden's filters advance at the speed V of the air past the vehicle (frozen turbulence); a
# hovering robot in a calm mean wind still crosses eddies at its own speed: at least 1 m/s.
GUST_MIN_ADVECTION_SPEED = Quantity(1.0, "m/s", "least V of the shaping filters", "assumed",
                                    valid=ranges.above(0.0, "the shaping filters divide by the "
                                                            "advection speed"))
# Indoors (where the prototype flew its experiments) the air moves far less than outdoors:
# ASHRAE Standard 55 takes 0.2 m/s as the draught limit of an occupied room, the scale of
# ventilation currents; the flight scenarios use it as the horizontal gust intensity, half as
# much vertically, with the same Dryden shaping.
INDOOR_GUST_INTENSITY = Quantities((0.2, 0.2, 0.1), "m/s",
                                   "rms sigma_u, sigma_v, sigma_w indoors",
                                   "ASHRAE Standard 55 draught limit")

__all__ = card_names(globals())
