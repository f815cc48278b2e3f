"""The loops' design: the design model, the torque authority, the gains and limits.

docs/robot.md sections 1 and 4 give the loops (100 Hz; a cascaded attitude PID, a position
PID over a velocity PID, the SE(3) law, the ground-mode PID, the remote control); the gains are
designed here (tests/test_control.py checks the margins). Design model of every flight loop: a
command reaches the body through a first-order lag (the motor's spin-up; "tens of ms") and a
delay (the 100 Hz zero-order hold, h/2, plus sensing and estimation). Torques are commanded as
inertia x angular acceleration, so attitude gains are per unit inertia (1/s, 1/s2). Loops are
designed from the inside out, each outer gain CONTROL_LOOP_SEPARATION times below the loop it
commands, so that loop looks like 1 to it. Targets on the design model: phase margin >= 45 deg,
gain margin >= 8 dB.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.crawl import CRAWL_ONSET_FREQUENCY, GROUND_MAX_FREQUENCY
from components.card.mass_budget import INERTIA
from components.card.motor import SPIN_UP_TIME_CONSTANT
from components.card.quantity import Count, Quantities, Quantity, card_names
from components.card.vehicle import (ARM_ANGLE, ARM_LENGTH, CONTROL_RATE, FULL_LIFT, MASS,
                                     MAX_LIFT, MODULE_COUNT, STANDARD_GRAVITY)

_DESIGN = "loop design (tests/test_control.py)"
CONTROL_ACTUATOR_LAG = Quantity(SPIN_UP_TIME_CONSTANT, "s",
                                "design model's actuator lag: the spin-up at hover, 40 ms",
                                "the motor fit")
CONTROL_LOOP_DELAY = Quantity(0.5 / CONTROL_RATE + 0.005, "s",
                              "design model's delay: h/2 + 5 ms of sensing and estimation",
                              "docs/robot.md section 1: 100 Hz loop")
CONTROL_LOOP_SEPARATION = Quantity(3.0, "1", "bandwidth ratio between nested loops", _DESIGN)
CONTROL_DERIVATIVE_FILTER = Quantity(0.010, "s", "time constant of the D filters",
                                     "a pole at 100 rad/s, 5x the rate loop",
                                     valid=ranges.TIME_CONSTANT)
# Torque authority at hover trim (constant total lift): each module lifts m g / 3 and has dF to
# spare. Roll u2 = sin(a) L (F3 - F2) reaches +-2 sin(a) L dF; pitch u3 = L (cos(a) (F2 + F3) - F1)
# reaches 3 L dF one way but (1 + cos a) L dF the other, the smaller bounding both ways.
_SPARE_LIFT = MAX_LIFT - MASS * STANDARD_GRAVITY / MODULE_COUNT  # N per module, 0.055
MAX_TORQUE = Quantities((2.0 * math.sin(ARM_ANGLE) * ARM_LENGTH * _SPARE_LIFT,
                         (1.0 + math.cos(ARM_ANGLE)) * ARM_LENGTH * _SPARE_LIFT), "N.m",
                        "limit of u2, u3 (authority at hover: 7.7e-3, 6.7e-3)",
                        "the spare lift at hover (docs/robot.md section 2)", valid=ranges.LIMIT)
ROLL_PITCH_INERTIA = Quantities((INERTIA[0], INERTIA[4]), "kg.m2", "I_xx, I_yy", "mass budget",
                                valid=ranges.above(0.0, "a body's moments of inertia are positive"))

# Rate loop (cascade, roll and pitch): PID with D on the measured rate. With the lag alone the
# plant is 1/(s (tau s + 1)); the closed-loop polynomial tau s^3 + (1 + k_d) s^2 + k_p s + k_i is
# placed at tau (s + a)(s^2 + 2 zeta w s + w^2). w = 20 rad/s is about the fastest that keeps the
# margins once the delay is added (crossover 19.5 rad/s, 52 deg, 15 dB); a = 5 rad/s is the
# integrator's slow pole, which trims the assembly imbalance.
ATTITUDE_RATE_BANDWIDTH = Quantity(20.0, "rad/s", "w of the rate loop", _DESIGN)
ATTITUDE_RATE_DAMPING = Quantity(0.8, "1", "zeta of the rate loop", _DESIGN)
ATTITUDE_RATE_INTEGRAL_POLE = Quantity(5.0, "rad/s", "a: the rate integrator's slow pole",
                                       _DESIGN)
_RATE_POLES = "pole placement of the rate loop"
ATTITUDE_RATE_KP = Quantity(CONTROL_ACTUATOR_LAG * (
    2.0 * ATTITUDE_RATE_DAMPING * ATTITUDE_RATE_BANDWIDTH * ATTITUDE_RATE_INTEGRAL_POLE
    + ATTITUDE_RATE_BANDWIDTH ** 2), "1/s", "rate loop P (22.4)", _RATE_POLES,
    valid=ranges.FLIGHT_GAIN)
ATTITUDE_RATE_KI = Quantity(CONTROL_ACTUATOR_LAG * ATTITUDE_RATE_INTEGRAL_POLE
                            * ATTITUDE_RATE_BANDWIDTH ** 2, "1/s2", "rate loop I (80)",
                            _RATE_POLES, valid=ranges.FLIGHT_GAIN)
ATTITUDE_RATE_KD = Quantity(CONTROL_ACTUATOR_LAG * (
    ATTITUDE_RATE_INTEGRAL_POLE + 2.0 * ATTITUDE_RATE_DAMPING * ATTITUDE_RATE_BANDWIDTH) - 1.0,
    "1", "rate loop D (on the rate)", _RATE_POLES, valid=ranges.FLIGHT_GAIN)
# Rate setpoint limit: a full-limit rate error just uses the torque authority (4.2, 3.6 rad/s).
MAX_BODY_RATE = Quantities((t / i / ATTITUDE_RATE_KP
                            for t, i in zip(MAX_TORQUE, ROLL_PITCH_INERTIA)), "rad/s",
                           "limit of the p, q setpoints", "the torque authority",
                           valid=ranges.LIMIT)
# Angle loop: P only, 3x below the rate loop (6.7 1/s; crossover 8.4 rad/s, 59 deg, 9.6 dB). No
# I: the rate integrator already zeroes the steady angle error under a constant torque; no D:
# the rate loop is the angle's D.
ATTITUDE_ANGLE_KP = Quantity(ATTITUDE_RATE_BANDWIDTH / CONTROL_LOOP_SEPARATION, "1/s",
                             "angle loop P", _DESIGN, valid=ranges.FLIGHT_GAIN)

# Horizontal cascade (remote-control position hold): acceleration -> tilt -> attitude loop ->
# v' = a - (c_D / m) v. Velocity PI with k_p 3x below the angle loop's (2.2 1/s; crossover 1.4
# rad/s with the drag, 110 deg; 59 deg without drag) and its zero at k_p / 4 (the I holds the
# tilt against wind or trim bias; the drag is not cancelled); position P 3x lower again
# (0.74 1/s; crossover 0.54 rad/s, 66 deg).
POSITION_VELOCITY_KP = Quantity(ATTITUDE_ANGLE_KP / CONTROL_LOOP_SEPARATION, "1/s",
                                "horizontal velocity loop P", _DESIGN, valid=ranges.FLIGHT_GAIN)
POSITION_VELOCITY_KI = Quantity(POSITION_VELOCITY_KP ** 2 / 4.0, "1/s2",
                                "horizontal velocity loop I", _DESIGN + ": its zero at k_p / 4",
                                valid=ranges.FLIGHT_GAIN)
POSITION_KP = Quantity(POSITION_VELOCITY_KP / CONTROL_LOOP_SEPARATION, "1/s",
                       "horizontal position loop P", _DESIGN, valid=ranges.FLIGHT_GAIN)
# Vertical: the lift acts through the lag alone (no attitude loop between): velocity PI with
# k_p = 4 1/s (crossover 3.7 rad/s, 91 deg), zero at k_p / 4; altitude P 3x lower (1.33 1/s;
# crossover 1.1 rad/s, 70 deg).
VERTICAL_VELOCITY_KP = Quantity(4.0, "1/s", "vertical velocity loop P", _DESIGN,
                                valid=ranges.FLIGHT_GAIN)
VERTICAL_VELOCITY_KI = Quantity(VERTICAL_VELOCITY_KP ** 2 / 4.0, "1/s2",
                                "vertical velocity loop I", _DESIGN + ": its zero at k_p / 4",
                                valid=ranges.FLIGHT_GAIN)
VERTICAL_POSITION_KP = Quantity(VERTICAL_VELOCITY_KP / CONTROL_LOOP_SEPARATION, "1/s",
                                "altitude loop P", _DESIGN, valid=ranges.FLIGHT_GAIN)
# Limits: 30 deg of tilt (full lift holds altitude up to ~46 deg; at 30 deg hover takes 0.42 N of
# the 0.53 N, leaving 0.11 N for attitude and climb); half the climb authority at zero tilt
# (FULL_LIFT / m - g = 4.4 m/s2) for vertical acceleration; indoor speeds.
MAX_TILT = Quantity(math.radians(30.0), "rad", "limit of the tilt of Z_B",
                    "0.11 N left for attitude and climb",
                    valid=ranges.between(0.0, math.pi / 2.0, "a tilt of Z_B short of sideways: the "
                                                             "law takes its tangent",
                                                             high_strict=True))
MAX_VERTICAL_ACCELERATION = Quantity(0.5 * (FULL_LIFT / MASS - STANDARD_GRAVITY), "m/s2",
                                     "limit of the vertical acceleration command (2.2)",
                                     "half the climb authority at zero tilt", valid=ranges.LIMIT)
MAX_HORIZONTAL_SPEED = Quantity(1.0, "m/s", "limit of the horizontal velocity setpoint",
                                "position hold indoors (the airframe reaches 5.5)",
                                valid=ranges.LIMIT)
MAX_CLIMB_RATE = Quantity(1.0, "m/s", "limit of the vertical velocity setpoint",
                          "indoors, up or down", valid=ranges.LIMIT)

# SE(3) (trajectory mode): [u2, u3] = -K_R e_R - K_w e_w is a PD whose D acts on w alone (w_des
# comes from the reference jerk, not from the feedback), with no integrator: the attitude
# follows R_des as k_R / (s^2 + k_w s + k_R), slower than the cascade. K_R = J k_R, K_w = J k_w,
# the pair critically damped at w_R (k_R = w_R^2, k_w = 2 w_R; loop crossover ~k_w): w_R = 5.5
# rad/s keeps 46 deg and 18 dB (crossover 10.5 rad/s); the attitude's closed-loop bandwidth is
# then 3.9 rad/s. Yaw entries 0: the third row cannot be actuated and is dropped.
SE3_ATTITUDE_FREQUENCY = Quantity(5.5, "rad/s", "w_R of the SE(3) attitude", _DESIGN)
SE3_ATTITUDE_GAIN = Quantities((SE3_ATTITUDE_FREQUENCY ** 2,) * 2 + (0.0,), "1/s2",
                               "k_R, diagonal: K_R = J k_R", _DESIGN + ": k_R = w_R^2",
                               valid=ranges.FLIGHT_GAIN)
SE3_RATE_GAIN = Quantities((2.0 * SE3_ATTITUDE_FREQUENCY,) * 2 + (0.0,), "1/s",
                           "k_w, diagonal: K_w = J k_w", _DESIGN + ": k_w = 2 w_R",
                           valid=ranges.FLIGHT_GAIN)
# Position: m e'' = -K_p e - K_v e' per axis, K_p = m w_n^2, K_v = 2 zeta m w_n. Horizontally the
# drag pole (c_D / m = 1.9 rad/s) supplies much of the phase, and the drag is only calibrated, so
# w_n = 1.5 rad/s is the fastest that keeps 45 deg and 10 dB with half the drag (49 deg, 12 dB;
# with the full drag crossover 1.7 rad/s, 2.3x below the attitude's bandwidth, 75 deg; still
# stable without drag, 24 deg, 9 dB). Vertically the lift acts through the lag alone: 2 zeta w_n
# = the vertical cascade's 4 1/s (crossover 3.8 rad/s, 83 deg). The law has no integrator and
# no drag feed-forward, so along a path at speed v it lags by ~c_D v / K_p (0.27 m/s -> 0.23 m):
# see Se3Controller.drag_feedforward.
SE3_POSITION_DAMPING = Quantity(0.8, "1", "zeta of the SE(3) position", _DESIGN)
SE3_HORIZONTAL_FREQUENCY = Quantity(1.5, "rad/s", "w_n of x and y", _DESIGN)
SE3_VERTICAL_FREQUENCY = Quantity(VERTICAL_VELOCITY_KP / (2.0 * SE3_POSITION_DAMPING), "rad/s",
                                  "w_n of z (2.5)", _DESIGN + ": as the vertical cascade")
_SE3_FREQUENCIES = (SE3_HORIZONTAL_FREQUENCY,) * 2 + (SE3_VERTICAL_FREQUENCY,)
SE3_POSITION_GAIN = Quantities((MASS * w ** 2 for w in _SE3_FREQUENCIES), "N/m",
                               "K_p, diagonal (0.084, 0.234 z)", _DESIGN + ": K_p = m w_n^2",
                               valid=ranges.FLIGHT_GAIN)
SE3_VELOCITY_GAIN = Quantities((2.0 * SE3_POSITION_DAMPING * MASS * w for w in _SE3_FREQUENCIES),
                               "N.s/m", "K_v, diagonal (0.090, 0.150 z)",
                               _DESIGN + ": K_v = 2 zeta m w_n", valid=ranges.FLIGHT_GAIN)
SE3_THRUST_FLOOR = Quantity(0.1 * MASS * STANDARD_GRAVITY, "N", "least u1 in m/u1 and |F_des|",
                            "a tenth of the weight (free fall)",
                            valid=ranges.above(0.0, "m / u1 and the thrust direction divide by it"))
# Optional integral action on e_p (not in docs/robot.md's law, off by default): its corner a
# quarter of each axis's w_n, K_i = K_p w_n / 4, keeps the phase it costs at the crossover near
# 14 deg; its force is bounded to a fifth of the weight, the size of model mismatch it is there
# to carry (thrust map against the cell's motor, drag calibration).
SE3_INTEGRAL_GAIN = Quantities((k * w / 4.0 for k, w in zip(SE3_POSITION_GAIN, _SE3_FREQUENCIES)),
                               "N/(m.s)", "K_i, diagonal: the SE(3) law's integral extension",
                               "docs/robot.md section 10: K_i = K_p w_n / 4",
                               valid=ranges.FLIGHT_GAIN)
SE3_MAX_INTEGRAL_FORCE = Quantity(0.2 * MASS * STANDARD_GRAVITY, "N",
                                  "bound of each axis's integral force", "a fifth of the weight",
                                  valid=ranges.LIMIT)
# Optional integral action on e_R about X_B and Y_B (not in docs/robot.md's law, off by default).
# It trims what stays fixed in B while the yaw drifts, which the position integral in W sees as
# a force turning at the yaw rate: a gyro bias b left in the estimate holds the attitude off by
# k_w b / k_R, a centre of mass off its place puts a torque on it. Its corner sits inside the
# horizontal position loop, which sees the phase it costs: by the position integral's rule it
# is a quarter of that loop's w_n, k_I,R = k_R w_n,xy / 4 (0.375 rad/s, above the 0.19 rad/s of
# yaw drift it must follow; at w_R / 4 = 1.4 rad/s, on the x, y crossover, the horizontal
# margins fell to 8.7 dB / 41 deg, `triflap verify scenarios/track.yaml`). Its torque is
# bounded to a fifth of the authority, above both (1.08 mm of offset: 4.0e-4 N.m; 2 deg/s of
# bias through K_w: 3.1e-5 N.m).
SE3_ATTITUDE_INTEGRAL_GAIN = Quantities((SE3_ATTITUDE_FREQUENCY ** 2 * SE3_HORIZONTAL_FREQUENCY
                                         / 4.0,) * 2, "1/s3",
                                        "k_I,R about X_B, Y_B: the SE(3) law's attitude integral "
                                        "extension (K_I,R = J k_I,R)",
                                        "loop design: k_I,R = k_R w_n,xy / 4 (docs/robot.md "
                                        "10.1; margins: triflap verify scenarios/track.yaml)",
                                        valid=ranges.FLIGHT_GAIN)
SE3_MAX_INTEGRAL_TORQUE = Quantities((0.2 * t for t in MAX_TORQUE), "N.m",
                                     "bound of the attitude integral's torque about X_B, Y_B",
                                     "a fifth of the torque authority", valid=ranges.LIMIT)
# Optional force observer (not in docs/robot.md's law, off by default): d^' = w_o (m p'' -
# F_model - d^), subtracted from F_des. It takes out an external force slower than w_o that the
# position integral, in W, follows badly: the gusts' drag, a lift the model gets wrong, an
# estimated tilt that is wrong in B and so turns with the yaw. Vertically its model, the lift
# through the modules' lag, is the whole plant, and w_o is the axis's own w_n (altitude 62 deg,
# 26 dB). Horizontally the model leaves out the attitude loop between F_des and the tilt, so
# w_o stays at the integral's corner, w_n / 4 (x and y 55 deg, 12 dB with the attitude
# integral; `triflap verify scenarios/track.yaml`). Its force shares max_integral_force's bound.
SE3_OBSERVER_BANDWIDTH = Quantities((SE3_HORIZONTAL_FREQUENCY / 4.0,) * 2
                                    + (SE3_VERTICAL_FREQUENCY,), "rad/s",
                                    "w_o per axis: the SE(3) law's force observer extension",
                                    "loop design: w_n / 4 in x, y; w_n in z (docs/robot.md "
                                    "10.1; margins: triflap verify scenarios/track.yaml)",
                                    valid=ranges.FLIGHT_GAIN)

# ----- ground mode (docs/robot.md section 4; components/control/ground.py) --------------------
# The plant is the gait of the crawl: no motion below the onset, CRAWL_ONSET_FREQUENCY (side
# model, crawl-map), and the plateau, ~5.4 cm/s, from ~0.3 Hz above it to the drive limit: a dead
# band and a steep step, not a linear gain. The distance loop drives at the limit until the
# target is GROUND_FULL_DRIVE_DISTANCE away (pure pursuit of a look-ahead point farther than that
# cruises at the limit) and stops inside the dead band, at d = f_onset / K_p,d = 4.3 cm. The
# heading loop steers with the differential 2 o_psi: from the plateau (both sides at the limit)
# to one side at the onset, 2 o_psi = f_max - f_onset, is the whole steering range (beyond it
# the slow side only stops: the turn of a pivot, (v_R - 0) / b_eff = 11 deg/s); K_p,psi puts the
# end of that range at GROUND_FULL_TURN_HEADING of heading error. The integral supplies the
# differential a curve needs at zero error; its time constant, GROUND_HEADING_INTEGRAL_TIME, is
# a few times the heading loop's own (a full turn corrects the full-turn error in
# 10 deg / 11 deg/s ~ 1 s).
_GROUND = "ground loop design on the crawl's gait"
GROUND_FULL_DRIVE_DISTANCE = Quantity(0.05, "m", "distance from which the drive is full",
                                      _GROUND)
GROUND_DISTANCE_KP = Quantity(GROUND_MAX_FREQUENCY / GROUND_FULL_DRIVE_DISTANCE, "Hz/m",
                              "distance loop P (173)", _GROUND, valid=ranges.GAIN)
GROUND_FULL_TURN_HEADING = Quantity(math.radians(10.0), "rad",
                                    "heading error at the end of the steering range", _GROUND)
GROUND_HEADING_KP = Quantity((GROUND_MAX_FREQUENCY - CRAWL_ONSET_FREQUENCY) / 2.0
                             / GROUND_FULL_TURN_HEADING, "Hz/rad", "heading loop P (3.55)",
                             _GROUND, valid=ranges.GAIN)
GROUND_HEADING_INTEGRAL_TIME = Quantity(4.0, "s", "time constant of the heading integral",
                                        _GROUND + ": a few times the heading loop's")
GROUND_HEADING_KI = Quantity(GROUND_HEADING_KP / GROUND_HEADING_INTEGRAL_TIME, "Hz/(rad.s)",
                             "heading loop I (0.89)", _GROUND, valid=ranges.GAIN)
# Arrival: closer than the distance loop's stop in the dead band (4.3 cm) plus the motion-capture
# jitter, the target counts as reached and the drive goes off (a bearing from closer than the
# body's own size, L = 81 mm, turns with every millimetre of noise).
GROUND_ARRIVAL_RADIUS = Quantity(0.05, "m", "the target counts as reached this close: drive off",
                                 _GROUND + ": beyond the dead band's stop",
                                 valid=ranges.at_least(0.0, "a distance"))
# Path following (components/guidance/ground_path.py), pure pursuit. The look-ahead point sits
# beyond the full-drive distance, so the robot cruises at the drive limit along a path, and
# about one arm length L ahead, so the bearing to it is steady against the motion-capture jitter
# (~0.1 mm: 1 mrad) yet a turn of the path is seen ~2 s before the robot reaches it at 5 cm/s.
# The nearest point is searched within GROUND_PATH_SEARCH_REACH of arc length of the last one:
# the robot covers 0.5 mm a step, and a figure-8's other branch is half a lap away.
GROUND_LOOK_AHEAD = Quantity(0.10, "m", "arc length from the nearest point to the target",
                             "pure pursuit: about one arm length ahead",
                             valid=ranges.above(0.0, "the target leads the nearest point"))
GROUND_PATH_SEARCH_REACH = Quantity(0.30, "m",
                                    "the nearest point is searched this far along from the last",
                                    "well inside half a figure-8 lap",
                                    valid=ranges.above(0.0, "the search looks some way along"))
# The figure-8 of the ground experiment (docs/robot.md section 7.6; the paper gives no size):
# the Gerono figure-8 of half-length 1.5 m and half-width 0.5 m, 3 m x 1 m, a mocap arena's
# floor, 7.7 m a lap. Its tightest radius, 0.38 m, asks for v / R = 0.14 rad/s at 5.4 cm/s,
# within the differential's reach (a pivot turns at 0.19 rad/s).
FIGURE_EIGHT_SIZE = Quantities((1.5, 0.5), "m",
                               "figure8: half-length along X_W, half-width along Y_W",
                               "docs/robot.md section 10: 3 m x 1 m",
                               valid=ranges.above(0.0, "a figure-8 has a length and a width"))
# Crawl endurance (docs/robot.md section 7.8: crawling at a constant 5 cm/s): GroundPath's pacing
# mode moves the target at ENDURANCE_CRAWL_SPEED. The figure-8 above cannot be lapped at that
# pace: its 0.38 m lobes ask the two sides for more differential than the gait has above
# 5 cm/s, and at the full drive it averages 4.7 cm/s. Three times its size (9 m x 3 m, tightest
# radius 1.13 m, 23.2 m a lap) the robot keeps the pace on a full cell: it falls at most 0.18 m
# behind on a lobe and catches up on the straights (at twice the size, 0.25 m).
ENDURANCE_CRAWL_SPEED = Quantity(0.05, "m/s", "pace of the crawl-endurance run",
                                 "docs/robot.md section 7.8")
ENDURANCE_FIGURE_EIGHT_SIZE = Quantities((3.0 * size for size in FIGURE_EIGHT_SIZE), "m",
                                         "figure8 of the crawl-endurance run: half-length, "
                                         "half-width",
                                         "docs/robot.md section 10: three times "
                                         "FIGURE_EIGHT_SIZE, 9 m x 3 m")

# ----- remote control: SBUS receiver (FrSky/Futaba convention), 11-bit channels ---------------
_SBUS = "SBUS convention (FrSky/Futaba)"
SBUS_BITS = Count(11, "1", "bits per SBUS channel", _SBUS)
SBUS_RANGE = Quantities((172, 992, 1811), "1", "SBUS counts at low, centre (1500 us), high",
                        _SBUS,
                        valid=ranges.between(0, 2 ** SBUS_BITS - 1, "counts of an SBUS channel"))
SBUS_FRAME_PERIOD = Quantity(0.014, "s", "SBUS frame period; held between frames",
                             _SBUS + ": 14 ms, non-high-speed mode",
                             valid=ranges.above(0.0, "frames follow one another"))
RC_MAX_ANGLE = Quantity(MAX_TILT, "rad", "roll or pitch setpoint at full stick", "the tilt limit",
                        valid=ranges.LIMIT)
RC_MAX_CLIMB_RATE = Quantity(MAX_CLIMB_RATE, "m/s", "climb rate at full stick",
                             "the climb-rate limit",
                             valid=ranges.above(0.0, "the throttle stick's deflection is the "
                                                     "climb rate over it"))

__all__ = card_names(globals())
