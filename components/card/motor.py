"""The module drive: the motor fit to the throttle map, its constants, and the vibration.

Each module (docs/robot.md sections 1, 6; components/plant/actuator.py) is a coreless DC motor
(the 2.5 g of the mass budget: a 7 mm class motor) on a PWM drive, gears 1:25.4, a double
crank-rocker and a wing pair. Steady state at duty d and supply V, crank speed w, G = gear
ratio, k_e = k_t (SI):

    G k_e (d V - G k_e w) = (R + R_s d^2) (tau_c + c_a w)

R_s is the drive's supply path (wires, connector, switch) ahead of its bulk capacitor, which
carries the mean cell-side current d i: the drive sees V - R_s d i. The load is dry friction
tau_c (crank-rocker joints, gear losses; it makes the dead zone) plus wing aerodynamics c_a w.
c_a w, not w^2: the cycle-mean lift is measured linear in f (section 1); drag taken to scale
like the lift makes the mean aerodynamic torque linear in w.

Fit to the throttle map: with v = V/V_ref, b = 2 pi G k_e / V_ref, c0 = R tau_c / (G k_e V_ref),
c1 = 2 pi R c_a / (G k_e V_ref), s = R_s / R the steady frequency is

    f(d, v) = (d v - c0 (1 + s d^2)) / (b + c1 (1 + s d^2))      (zero where negative)

(b, c0, s) are the least-squares fit in frequency to the map over 161 throttles evenly spaced
from its zero (0.2026) to 1 at v = 1, c1 tied to c0 by the aerodynamic share of the crank
torque at hover below. Residual: rms 0.075 Hz, max 0.26 Hz (at thr = 1, where the map turns
over). Without R_s no physical fit comes within 1.4 Hz: the map peaks at thr 0.97, and a drive
whose supply droops with its own current is what makes f(d) turn over like that.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.mass_budget import WING_PAIR_MASS
from components.card.quantity import Quantities, Quantity, card_names
from components.card.vehicle import (GEAR_RATIO, HOVER_FREQUENCY, HOVER_THROTTLE, LIFT_PER_HZ,
                                     STROKE_AMPLITUDE, WING_SPAN)

_FIT = "least-squares fit to the throttle map (docs/robot.md section 10)"
MOTOR_FIT_BACK_EMF = Quantity(9.59274e-3, "1/Hz", "b of the motor fit", _FIT)
MOTOR_FIT_FRICTION = Quantity(0.190323, "1",
                              "c0 of the motor fit: the dead zone (tau_c needs 19 % of V_ref)",
                              _FIT)
MOTOR_FIT_SUPPLY_RATIO = Quantity(1.71222, "1", "s = R_s / R of the motor fit", _FIT)
# Aerodynamic share of the crank torque at hover: a free fit drives it to 0 (the map is then
# exact: a constant torque and R_s give a quadratic f(d)). 0.25 is the smallest share, in steps
# of 0.05, whose aerodynamic power (0.29 W per module; 0.25 W at 0.20) is above the ideal
# induced power of momentum theory, T^1.5 / sqrt(2 rho A) = 0.26 W (T = 0.1223 N, A = two
# 130 deg sectors of 70 mm = 0.0111 m^2): a figure of merit of 0.9, high for flapping wings
# (typically 0.3-0.6). Larger shares buy little (0.32 W at 0.30, residual 0.29 Hz): the map and
# the endurance fix a small back-EMF and a large current, so of the ~1.2 W at the crank at
# hover friction takes most.
MOTOR_AERO_TORQUE_SHARE = Quantity(0.25, "1", "aerodynamic share of the crank torque at hover",
                                   "above the ideal induced power (momentum theory)")
MOTOR_FIT_AERO = Quantity(MOTOR_FIT_FRICTION * MOTOR_AERO_TORQUE_SHARE
                          / ((1.0 - MOTOR_AERO_TORQUE_SHARE) * HOVER_FREQUENCY), "1/Hz",
                          "c1 of the motor fit", "c0 and the aerodynamic share at hover")
# Reference voltage: the bench supply of the map. On the robot the cell's terminal voltage
# feeds the drives; V_ref is set so that full throttle on a full cell (4.2 V open circuit, less
# the internal-resistance drop of the 6.8 A drawn) gives the measured maximum 25.1 Hz.
# Calibration (quasi-static, then checked dynamically in tests/test_actuator.py): solve
# V_ref and R together for f_max(full cell) = 25.1 Hz and hover endurance = 390 s, with hover
# ending where full throttle no longer reaches HOVER_FREQUENCY: V_ref = 3.4985 V, R = 0.4453 Ohm;
# rounded: 389 s and 25.07 Hz.
_CALIBRATION = ("25.1 Hz at full throttle on a full cell and 6.5 min of hover "
                "(docs/robot.md section 10)")
REFERENCE_VOLTAGE = Quantity(3.50, "V", "V_ref: supply voltage of the throttle map",
                             _CALIBRATION,
                             valid=ranges.above(0.0, "the throttle map divides by it"))
MOTOR_FIT = Quantities((MOTOR_FIT_BACK_EMF, MOTOR_FIT_FRICTION, MOTOR_FIT_AERO,
                        MOTOR_FIT_SUPPLY_RATIO), "1",
                       "b (1/Hz), c0, c1 (1/Hz), s of the card's motor fit", _FIT,
                       valid=ranges.at_least(0.0, "constants of a motor: none is negative"))
MOTOR_WINDING_RESISTANCE = Quantity(0.445, "Ohm", "R: motor winding resistance", _CALIBRATION,
                                    valid=ranges.above(0.0, "a winding has resistance; the current "
                                                            "divides by it"))
# k_e = b V_ref / (2 pi G) = 2.10e-4 V.s/rad (45,400 rpm/V): about a third of a typical 7 mm
# coreless motor (6e-4): the map's steep rise after the dead zone (80.7 Hz per unit throttle)
# asks for a low back-EMF, i.e. a motor loaded far below its no-load speed.
MOTOR_BACK_EMF_CONSTANT = Quantity(
    MOTOR_FIT_BACK_EMF * REFERENCE_VOLTAGE / (2.0 * math.pi * GEAR_RATIO), "V.s/rad",
    "k_e: motor back-EMF constant (= torque constant k_t in N.m/A)", "b of the motor fit",
    valid=ranges.above(0.0, "the motor turns current into torque; the free speed divides by it"))
DRIVE_SUPPLY_RESISTANCE = Quantity(MOTOR_FIT_SUPPLY_RATIO * MOTOR_WINDING_RESISTANCE, "Ohm",
                                   "R_s: drive supply path ahead of its bulk capacitor (0.76)",
                                   "s of the motor fit",
                                   valid=ranges.at_least(0.0, "a resistance; 0: an ideal supply"))
_CRANK_TORQUE_PER_VOLT = GEAR_RATIO * MOTOR_BACK_EMF_CONSTANT * REFERENCE_VOLTAGE  # N.m.Ohm
CRANK_FRICTION_TORQUE = Quantity(MOTOR_FIT_FRICTION * _CRANK_TORQUE_PER_VOLT
                                 / MOTOR_WINDING_RESISTANCE, "N.m",
                                 "tau_c: dry friction of gears and crank-rocker at the crank",
                                 "c0 of the motor fit: 8.0e-3 at the crank",
                                 valid=ranges.at_least(0.0, "friction opposes the motion; 0: none"))
WING_AERO_DAMPING = Quantity(MOTOR_FIT_AERO * _CRANK_TORQUE_PER_VOLT
                             / (2.0 * math.pi * MOTOR_WINDING_RESISTANCE), "N.m.s/rad",
                             "c_a: mean aerodynamic torque of the wings per crank speed",
                             "c1 of the motor fit: 2.45e-5",
                             valid=ranges.above(0.0, "the air resists the wings; the coasting "
                                                     "crank divides by it"))
# Hover winding current (tau_c + c_a w_hover) / (G k_e) = 1.99 A; the cell supplies d times it
# per module: 0.91 A at full charge (d = 0.455), 2.0 A at the end (d = 1); with the avionics
# 2.84 A rising to 6.1 A, 3.4 A on average over the 6.5 min.
# Inertia at the crank: rotor (winding cup ~0.4 g at ~2.7 mm mean radius: 3e-9 kg.m2) times
# G^2, plus the wing pair (0.7 g, mass budget; uniform over its 70 mm: m l^2 / 3 about the
# hinge) reflected through the crank-rocker, theta = theta_a sin(phi): mean (dtheta/dphi)^2 =
# theta_a^2 / 2.
ROTOR_INERTIA = Quantity(3.0e-9, "kg.m2", "motor rotor inertia",
                         "winding cup ~0.4 g at ~2.7 mm mean radius",
                         valid=ranges.at_least(0.0, "an inertia; the crank's, of rotor and "
                                                    "wings, is > 0"))
WING_LENGTH = Quantity(WING_SPAN / 2.0, "m", "a wing from hinge to tip", "the wing span")
WING_PAIR_INERTIA = Quantity(WING_PAIR_MASS * WING_LENGTH ** 2 / 3.0, "kg.m2",
                             "wing pair inertia about the flapping hinge",
                             "mass budget: uniform over the wing")
REFLECTED_WING_INERTIA = Quantity(WING_PAIR_INERTIA * (STROKE_AMPLITUDE / 2.0) ** 2 / 2.0,
                                  "kg.m2", "wing pair inertia reflected to the crank (cycle mean)",
                                  "the crank-rocker's mean (dtheta/dphi)^2: 7.4e-7",
                                  valid=ranges.at_least(0.0, "an inertia (the crank's, rotor and "
                                                             "wings, must be > 0)"))
CRANK_INERTIA = Quantity(GEAR_RATIO ** 2 * ROTOR_INERTIA + REFLECTED_WING_INERTIA, "kg.m2",
                         "inertia at the crank", "rotor through the gears plus the wings: 2.67e-6")
# Spin-up: while the drive conducts, J w' = -(G^2 k_e^2 / (R + R_s d^2) + c_a) (w - w_steady),
# first order; at the hover throttle (d = 0.553) the time constant is 40 ms.
_HOVER_DRIVE_RESISTANCE = MOTOR_WINDING_RESISTANCE + DRIVE_SUPPLY_RESISTANCE * HOVER_THROTTLE ** 2
SPIN_UP_TIME_CONSTANT = Quantity(
    CRANK_INERTIA / ((GEAR_RATIO * MOTOR_BACK_EMF_CONSTANT) ** 2 / _HOVER_DRIVE_RESISTANCE
                     + WING_AERO_DAMPING), "s", "the module's spin-up time constant at hover",
    "the motor fit: 40 ms")

# ----- vibration: what the modules shake the body with (docs/robot.md section 5) --------------
# Lift fluctuation (second harmonic of the vibration): quasi-steady lift goes with the wing speed
# squared, and the speed goes with cos(phi) for a stroke theta_a sin(phi), so the lift is
# L_mean (1 + cos 2 phi): a 2f swing as large as the mean, peaking at mid-stroke (phi = 0, pi).
# Amplitude ~ f^2, matched to the mean lift at hover: k_F / f_hover = 4.09e-4 N/Hz^2.
AERO_VIBRATION_PER_HZ2 = Quantity(LIFT_PER_HZ / HOVER_FREQUENCY, "N/Hz2",
                                  "second-harmonic (lift fluctuation) amplitude per f^2",
                                  "quasi-steady lift, as large as the mean at hover",
                                  valid=ranges.at_least(0.0, "an amplitude; 0: none"))
AERO_VIBRATION_PHASE = Quantity(math.pi / 2.0, "rad",
                                "phase of the second harmonic: sin(2 phi + phase)",
                                "cos(2 phi): peaks at mid-stroke", valid=ranges.ANGLE)
# Wing inertial reaction (first harmonic of the vibration, through the crank-rocker): the stroke
# plane is horizontal and the mid-stroke wing tangential to the arm, so the two wings of a pair
# swing mirror-symmetric about the arm: their tangential reactions cancel and the radial ones
# add, the V_R the bottom bracket passes to the body (docs/robot.md section 5). The pair's centre
# of mass (l / 2 from the hinge) swings theta_a sin(phi): radial reaction amplitude
# m (l / 2) theta_a (2 pi f)^2 = 1.10e-3 N/Hz^2 f^2 (0.33 N at hover), in phase with sin(phi).
INERTIAL_VIBRATION_PER_HZ2 = Quantity(WING_PAIR_MASS * WING_LENGTH / 2.0 * STROKE_AMPLITUDE / 2.0
                                      * (2.0 * math.pi) ** 2, "N/Hz2",
                                      "first-harmonic (wing inertia) amplitude per f^2",
                                      "the wing pair's radial reaction",
                                      valid=ranges.at_least(0.0, "an amplitude; 0: none"))
INERTIAL_VIBRATION_PHASE = Quantity(0.0, "rad", "phase of the first harmonic: sin(phi + phase)",
                                    "in phase with the stroke", valid=ranges.ANGLE)

__all__ = card_names(globals())
