"""The robot card: every default parameter of the simulated robot, with its unit and source.

Source: ``ROBOT.md`` (Zheng et al., RA-L 2025, the prototype's measured facts). A value that
ROBOT.md does not give is derived here, in a comment next to it, from those facts, a datasheet
or a mass budget. Components take these as parameter defaults; scenarios override them. Like
RotorPy's ``vehicles/crazyflie_params.py``: one file, no magic numbers elsewhere.

Frames: world W with Z up; body B with Z_B up through the lift, X_B towards the back module
(ROBOT.md section 2).
"""
from __future__ import annotations

import math

from components.models.allocation import map_throttle

STANDARD_GRAVITY = 9.80665  # m/s^2
GRAM_FORCE = STANDARD_GRAVITY / 1000.0  # N per gf

# ----- vehicle (ROBOT.md section 1) -----------------------------------------------------------
MASS = 0.0374  # kg, total mass 37.4 g
MODULE_COUNT = 3  # back (f1), left (f2), right (f3), 120 deg apart
ARM_ANGLE = math.radians(60.0)  # rad, a: left arm from +X_B (section 2); pitch torque balances
STROKE_AMPLITUDE = math.radians(130.0)  # rad, flapping stroke amplitude
GEAR_RATIO = 25.4  # motor turns per crank turn, two-stage gears 1:25.4

# ----- lift (ROBOT.md section 1) --------------------------------------------------------------
MAX_FREQUENCY = 25.1  # Hz, module max flapping frequency
MAX_LIFT = 18.1 * GRAM_FORCE  # N, module max cycle-mean lift 18.1 gf = 0.1775 N
# k_F from the max point (the paper's K_F = 0.0195 has no consistent SI unit):
# 0.1775 N / 25.1 Hz = 7.07e-3 N/Hz
LIFT_PER_HZ = MAX_LIFT / MAX_FREQUENCY  # N/Hz

# throttle -> frequency at constant supply voltage: f = -41.56 thr^2 + 80.69 thr - 14.64
THROTTLE_MAP = (-41.56, 80.69, -14.64)  # Hz, coefficients of thr^2, thr, 1
# 1, 0.2026: no flapping below ("zero below thr ~0.203")
THROTTLE_MAP_ZERO = float(map_throttle(0.0, THROTTLE_MAP))
MIN_FREQUENCY = 0.0  # Hz, a module at rest
# hover: each module carries a third of the weight, 0.1223 N = 12.47 gf, at 17.29 Hz and
# throttle 0.553 on the map (ROBOT.md derived checks: ~12.5 gf, ~17.3 Hz, ~0.55)
HOVER_LIFT = MASS * STANDARD_GRAVITY / MODULE_COUNT  # N
HOVER_FREQUENCY = HOVER_LIFT / LIFT_PER_HZ  # Hz
HOVER_THROTTLE = float(map_throttle(HOVER_FREQUENCY, THROTTLE_MAP))  # 1
# Lift fluctuation (second harmonic of the vibration): quasi-steady lift goes with the wing speed
# squared, and the speed goes with cos(phi) for a stroke theta_a sin(phi), so the lift is
# L_mean (1 + cos 2 phi): a 2f swing as large as the mean, peaking at mid-stroke (phi = 0, pi).
# Amplitude ~ f^2, matched to the mean lift at hover: k_F / f_hover = 4.09e-4 N/Hz^2.
AERO_VIBRATION_PER_HZ2 = LIFT_PER_HZ / HOVER_FREQUENCY  # N/Hz^2
AERO_VIBRATION_PHASE = math.pi / 2.0  # rad, sin(2 phi + pi/2) = cos(2 phi): peaks at mid-stroke

# ----- control loop (ROBOT.md section 1) ------------------------------------------------------
CONTROL_RATE = 100.0  # Hz
SENSOR_RATE = 200.0  # Hz

# ----- energy (ROBOT.md section 6) ------------------------------------------------------------
BATTERY_CAPACITY_MAH = 380.0  # mAh, 1S LiPo
HOVER_ENDURANCE = 6.5 * 60.0  # s, full charge until hover can no longer be held
# Avionics draw from the cell, datasheet typicals: STM32F4 at full clock 40 mA, MPU6500 4 mA,
# SPL06 1 mA, optical-flow sensor 20 mA, Bluetooth module 15 mA, SBUS receiver 30 mA,
# LEDs and regulator quiescent 10 mA: 120 mA.
AVIONICS_CURRENT = 0.120  # A
# The endurance is a calibration target of the motor section (its winding resistance); the
# crawl endurance is a prediction of the same battery and motor model.

# ----- flight (ROBOT.md section 3) ------------------------------------------------------------
MAX_LEVEL_SPEED = 5.5  # m/s, calibration target of the drag model

# ----- geometry (ROBOT.md sections 1, 2, 5) ---------------------------------------------------
# Heights in this section are above the module plane (the plane of the three module centres);
# the airframe section moves every point into the body frame B (origin at the centre of mass).
WING_SPAN = 0.140  # m, tip to tip of one module's wing pair (DelFly II Wing8436 based)
WING_ASPECT_RATIO = 1.75  # 1, of one wing: its length span/2 over its mean chord
WING_CHORD = WING_SPAN / 2.0 / WING_ASPECT_RATIO  # m, mean chord 40 mm
MODULE_SPACING = math.radians(120.0)  # rad, annular layout of the three modules
# Arm L: adjacent module centres sit 2 L sin(120 deg / 2) = L sqrt(3) apart; each wing pair sweeps
# a disc of radius span/2 about its module centre, and adjacent discs just clear when
# L sqrt(3) = span: L = 140 mm / sqrt(3) = 80.8 mm (the most compact layout without wing clash).
ARM_LENGTH = WING_SPAN / (2.0 * math.sin(MODULE_SPACING / 2.0))  # m
# Module directions from +X_B (ROBOT.md section 2): back f1 at (+L, 0), left f2 at
# (-L cos a, -L sin a), right f3 at (-L cos a, +L sin a).
MODULE_DIRECTIONS = (0.0, math.pi + ARM_ANGLE, math.pi - ARM_ANGLE)  # rad
MODULE_TIP_OFFSET = 0.010  # m, module body (gearbox, crank) past its centre along the arm; assumed
# Legs hang from the bottom brackets under the modules: the two curved front legs under the left
# and right modules, the rear leg under the back module, raised by dH (ROBOT.md section 5).
FOOT_RADIUS = ARM_LENGTH  # m, feet under the module centres
LEG_HEIGHT = 0.040  # m, front feet below the module plane; assumed: clears one mean wing chord
REAR_LEG_RAISE = 0.003  # m, dH; assumed (the paper gives none): the resting body tilts ~1.4 deg

# ----- airframe (ROBOT.md sections 1, 3; RIGHTING_NOTES.md) ------------------------------------
# Mass budget summing to the measured 37.4 g. Each item is a uniform box repeated at the given
# directions: (what, mass kg each, directions rad, radius m, height m above the module plane,
# box edges m: radial, tangential, vertical). The first MODULE_ITEMS items make up the modules.
_HUB = (0.0,)
MASS_BUDGET = (
    ("module drive: coreless motor 2.5 g, two-stage gears and double crank-rocker 1.7 g",
     4.2e-3, MODULE_DIRECTIONS, ARM_LENGTH, 0.0, (0.012, 0.012, 0.030)),
    ("module wing pair at mid-stroke: 5 um polyester film, carbon stiffeners",
     0.7e-3, MODULE_DIRECTIONS, ARM_LENGTH, 0.004, (WING_CHORD, WING_SPAN, 0.0)),
    ("module frame and bottom bracket with sliding slots",
     2.3e-3, MODULE_DIRECTIONS, ARM_LENGTH, -0.004, (0.020, 0.020, 0.010)),
    ("battery: 380 mAh 1S LiPo pouch, 35 x 20 x 6 mm (cells of this size weigh 9-10 g)",
     9.5e-3, _HUB, 0.0, -0.010, (0.035, 0.020, 0.006)),
    ("avionics: STM32 board, MPU6500, SPL06, optical flow, Bluetooth, SBUS receiver",
     2.6e-3, _HUB, 0.0, 0.006, (0.030, 0.025, 0.003)),
    ("frame: carbon arms from the hub to the modules",
     0.6e-3, MODULE_DIRECTIONS, ARM_LENGTH / 2.0, 0.0, (ARM_LENGTH, 0.003, 0.003)),
    ("wiring and connectors", 0.4e-3, _HUB, 0.0, 0.0, (0.010, 0.010, 0.010)),
    ("front legs: curved elastic carbon rods", 0.5e-3, MODULE_DIRECTIONS[1:], FOOT_RADIUS,
     -LEG_HEIGHT / 2.0, (0.002, 0.002, LEG_HEIGHT)),
    ("rear leg: carbon rod, raised by dH", 0.5e-3, MODULE_DIRECTIONS[:1], FOOT_RADIUS,
     -(LEG_HEIGHT - REAR_LEG_RAISE) / 2.0, (0.002, 0.002, LEG_HEIGHT - REAR_LEG_RAISE)),
)
MODULE_ITEMS = 3  # 3 x 7.2 g = 21.6 g of modules; battery 9.5, avionics 2.6, frame 1.8, wiring 0.4,
#                   legs 1.5: 37.4 g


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
    return [(mass, (radius * math.cos(d), radius * math.sin(d), height),
             _box_inertia(mass, d, edges))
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


def _ring(radius: float, height: float, directions: tuple) -> tuple:
    """Points (x, y, z flattened) at radius and height in B, one per direction."""
    return tuple(v for d in directions
                 for v in (radius * math.cos(d), radius * math.sin(d), height))


BUDGET_MASS, _CENTRE_OF_MASS, INERTIA = mass_properties(MASS_BUDGET)  # kg, m, kg.m2 (row-major)
# Ixx = 8.27e-5, Iyy = 8.34e-5 kg.m2 (RIGHTING_NOTES: ~8e-5), 89-90 % from the modules;
# Izz = 1.61e-4 kg.m2; Ixz = -6e-8 kg.m2 from the raised rear leg.
CENTRE_OF_MASS_HEIGHT = _CENTRE_OF_MASS[2]  # m, -3.4 mm: the battery and the legs hang low
MODULE_HEIGHT = -CENTRE_OF_MASS_HEIGHT  # m, module plane above the centre of mass
# foot points in B: left front, right front, rear (x, y, z flattened)
FOOT_POINTS = (_ring(FOOT_RADIUS, MODULE_HEIGHT - LEG_HEIGHT, MODULE_DIRECTIONS[1:])
               + _ring(FOOT_RADIUS, MODULE_HEIGHT - LEG_HEIGHT + REAR_LEG_RAISE,
                       MODULE_DIRECTIONS[:1]))
# module tip points in B: back, left, right (x, y, z flattened)
TIP_POINTS = _ring(ARM_LENGTH + MODULE_TIP_OFFSET, MODULE_HEIGHT, MODULE_DIRECTIONS)

# Drag D = -c_D (v - wind), linear in airspeed (flapping wings: flapping counter-force). Calibrated
# to the max level speed (ROBOT.md section 3): at the max tilt that holds altitude at full lift,
# T cos(theta) = m g, so the horizontal thrust sqrt(T^2 - (m g)^2) equals c_D v_max. With
# T = 3 x 0.1775 = 0.5325 N and m g = 0.3668 N: theta = 46.5 deg, horizontal thrust 0.386 N,
# c_D = 0.386 N / 5.5 m/s = 0.0702 N.s/m (time constant m / c_D = 0.53 s).
FULL_LIFT = MODULE_COUNT * MAX_LIFT  # N
DRAG_COEFFICIENT = math.sqrt(FULL_LIFT ** 2 - (MASS * STANDARD_GRAVITY) ** 2) / MAX_LEVEL_SPEED

# Ground contact at each foot and module tip: Kelvin-Voigt normal force while below z = 0 plus
# LuGre friction (components/rigid_body.py): a bristle spring sigma_0 and damper sigma_1 that
# stick until mu N and slide with Coulomb's mu N beyond it.
CONTACT_SINK = 1.0e-3  # m, static sink of each foot resting on three feet (design choice)
CONTACT_STIFFNESS = MASS * STANDARD_GRAVITY / (3.0 * CONTACT_SINK)  # N/m, 122 per point
# critical damping of the vertical bounce on three feet, m z'' = -3 k z - 3 c z' with zeta = 1:
# c = 2 sqrt(3 k m) / 3 = 2.47 N.s/m per point (natural frequency sqrt(3 k / m) = 99 rad/s)
CONTACT_DAMPING = 2.0 * math.sqrt(CONTACT_STIFFNESS * MASS / 3.0)  # N.s/m
FRICTION_COEFFICIENT = 0.4  # 1, dry carbon leg tip on a table or floor: typically 0.3-0.5
# Bristles: the tangential stiffness and damping of a sticking foot are the normal ones (the leg
# tip sinks and shears the same small patch): on three feet the body sways 99 rad/s in the plane
# and 122 rad/s in yaw (3 sigma_0 L^2 / Izz), critically damped, and holds a sub-friction force
# F with a deflection F / (3 sigma_0) (2.6 mN: 7 um) and no slip. (A regularised Coulomb law,
# mu N s / sqrt(s^2 + v_eps^2), creeps at v_eps F / (mu N): with v_eps = 1 cm/s, 0.02-0.04 cm/s
# backward under the tilted lift of the ground gait, which ROBOT.md says never happens.) r_max:
# the fastest bristle rate the RK4 step resolves, 2 / AIRFRAME_STEP (RK4's real-axis limit is
# 2.78 / h).
BRISTLE_STIFFNESS = CONTACT_STIFFNESS  # N/m, sigma_0
BRISTLE_DAMPING = CONTACT_DAMPING  # N.s/m, sigma_1
AIRFRAME_STEP = 1.0e-3  # s, internal fixed RK4 step of the airframe (1 kHz)
BRISTLE_MAX_RATE = 2.0 / AIRFRAME_STEP  # 1/s, r_max

# ----- motor (ROBOT.md sections 1, 6; components/actuator.py) ---------------------------------
# Each module: a coreless DC motor (the 2.5 g of the mass budget: a 7 mm class motor) on a PWM
# drive, gears 1:25.4, a double crank-rocker and a wing pair. Steady state at duty d and supply V,
# crank speed w, G = gear ratio, k_e = k_t (SI):
#   G k_e (d V - G k_e w) = (R + R_s d^2) (tau_c + c_a w)
# R_s is the drive's supply path (wires, connector, switch) ahead of its bulk capacitor, which
# carries the mean cell-side current d i: the drive sees V - R_s d i. The load is dry friction
# tau_c (crank-rocker joints, gear losses; it makes the dead zone) plus wing aerodynamics c_a w.
# c_a w, not w^2: the cycle-mean lift is measured linear in f (section 1); drag taken to scale
# like the lift makes the mean aerodynamic torque linear in w.
# Fit to the throttle map: with v = V/V_ref, b = 2 pi G k_e / V_ref, c0 = R tau_c / (G k_e V_ref),
# c1 = 2 pi R c_a / (G k_e V_ref), s = R_s / R the steady frequency is
#   f(d, v) = (d v - c0 (1 + s d^2)) / (b + c1 (1 + s d^2))      (zero where negative)
# (b, c0, s) are the least-squares fit in frequency to the map over 161 throttles evenly spaced
# from its zero (0.2026) to 1 at v = 1, c1 tied to c0 by the aerodynamic share of the crank
# torque at hover below. Residual: rms 0.075 Hz, max 0.26 Hz (at thr = 1, where the map turns
# over). Without R_s no physical fit comes within 1.4 Hz: the map peaks at thr 0.97, and a drive
# whose supply droops with its own current is what makes f(d) turn over like that.
MOTOR_FIT_BACK_EMF = 9.59274e-3  # 1/Hz, b
MOTOR_FIT_FRICTION = 0.190323  # 1, c0: the dead zone, tau_c needs 19 % of V_ref at rest
MOTOR_FIT_SUPPLY_RATIO = 1.71222  # 1, s = R_s / R
# Aerodynamic share of the crank torque at hover: a free fit drives it to 0 (the map is then
# exact: a constant torque and R_s give a quadratic f(d)). 0.25 is the smallest share, in steps
# of 0.05, whose aerodynamic power (0.29 W per module; 0.25 W at 0.20) is above the ideal
# induced power of momentum theory, T^1.5 / sqrt(2 rho A) = 0.26 W (T = 0.1223 N, A = two
# 130 deg sectors of 70 mm = 0.0111 m^2): a figure of merit of 0.9, high for flapping wings
# (typically 0.3-0.6). Larger shares buy little (0.32 W at 0.30, residual 0.29 Hz): the map and
# the endurance fix a small back-EMF and a large current, so of the ~1.2 W at the crank at
# hover friction takes most.
MOTOR_AERO_TORQUE_SHARE = 0.25  # 1
MOTOR_FIT_AERO = (MOTOR_FIT_FRICTION * MOTOR_AERO_TORQUE_SHARE
                  / ((1.0 - MOTOR_AERO_TORQUE_SHARE) * HOVER_FREQUENCY))  # 1/Hz, c1
# Reference voltage: the bench supply of the map. On the robot the cell's terminal voltage
# feeds the drives; V_ref is set so that full throttle on a full cell (4.2 V open circuit, less
# the internal-resistance drop of the 6.8 A drawn) gives the measured maximum 25.1 Hz.
# Calibration (quasi-static, then checked dynamically in tests/test_actuator.py): solve
# V_ref and R together for f_max(full cell) = 25.1 Hz and hover endurance = 390 s, with hover
# ending where full throttle no longer reaches HOVER_FREQUENCY: V_ref = 3.4985 V, R = 0.4453 Ohm;
# rounded: 389 s and 25.07 Hz.
REFERENCE_VOLTAGE = 3.50  # V
MOTOR_FIT = (MOTOR_FIT_BACK_EMF, MOTOR_FIT_FRICTION, MOTOR_FIT_AERO,
             MOTOR_FIT_SUPPLY_RATIO)  # b, c0, c1, s
MOTOR_WINDING_RESISTANCE = 0.445  # Ohm, R
# k_e = b V_ref / (2 pi G) = 2.10e-4 V.s/rad (45,400 rpm/V): about a third of a typical 7 mm
# coreless motor (6e-4): the map's steep rise after the dead zone (80.7 Hz per unit throttle)
# asks for a low back-EMF, i.e. a motor loaded far below its no-load speed.
MOTOR_BACK_EMF_CONSTANT = MOTOR_FIT_BACK_EMF * REFERENCE_VOLTAGE / (2.0 * math.pi * GEAR_RATIO)
DRIVE_SUPPLY_RESISTANCE = MOTOR_FIT_SUPPLY_RATIO * MOTOR_WINDING_RESISTANCE  # Ohm, R_s = 0.76
_CRANK_TORQUE_PER_VOLT = GEAR_RATIO * MOTOR_BACK_EMF_CONSTANT * REFERENCE_VOLTAGE  # N.m.Ohm
CRANK_FRICTION_TORQUE = (MOTOR_FIT_FRICTION * _CRANK_TORQUE_PER_VOLT
                         / MOTOR_WINDING_RESISTANCE)  # N.m, tau_c = 8.0e-3 at the crank
WING_AERO_DAMPING = (MOTOR_FIT_AERO * _CRANK_TORQUE_PER_VOLT
                     / (2.0 * math.pi * MOTOR_WINDING_RESISTANCE))  # N.m.s/rad, c_a = 2.45e-5
# Hover winding current (tau_c + c_a w_hover) / (G k_e) = 1.99 A; the cell supplies d times it
# per module: 0.91 A at full charge (d = 0.455), 2.0 A at the end (d = 1); with the avionics
# 2.84 A rising to 6.1 A, 3.4 A on average over the 6.5 min.
# Inertia at the crank: rotor (winding cup ~0.4 g at ~2.7 mm mean radius: 3e-9 kg.m2) times
# G^2, plus the wing pair (0.7 g, mass budget; uniform over its 70 mm: m l^2 / 3 about the
# hinge) reflected through the crank-rocker, theta = theta_a sin(phi): mean (dtheta/dphi)^2 =
# theta_a^2 / 2.
ROTOR_INERTIA = 3.0e-9  # kg.m2
WING_PAIR_MASS = 0.7e-3  # kg, as the airframe mass budget's "module wing pair"
WING_LENGTH = WING_SPAN / 2.0  # m, hinge to tip
WING_PAIR_INERTIA = WING_PAIR_MASS * WING_LENGTH ** 2 / 3.0  # kg.m2, about the flapping hinge
REFLECTED_WING_INERTIA = WING_PAIR_INERTIA * (STROKE_AMPLITUDE / 2.0) ** 2 / 2.0  # kg.m2, 7.4e-7
CRANK_INERTIA = GEAR_RATIO ** 2 * ROTOR_INERTIA + REFLECTED_WING_INERTIA  # kg.m2, 2.67e-6
# Spin-up: while the drive conducts, J w' = -(G^2 k_e^2 / (R + R_s d^2) + c_a) (w - w_steady),
# first order; at the hover throttle (d = 0.553) the time constant is 40 ms.
_HOVER_DRIVE_RESISTANCE = MOTOR_WINDING_RESISTANCE + DRIVE_SUPPLY_RESISTANCE * HOVER_THROTTLE ** 2
SPIN_UP_TIME_CONSTANT = CRANK_INERTIA / ((GEAR_RATIO * MOTOR_BACK_EMF_CONSTANT) ** 2
                                         / _HOVER_DRIVE_RESISTANCE + WING_AERO_DAMPING)  # s
# Wing inertial reaction (first harmonic of the vibration, through the crank-rocker): the stroke
# plane is horizontal and the mid-stroke wing tangential to the arm, so the two wings of a pair
# swing mirror-symmetric about the arm: their tangential reactions cancel and the radial ones
# add, the V_R the bottom bracket passes to the body (ROBOT.md section 5). The pair's centre of
# mass (l / 2 from the hinge) swings theta_a sin(phi): radial reaction amplitude
# m (l / 2) theta_a (2 pi f)^2 = 1.10e-3 N/Hz^2 f^2 (0.33 N at hover), in phase with sin(phi).
INERTIAL_VIBRATION_PER_HZ2 = (WING_PAIR_MASS * WING_LENGTH / 2.0 * STROKE_AMPLITUDE / 2.0
                              * (2.0 * math.pi) ** 2)  # N/Hz^2
INERTIAL_VIBRATION_PHASE = 0.0  # rad

# ----- battery (ROBOT.md sections 1, 6; components/battery.py) --------------------------------
BATTERY_CAPACITY = BATTERY_CAPACITY_MAH * 3.6  # C, 380 mAh = 1368 C
# Open-circuit (resting) voltage of a 1S LiPo against state of charge: the typical chart
# published by RC-hobby LiPo vendors (resting cell voltage per 5 % of charge).
BATTERY_OCV_SOC = (0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60,
                   0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95, 1.0)  # 1
BATTERY_OCV_VOLTAGE = (3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.77, 3.79, 3.80, 3.82, 3.84, 3.85,
                       3.87, 3.91, 3.95, 3.98, 4.02, 4.08, 4.11, 4.15, 4.20)  # V
# Internal resistance: vendor and hobby measurements of fresh 300-450 mAh 1S packs, 60-150 mOhm.
BATTERY_INTERNAL_RESISTANCE = 0.10  # Ohm
BATTERY_CUTOFF_VOLTAGE = 3.0  # V, LiPo minimum discharge voltage under load (cell datasheets)
BATTERY_INITIAL_SOC = 1.0  # 1, full charge

# ----- sensors (ROBOT.md section 1 avionics; components/sensors/, components/estimator.py) -----
# White-noise convention (components/sensors/noise.py): a one-sided noise density N sampled every
# h, band-limited to the Nyquist frequency, has the per-sample std sigma = N sqrt(1/(2h)). At the
# 200 Hz sensor rate the gyro then shows 0.01 dps/rtHz x 10 rtHz = 0.1 dps rms (the datasheet's
# total rms noise) and the accelerometer 300 ug/rtHz x 10 = 3 mg = 0.029 m/s2.
# IMU: InvenSense MPU-6500, product specification PS-MPU-6500A-01 rev 1.1, electrical
# characteristics (gyroscope and accelerometer tables). Turn-on biases: the +- tolerances read as
# 3 sigma; the estimator's alignment at rest removes the gyro's, not the accelerometer's.
GYRO_NOISE_DENSITY = math.radians(0.01)  # rad/s/sqrt(Hz), rate noise spectral density 0.01 dps/rtHz
GYRO_RANGE = math.radians(2000.0)  # rad/s, full scale +-2000 dps (FS_SEL = 3)
GYRO_RESOLUTION = GYRO_RANGE / 32768.0  # rad/s per LSB, 16-bit ADC: 16.4 LSB/dps
GYRO_TURN_ON_BIAS = math.radians(5.0) / 3.0  # rad/s, 1 sigma: initial ZRO tolerance +-5 dps
ACCEL_NOISE_DENSITY = 300e-6 * STANDARD_GRAVITY  # m/s2/sqrt(Hz), noise density 300 ug/rtHz
ACCEL_RANGE = 16.0 * STANDARD_GRAVITY  # m/s2, full scale +-16 g (ACCEL_FS_SEL = 3)
ACCEL_RESOLUTION = ACCEL_RANGE / 32768.0  # m/s2 per LSB, 2048 LSB/g
ACCEL_TURN_ON_BIAS = 0.060 * STANDARD_GRAVITY / 3.0  # m/s2, 1 sigma: zero-g tolerance +-60 mg
# Bias random walk: the datasheet gives no bias stability; assumed, the consumer-MEMS values of
# Kalibr's IMU noise-model examples (gyroscope_random_walk, accelerometer_random_walk).
GYRO_BIAS_WALK = 4.0e-5  # rad/s/sqrt(s): 0.02 dps after a minute
ACCEL_BIAS_WALK = 2.0e-3  # m/s2/sqrt(s): 1.6 mg after a minute
# Barometer: Goertek SPL06-001 datasheet, pressure oversampling table: 64x ("high precision")
# gives 0.5 Pa rms in a 104.4 ms conversion; 8 conversions/s is the fastest background rate whose
# conversions fit in a second. A conversion averages over its 104 ms (group delay ~52 ms): a
# first-order lag of 0.05 s. Hydrostatics dp = -rho g dz with the ISA sea-level density:
# 0.5 Pa / (1.225 kg/m3 x 9.807 m/s2) = 4.2 cm rms of altitude.
BARO_PRESSURE_NOISE = 0.5  # Pa rms per conversion
BARO_SAMPLE_PERIOD = 1.0 / 8.0  # s, PM_RATE 8/s at PM_PRC 64x
BARO_LAG = 0.05  # s
AIR_DENSITY = 1.225  # kg/m3, ISA sea level
# Drift: the board warms through a flight; assumed 0.5 Pa (4 cm) rms after a 5 min flight.
BARO_DRIFT_WALK = 0.5 / math.sqrt(300.0)  # Pa/sqrt(s)
# Optical flow: PixArt PMW3901 flow sensor + ST VL53L1X time-of-flight ranger (the Crazyflie Flow
# deck v2 pair), looking down. PMW3901 datasheet: max flow rate 7.4 rad/s, 42 deg field of view,
# working range from 80 mm. Flow noise: Bitcraze fuses 100 Hz readings with a std of 2.0 counts x
# FLOW_RESOLUTION 0.1 = 0.2 pixel of thetapix / Npix = 0.71674 rad / 35 (crazyflie-firmware
# mm_flow.c, flowdeck_v1v2.c): 4.1 mrad per 10 ms, 0.41 rad/s at 100 Hz, a density of
# 0.41 / sqrt(50) = 0.058 rad/s/rtHz (0.58 rad/s per sample at 200 Hz: 0.58 m/s at 1 m).
FLOW_MAX_RATE = 7.4  # rad/s
FLOW_NOISE_DENSITY = 2.0 * 0.1 * (0.71674 / 35.0) / 0.01 / math.sqrt(0.5 / 0.01)  # rad/s/sqrt(Hz)
# Valid range: from the PMW3901's 80 mm to 3 m (the VL53L1X reaches 4 m in the dark, less under
# ambient light; 3 m assumed indoors). The robot resting on its legs is below 80 mm: no flow.
FLOW_RANGE_LIMITS = (0.08, 3.0)  # m
# ToF noise, Bitcraze's VL53L1X model (crazyflie-firmware zranger2.c):
# std = std_a (1 + exp(k (d - point_a))), k = ln(std_b / std_a) / (point_b - point_a):
# 2.5 mm near the ground, 5 mm at 2.5 m, 0.2 m at 4 m.
RANGE_NOISE_MODEL = (0.0025, 2.5, 0.2, 4.0)  # (std_a m, point_a m, std_b m, point_b m)
# Motion capture (Vicon / OptiTrack class, marker rigid body): sub-mm position jitter, ~0.5 mrad
# attitude jitter (assumed, class figures); latency: capture and processing (~3-5 ms) plus the
# radio link to the robot (~5 ms), assumed 10 ms.
MOCAP_POSITION_NOISE = 0.5e-3  # m, 1 sigma per axis
MOCAP_ATTITUDE_NOISE = 0.5e-3  # rad, 1 sigma per axis
MOCAP_LATENCY = 0.010  # s
# On-board fusion (components/estimator.py): a Mahony explicit complementary filter for the
# attitude and a 9-state Kalman filter (position, velocity, accelerometer bias) for the rest.
# Alignment: at rest after power-up the gyro bias is the mean rate (0.5 s = 100 samples at
# 200 Hz leave 0.1 dps / 10 = 0.01 dps) and the tilt comes from the mean specific force.
ALIGNMENT_TIME = 0.5  # s
# Mahony: w = gyro - b + k_P e, b' = -k_I e, e = accelerometer (+ motion-capture) attitude error.
# Tilt error dynamics s^2 + k_P s + k_I: k_P = 0.5 1/s (2 s time constant: accelerations of a
# few seconds barely tilt the reference), k_I = 0.05 1/s2 (zeta = 1.1; the bias settles in ~7 s).
ATTITUDE_GAIN = 0.5  # 1/s, k_P
GYRO_BIAS_GAIN = 0.05  # 1/s2, k_I
MOCAP_ATTITUDE_WEIGHT = 4.0  # 1, motion-capture error weight against the accelerometer's
# The (low-passed, below) specific force is a gravity reference only while the robot does not
# accelerate, |f| near 1 g: beyond +-10 % its direction is ignored. A full-tilt dash accelerates
# at up to 0.45 g for a second or two, when the direction is that of the thrust, not of gravity.
ACCEL_GATE = 0.10  # 1, fraction of g
# The gravity reference is the specific force low-passed first: the wings' lift swing at 2f
# (35-50 Hz, about +-10 m/s2 along Z_B at hover) would otherwise pass the gate only in part of
# its cycle and bias the tilt. tau = 0.1 s (1.6 Hz) damps 40 Hz 25-fold and is still 20 times
# faster than the attitude gain k_P = 0.5 /s lets the reference act.
ACCEL_REFERENCE_FILTER_TIME = 0.1  # s
# Kalman process noise. Acceleration: the accelerometer's white noise plus what the attitude
# filter leaves: an attitude error delta tilts the rotated specific force by g delta; 0.5 deg of
# error, white at the filter's 2 s time constant, has the density g delta sqrt(2 x 2 s) = 0.17
# m/s2/rtHz (assumed error). Accelerometer bias: the IMU's walk, inflated x 10 for the slowly
# varying part of the attitude error that the bias state absorbs.
ATTITUDE_ERROR_ALLOWANCE = math.radians(0.5)  # rad, assumed
VELOCITY_PROCESS_DENSITY = math.hypot(ACCEL_NOISE_DENSITY, STANDARD_GRAVITY
                                      * ATTITUDE_ERROR_ALLOWANCE
                                      * math.sqrt(2.0 / ATTITUDE_GAIN))  # m/s2/sqrt(Hz)
ACCEL_BIAS_PROCESS_WALK = 10.0 * ACCEL_BIAS_WALK  # m/s2/sqrt(s)
# Barometer as the filter sees it at 200 Hz: each 8 Hz conversion repeats 25 times, so its
# 4.2 cm weigh as sqrt(25) x 4.2 = 21 cm per fused sample (its slow drift is left to the ToF).
BARO_ALTITUDE_NOISE = (BARO_PRESSURE_NOISE / (AIR_DENSITY * STANDARD_GRAVITY)
                       * math.sqrt(SENSOR_RATE * BARO_SAMPLE_PERIOD))  # m per sample
INITIAL_POSITION_STD = 0.05  # m, start position known to a few cm (placed by hand)
INITIAL_VELOCITY_STD = 0.05  # m/s, at rest

# ----- disturbances (ROBOT.md section 1: yaw drift from assembly imbalance) --------------------
# Yaw torque: a module's lift tilted by delta about its arm (assembly tolerance, assumed 0.5 deg)
# has the tangential part F sin(delta) at the arm L: with the hover lift m g / 3 = 0.122 N,
# M_Z = 0.0808 m x 0.122 N x sin(0.5 deg) = 8.6e-5 N.m.
YAW_IMBALANCE_TILT = math.radians(0.5)  # rad, assumed
YAW_TORQUE = ARM_LENGTH * MASS * STANDARD_GRAVITY / MODULE_COUNT * math.sin(YAW_IMBALANCE_TILT)
# Yaw damping that bounds the drift (the airframe's drag acts at the centre of mass only, so it
# does not damp yaw): the linear drag c_D carried by the modules on their tangential speed w L,
# c_yaw = c_D L^2 = 4.6e-4 N.m.s/rad: the drift settles at M_Z / c_yaw = 0.19 rad/s = 11 deg/s
# with the time constant Izz / c_yaw = 0.35 s.
YAW_DAMPING = DRAG_COEFFICIENT * ARM_LENGTH ** 2  # N.m.s/rad
YAW_TORQUE_VARIATION = 0.2 * YAW_TORQUE  # N.m, stationary std of the slow variation (assumed)
YAW_TORQUE_CORRELATION_TIME = 2.0  # s, Ornstein-Uhlenbeck time constant (assumed)
# Turbulence: Dryden, MIL-F-8785C low-altitude form at its floor h = 10 ft (the robot flies lower):
# L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2; sigma_w = 0.1 W20,
# sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in ft); "light" W20 = 15 kt.
_DRYDEN_ALTITUDE_FT = 10.0  # ft
_DRYDEN_SCALE = 0.177 + 0.000823 * _DRYDEN_ALTITUDE_FT  # 1
_FOOT = 0.3048  # m
_W20 = 15.0 * 1852.0 / 3600.0  # m/s, wind at 20 ft in light turbulence
GUST_INTENSITY = (0.1 * _W20 / _DRYDEN_SCALE ** 0.4,) * 2 + (0.1 * _W20,)  # m/s, 1.51, 1.51, 0.77
GUST_LENGTH_SCALE = ((_DRYDEN_ALTITUDE_FT / _DRYDEN_SCALE ** 1.2 * _FOOT,) * 2
                     + (_DRYDEN_ALTITUDE_FT * _FOOT,))  # m, 23.0, 23.0, 3.05
# Dryden's filters advance at the speed V of the air past the vehicle (frozen turbulence); a
# hovering robot in a calm mean wind still crosses eddies at its own speed: at least 1 m/s.
GUST_MIN_ADVECTION_SPEED = 1.0  # m/s, assumed
# Indoors (where the prototype flew its experiments) the air moves far less than outdoors:
# ASHRAE Standard 55 takes 0.2 m/s as the draught limit of an occupied room, the scale of
# ventilation currents; the flight scenarios use it as the horizontal gust intensity, half as
# much vertically, with the same Dryden shaping.
INDOOR_GUST_INTENSITY = (0.2, 0.2, 0.1)  # m/s

# ----- crawling (ROBOT.md section 5) ----------------------------------------------------------
MAX_CRAWL_SPEED = 0.054  # m/s, top crawl speed 5.4 cm/s

# ----- crawl (ROBOT.md section 5; components/crawl.py, crawl_model.py, CRAWL_NOTES.md) ---------
# Ground-mode drive limit. ROBOT.md: "a maximum throttle of half the hover throttle". Read
# literally on the throttle map, thr = 0.553 / 2 = 0.277 flaps at 4.5 Hz: the modules then shake
# the body with 22 mN radially (6 % of the weight) and the side model below does not move at
# all, against the measured 5.4 cm/s. The ground controller (ROBOT.md section 4) commands
# frequencies, f_left = o_d + o_psi: the limit is read as half the hover flapping frequency,
# 8.64 Hz, throttle 0.353 on the map. (Half the hover PWM above the dead zone, thr 0.378, would
# give 9.9 Hz.) Consequences followed through: the crawl speed is calibrated at 8.64 Hz and the
# crawl endurance is that of two modules at 8.64 Hz.
GROUND_MAX_FREQUENCY = HOVER_FREQUENCY / 2.0  # Hz, 8.64
GROUND_MAX_THROTTLE = float(map_throttle(GROUND_MAX_FREQUENCY, THROTTLE_MAP))  # 1, 0.353
# Side model (crawl_model.py): half the body per front leg. Pitch inertia from the mass budget,
# Iyy = 8.34e-5 kg.m2: radius of gyration sqrt(Iyy / m) = 4.7 cm (CRAWL_NOTES: "near 6 cm" was
# its own layout; the modules far out set it).
CRAWL_PITCH_INERTIA = INERTIA[4]  # kg.m2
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
CRAWL_HIP_HEIGHT = -5.13e-3  # m, where the legs leave the brackets
CRAWL_FORCE_HEIGHT = -9.95e-3  # m, where the bracket arms pass the module force (V_R) on
# beta: front legs' chord tilted backward from the vertical (the foot behind the hip).
CRAWL_LEG_INCLINATION = math.radians(16.17)  # rad
# Legs: carbon rods (pultruded, E = 135 GPa) on compliant supports. Across the chord (hip to
# foot) a rod bends as a cantilever, k = 3 E I / l^3, I = pi d^4 / 64; along it the rod is rigid
# and the support gives way: k = static load / support sag. Diameters and sags are fitted.
LEG_ROD_MODULUS = 135e9  # Pa
FRONT_LEG_ROD_DIAMETER = 0.3684e-3  # m, k = 10.4 N/m, 2.3x below its buckling load
REAR_LEG_ROD_DIAMETER = 0.4414e-3  # m, k = 32.8 N/m
FRONT_LEG_SUPPORT_SAG = 0.841e-3  # m, under W / 3: k = 145 N/m
REAR_LEG_SUPPORT_SAG = 0.1621e-3  # m, under W / 3: k = 754 N/m
_FRONT_FOOT_Z = MODULE_HEIGHT - LEG_HEIGHT  # m, front feet below the centre of mass
_FRONT_CHORD = (CRAWL_HIP_HEIGHT - _FRONT_FOOT_Z) / math.cos(CRAWL_LEG_INCLINATION)  # m, 32.7 mm
_REAR_CHORD = CRAWL_HIP_HEIGHT - _FRONT_FOOT_Z - REAR_LEG_RAISE  # m, 28.5 mm


def _rod_bending_stiffness(diameter: float, length: float) -> float:
    """Tip stiffness (N/m) of a clamped carbon rod, 3 E I / l^3."""
    return 3.0 * LEG_ROD_MODULUS * math.pi * diameter ** 4 / 64.0 / length ** 3


_LEG_LOAD = MASS * STANDARD_GRAVITY / 3.0  # N, each leg at rest (feet at the centroid's corners)
FRONT_LEG_BENDING_STIFFNESS = _rod_bending_stiffness(FRONT_LEG_ROD_DIAMETER, _FRONT_CHORD)  # N/m
REAR_LEG_BENDING_STIFFNESS = _rod_bending_stiffness(REAR_LEG_ROD_DIAMETER, _REAR_CHORD)  # N/m
FRONT_LEG_AXIAL_STIFFNESS = _LEG_LOAD / FRONT_LEG_SUPPORT_SAG  # N/m
REAR_LEG_AXIAL_STIFFNESS = _LEG_LOAD / REAR_LEG_SUPPORT_SAG  # N/m
# Damping ratios (c = 2 zeta sqrt(k N / g) per leg), fitted: low, as in carbon rods and flexure
# supports (loss factors ~1 %); rubber supports would damp the gait out.
LEG_SUPPORT_DAMPING_RATIO = 0.00473  # 1, along the legs
LEG_ROD_DAMPING_RATIO = 0.0083  # 1, across the legs
# Moving mass at a foot: a clamped rod's equivalent tip mass, 33/140 of the leg's 0.5 g budget.
FRONT_FOOT_MASS = 33.0 / 140.0 * 0.5e-3  # kg
REAR_FOOT_MASS = 33.0 / 140.0 * 0.5e-3  # kg
CRAWL_FOOT_RADIUS = 0.5e-3  # m, rod tip with its bead of glue
# Planar motion from the two sides. Feet at (a, +-w/2) and (-b, 0) from the centre of mass
# (a = L cos 60 = b / 2, w = 2 L sin 60), each with the same mean friction gradient c along and
# across (equal loads, W / 3 each). Yaw balance of a steady turn r with side speeds v_L, v_R:
# (w / 2) c (v_R - v_L) = r [c w^2 / 2 + c (2 a^2 + b^2)], and the lateral forces cancel
# (2 a = b: the centre of mass is the feet's centroid), so r = (v_R - v_L) / b_eff with
# b_eff = w + 2 (2 a^2 + b^2) / w = 2 sqrt(3) L = 2 w = 0.28 m: the rear foot's drag halves the
# turn of a two-track vehicle.
CRAWL_YAW_TRACK = 4.0 * ARM_LENGTH * math.sin(ARM_ANGLE)  # m, b_eff
# Lag: the side speeds are means over the last beat, so the planar motion is not resolved
# faster than one beat period at the drive limit.
CRAWL_SPEED_LAG = 1.0 / GROUND_MAX_FREQUENCY  # s, tau, 0.116
# Numerics (CRAWL_NOTES): step 1e-4 s (here 2e-4, 1e-4 and 5e-5 s agree within ~2 %, the beat
# mean's own scatter; tests/test_crawl.py); collision slop 1e-5 m; 6 solver iterations (6, 10
# and 20 give the same speeds to 0.01 cm/s, 4 do not); beat means sampled every 5 ms (the same
# speeds and loads as every 1 ms: 23 samples a beat at the limit), window at most 0.5 s.
CRAWL_STEP = 1.0e-4  # s
CRAWL_SOLVER_ITERATIONS = 6  # 1
CRAWL_COLLISION_SLOP = 1.0e-5  # m
CRAWL_SAMPLE_INTERVAL = 5.0e-3  # s
CRAWL_MAX_AVERAGE_WINDOW = 0.5  # s
# Table mode: grid (f_side, f_back) over [0, GROUND_MAX_FREQUENCY] (0.27 Hz along f_side, to
# resolve the onset), steady runs of the side model; the first build takes ~17 s, then cached.
CRAWL_TABLE_POINTS = (33, 5)  # 1
CRAWL_TABLE_SETTLE = 1.5  # s
CRAWL_TABLE_AVERAGE = 1.0  # s

# ----- control (ROBOT.md sections 1, 4; tests/test_control.py checks the margins) --------------
# Design model of every loop: a command reaches the body through a first-order lag (the motor's
# spin-up; "tens of ms") and a delay (the 100 Hz zero-order hold, h/2, plus sensing and
# estimation). Torques are commanded as inertia x angular acceleration, so attitude gains are per
# unit inertia (1/s, 1/s2). Loops are designed from the inside out, each outer gain
# CONTROL_LOOP_SEPARATION times below the loop it commands, so that loop looks like 1 to it.
# Targets on the design model: phase margin >= 45 deg, gain margin >= 8 dB.
CONTROL_ACTUATOR_LAG = SPIN_UP_TIME_CONSTANT  # s, the motor's spin-up time constant at hover, 40 ms
CONTROL_LOOP_DELAY = 0.5 / CONTROL_RATE + 0.005  # s, h/2 + 5 ms of sensing and estimation
CONTROL_LOOP_SEPARATION = 3.0  # 1, bandwidth ratio between nested loops
CONTROL_DERIVATIVE_FILTER = 0.010  # s, filter of every D term: pole at 100 rad/s, 5x the rate loop
# Torque authority at hover trim (constant total lift): each module lifts m g / 3 and has dF to
# spare. Roll u2 = sin(a) L (F3 - F2) reaches +-2 sin(a) L dF; pitch u3 = L (cos(a) (F2 + F3) - F1)
# reaches 3 L dF one way but (1 + cos a) L dF the other, the smaller bounding both ways.
_SPARE_LIFT = MAX_LIFT - MASS * STANDARD_GRAVITY / MODULE_COUNT  # N per module, 0.055
MAX_TORQUE = (2.0 * math.sin(ARM_ANGLE) * ARM_LENGTH * _SPARE_LIFT,
              (1.0 + math.cos(ARM_ANGLE)) * ARM_LENGTH * _SPARE_LIFT)  # N.m, (7.7e-3, 6.7e-3)
ROLL_PITCH_INERTIA = (INERTIA[0], INERTIA[4])  # kg.m2, Ixx, Iyy of the mass budget

# Rate loop (cascade, roll and pitch): PID with D on the measured rate. With the lag alone the
# plant is 1/(s (tau s + 1)); the closed-loop polynomial tau s^3 + (1 + k_d) s^2 + k_p s + k_i is
# placed at tau (s + a)(s^2 + 2 zeta w s + w^2). w = 20 rad/s is about the fastest that keeps the
# margins once the delay is added (crossover 19.5 rad/s, 52 deg, 15 dB); a = 5 rad/s is the
# integrator's slow pole, which trims the assembly imbalance.
ATTITUDE_RATE_BANDWIDTH = 20.0  # rad/s, w
ATTITUDE_RATE_DAMPING = 0.8  # 1, zeta
ATTITUDE_RATE_INTEGRAL_POLE = 5.0  # rad/s, a
ATTITUDE_RATE_KP = CONTROL_ACTUATOR_LAG * (
    2.0 * ATTITUDE_RATE_DAMPING * ATTITUDE_RATE_BANDWIDTH * ATTITUDE_RATE_INTEGRAL_POLE
    + ATTITUDE_RATE_BANDWIDTH ** 2)  # 1/s, 22.4
ATTITUDE_RATE_KI = (CONTROL_ACTUATOR_LAG * ATTITUDE_RATE_INTEGRAL_POLE
                    * ATTITUDE_RATE_BANDWIDTH ** 2)  # 1/s2, 80
ATTITUDE_RATE_KD = CONTROL_ACTUATOR_LAG * (
    ATTITUDE_RATE_INTEGRAL_POLE + 2.0 * ATTITUDE_RATE_DAMPING * ATTITUDE_RATE_BANDWIDTH) - 1.0  # 1
# Rate setpoint limit: a full-limit rate error just uses the torque authority (4.2, 3.6 rad/s).
MAX_BODY_RATE = tuple(t / i / ATTITUDE_RATE_KP for t, i in zip(MAX_TORQUE, ROLL_PITCH_INERTIA))
# Angle loop: P only, 3x below the rate loop (6.7 1/s; crossover 8.4 rad/s, 59 deg, 9.6 dB). No
# I: the rate integrator already zeroes the steady angle error under a constant torque; no D:
# the rate loop is the angle's D.
ATTITUDE_ANGLE_KP = ATTITUDE_RATE_BANDWIDTH / CONTROL_LOOP_SEPARATION  # 1/s

# Horizontal cascade (remote-control position hold): acceleration -> tilt -> attitude loop ->
# v' = a - (c_D / m) v. Velocity PI with k_p 3x below the angle loop's (2.2 1/s; crossover 1.4
# rad/s with the drag, 110 deg; 59 deg without drag) and its zero at k_p / 4 (the I holds the
# tilt against wind or trim bias; the drag is not cancelled); position P 3x lower again
# (0.74 1/s; crossover 0.54 rad/s, 66 deg).
POSITION_VELOCITY_KP = ATTITUDE_ANGLE_KP / CONTROL_LOOP_SEPARATION  # 1/s
POSITION_VELOCITY_KI = POSITION_VELOCITY_KP ** 2 / 4.0  # 1/s2
POSITION_KP = POSITION_VELOCITY_KP / CONTROL_LOOP_SEPARATION  # 1/s
# Vertical: the lift acts through the lag alone (no attitude loop between): velocity PI with
# k_p = 4 1/s (crossover 3.7 rad/s, 91 deg), zero at k_p / 4; altitude P 3x lower (1.33 1/s;
# crossover 1.1 rad/s, 70 deg).
VERTICAL_VELOCITY_KP = 4.0  # 1/s
VERTICAL_VELOCITY_KI = VERTICAL_VELOCITY_KP ** 2 / 4.0  # 1/s2
VERTICAL_POSITION_KP = VERTICAL_VELOCITY_KP / CONTROL_LOOP_SEPARATION  # 1/s
# Limits: 30 deg of tilt (full lift holds altitude up to ~46 deg; at 30 deg hover takes 0.42 N of
# the 0.53 N, leaving 0.11 N for attitude and climb); half the climb authority at zero tilt
# (FULL_LIFT / m - g = 4.4 m/s2) for vertical acceleration; indoor speeds.
MAX_TILT = math.radians(30.0)  # rad
MAX_VERTICAL_ACCELERATION = 0.5 * (FULL_LIFT / MASS - STANDARD_GRAVITY)  # m/s2, 2.2
MAX_HORIZONTAL_SPEED = 1.0  # m/s, position hold indoors (the airframe reaches 5.5)
MAX_CLIMB_RATE = 1.0  # m/s, up or down, altitude hold and position hold

# SE(3) (trajectory mode): [u2, u3] = -K_R e_R - K_w e_w is a PD whose D acts on w alone (w_des
# comes from the reference jerk, not from the feedback), with no integrator: the attitude
# follows R_des as k_R / (s^2 + k_w s + k_R), slower than the cascade. K_R = J k_R, K_w = J k_w,
# the pair critically damped at w_R (k_R = w_R^2, k_w = 2 w_R; loop crossover ~k_w): w_R = 5.5
# rad/s keeps 46 deg and 18 dB (crossover 10.5 rad/s); the attitude's closed-loop bandwidth is
# then 3.9 rad/s. Yaw entries 0: the third row cannot be actuated and is dropped.
SE3_ATTITUDE_FREQUENCY = 5.5  # rad/s, w_R
SE3_ATTITUDE_GAIN = (SE3_ATTITUDE_FREQUENCY ** 2,) * 2 + (0.0,)  # 1/s2, k_R
SE3_RATE_GAIN = (2.0 * SE3_ATTITUDE_FREQUENCY,) * 2 + (0.0,)  # 1/s, k_w
# Position: m e'' = -K_p e - K_v e' per axis, K_p = m w_n^2, K_v = 2 zeta m w_n. Horizontally the
# drag pole (c_D / m = 1.9 rad/s) supplies much of the phase, and the drag is only calibrated, so
# w_n = 1.5 rad/s is the fastest that keeps 45 deg and 10 dB with half the drag (49 deg, 12 dB;
# with the full drag crossover 1.7 rad/s, 2.3x below the attitude's bandwidth, 75 deg; still
# stable without drag, 24 deg, 9 dB). Vertically the lift acts through the lag alone: 2 zeta w_n
# = the vertical cascade's 4 1/s (crossover 3.8 rad/s, 83 deg). The law has no integrator and
# no drag feed-forward, so along a path at speed v it lags by ~c_D v / K_p (0.27 m/s -> 0.23 m):
# see Se3Controller.drag_feedforward.
SE3_POSITION_DAMPING = 0.8  # 1, zeta
SE3_HORIZONTAL_FREQUENCY = 1.5  # rad/s, w_n of x and y
SE3_VERTICAL_FREQUENCY = VERTICAL_VELOCITY_KP / (2.0 * SE3_POSITION_DAMPING)  # rad/s, z: 2.5
_SE3_FREQUENCIES = (SE3_HORIZONTAL_FREQUENCY,) * 2 + (SE3_VERTICAL_FREQUENCY,)
SE3_POSITION_GAIN = tuple(MASS * w ** 2 for w in _SE3_FREQUENCIES)  # N/m, K_p (0.084, 0.234 z)
SE3_VELOCITY_GAIN = tuple(2.0 * SE3_POSITION_DAMPING * MASS * w
                          for w in _SE3_FREQUENCIES)  # N.s/m, K_v (0.090, 0.150 z)
SE3_THRUST_FLOOR = 0.1 * MASS * STANDARD_GRAVITY  # N, least u1 in m/u1 of w_des (free fall)
# Optional integral action on e_p (not in ROBOT.md's law, off by default): its corner a quarter
# of each axis's w_n, K_i = K_p w_n / 4, keeps the phase it costs at the crossover near 14 deg;
# its force is bounded to a fifth of the weight, the size of model mismatch it is there to carry
# (thrust map against the cell's motor, drag calibration).
SE3_INTEGRAL_GAIN = tuple(k * w / 4.0 for k, w in zip(SE3_POSITION_GAIN, _SE3_FREQUENCIES))  # N/(m.s)
SE3_MAX_INTEGRAL_FORCE = 0.2 * MASS * STANDARD_GRAVITY  # N

# Ground mode (ROBOT.md section 4; components/control/ground.py). The plant is the gait of the
# crawl section: no motion below the onset, CRAWL_ONSET_FREQUENCY (side model, crawl-map), and
# the plateau, ~5.4 cm/s, from ~0.3 Hz above it to the drive limit: a dead band and a steep
# step, not a linear gain. The distance loop drives at the limit until the target is
# GROUND_FULL_DRIVE_DISTANCE away (pure pursuit of a look-ahead point farther than that cruises
# at the limit) and stops inside the dead band, at d = f_onset / K_p,d = 4.3 cm. The heading loop
# steers with the differential 2 o_psi: from the plateau (both sides at the limit) to one side at
# the onset, 2 o_psi = f_max - f_onset, is the whole steering range (beyond it the slow side only
# stops: the turn of a pivot, (v_R - 0) / b_eff = 11 deg/s); K_p,psi puts the end of that
# range at GROUND_FULL_TURN_HEADING of heading error. The integral supplies the differential a
# curve needs at zero error; its time constant, GROUND_HEADING_INTEGRAL_TIME, is a few times
# the heading loop's own (a full turn corrects the full-turn error in 10 deg / 11 deg/s ~ 1 s).
CRAWL_ONSET_FREQUENCY = 7.4  # Hz, the side model's onset of motion (tests/test_crawl.py)
GROUND_FULL_DRIVE_DISTANCE = 0.05  # m
GROUND_DISTANCE_KP = GROUND_MAX_FREQUENCY / GROUND_FULL_DRIVE_DISTANCE  # Hz/m, 173
GROUND_FULL_TURN_HEADING = math.radians(10.0)  # rad
GROUND_HEADING_KP = ((GROUND_MAX_FREQUENCY - CRAWL_ONSET_FREQUENCY) / 2.0
                     / GROUND_FULL_TURN_HEADING)  # Hz/rad, 3.55
GROUND_HEADING_INTEGRAL_TIME = 4.0  # s
# Arrival: closer than the distance loop's stop in the dead band (4.3 cm) plus the motion-capture
# jitter, the target counts as reached and the drive goes off (a bearing from closer than the
# body's own size, L = 81 mm, turns with every millimetre of noise).
GROUND_ARRIVAL_RADIUS = 0.05  # m
# Path following (components/ground_path.py), pure pursuit. The look-ahead point sits beyond the
# full-drive distance, so the robot cruises at the drive limit along a path, and about one arm
# length L ahead, so the bearing to it is steady against the motion-capture jitter (~0.1 mm:
# 1 mrad) yet a turn of the path is seen ~2 s before the robot reaches it at 5 cm/s. The nearest
# point is searched within GROUND_PATH_SEARCH_REACH of arc length of the last one: the robot
# covers 0.5 mm a step, and a figure-8's other branch is half a lap away.
GROUND_LOOK_AHEAD = 0.10  # m
GROUND_PATH_SEARCH_REACH = 0.30  # m
# The figure-8 of the ground experiment (ROBOT.md 7.6; the paper gives no size): the Gerono
# figure-8 of half-length 1.5 m and half-width 0.5 m, 3 m x 1 m, a mocap arena's floor, 7.7 m a
# lap. Its tightest radius, 0.38 m, asks for v / R = 0.14 rad/s at 5.4 cm/s, within the
# differential's reach (a pivot turns at 0.19 rad/s).
FIGURE_EIGHT_SIZE = (1.5, 0.5)  # m, half-length, half-width
GROUND_HEADING_KI = GROUND_HEADING_KP / GROUND_HEADING_INTEGRAL_TIME  # Hz/(rad.s), 0.89

# Remote control: SBUS receiver (FrSky/Futaba convention), 11-bit channels.
SBUS_BITS = 11  # bits per channel
SBUS_RANGE = (172, 992, 1811)  # counts at full low, centre (1500 us), full high
SBUS_FRAME_PERIOD = 0.014  # s, one frame every 14 ms (non-high-speed mode); held between frames
RC_MAX_ANGLE = MAX_TILT  # rad, roll or pitch setpoint at full stick
RC_MAX_CLIMB_RATE = MAX_CLIMB_RATE  # m/s, climb rate at full throttle stick in altitude modes
