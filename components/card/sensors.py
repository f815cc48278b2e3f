"""The avionics' sensors and the on-board estimator's tuning, from datasheets and design.

docs/robot.md section 1 names the sensors (MPU6500 IMU, SPL06 barometer, an optical-flow
sensor); section 10 says which parts and figures the card takes where the paper names none.

White-noise convention (components/models/noise.py): a one-sided noise density N sampled every
h, band-limited to the Nyquist frequency, has the per-sample std sigma = N sqrt(1/(2h)). At the
200 Hz sensor rate the gyro then shows 0.01 dps/rtHz x 10 rtHz = 0.1 dps rms (the datasheet's
total rms noise) and the accelerometer 300 ug/rtHz x 10 = 3 mg = 0.029 m/s2.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.quantity import Quantities, Quantity, card_names
from components.card.vehicle import SENSOR_RATE, STANDARD_GRAVITY

# ----- IMU ------------------------------------------------------------------------------------
# InvenSense MPU-6500, product specification PS-MPU-6500A-01 rev 1.1, electrical
# characteristics (gyroscope and accelerometer tables). Turn-on biases: the +- tolerances read as
# 3 sigma; the estimator's alignment at rest removes the gyro's, not the accelerometer's.
_MPU6500 = "MPU-6500 product specification PS-MPU-6500A-01"
GYRO_NOISE_DENSITY = Quantity(math.radians(0.01), "rad/s/sqrt(Hz)",
                              "gyro rate noise spectral density", _MPU6500 + ": 0.01 dps/rtHz",
                              valid=ranges.SPREAD)
GYRO_RANGE = Quantity(math.radians(2000.0), "rad/s", "gyro full-scale range",
                      _MPU6500 + ": +-2000 dps (FS_SEL = 3)",
                      valid=ranges.above(0.0, "a sensor reads within its full scale"))
GYRO_RESOLUTION = Quantity(GYRO_RANGE / 32768.0, "rad/s", "gyro ADC step, 0 for none",
                           _MPU6500 + ": 16-bit ADC, 16.4 LSB/dps",
                           valid=ranges.at_least(0.0, "an ADC step; 0: none"))
GYRO_TURN_ON_BIAS = Quantity(math.radians(5.0) / 3.0, "rad/s", "1-sigma gyro turn-on bias per axis",
                             _MPU6500 + ": initial ZRO tolerance +-5 dps as 3 sigma",
                             valid=ranges.SPREAD)
ACCEL_NOISE_DENSITY = Quantity(300e-6 * STANDARD_GRAVITY, "m/s2/sqrt(Hz)",
                               "accelerometer noise spectral density", _MPU6500 + ": 300 ug/rtHz",
                               valid=ranges.SPREAD)
ACCEL_RANGE = Quantity(16.0 * STANDARD_GRAVITY, "m/s2", "accelerometer full-scale range",
                       _MPU6500 + ": +-16 g (ACCEL_FS_SEL = 3)",
                       valid=ranges.above(0.0, "a sensor reads within its full scale"))
ACCEL_RESOLUTION = Quantity(ACCEL_RANGE / 32768.0, "m/s2", "accelerometer ADC step, 0 for none",
                            _MPU6500 + ": 2048 LSB/g",
                            valid=ranges.at_least(0.0, "an ADC step; 0: none"))
ACCEL_TURN_ON_BIAS = Quantity(0.060 * STANDARD_GRAVITY / 3.0, "m/s2",
                              "1-sigma accelerometer turn-on bias per axis",
                              _MPU6500 + ": zero-g tolerance +-60 mg as 3 sigma",
                              valid=ranges.SPREAD)
# Bias random walk: the datasheet gives no bias stability; assumed, the consumer-MEMS values of
# Kalibr's IMU noise-model examples (gyroscope_random_walk, accelerometer_random_walk).
_KALIBR = "assumed: consumer-MEMS values of Kalibr's IMU noise-model examples"
GYRO_BIAS_WALK = Quantity(4.0e-5, "rad/s/sqrt(s)", "gyro bias random walk (0.02 dps a minute)",
                          _KALIBR, valid=ranges.SPREAD)
ACCEL_BIAS_WALK = Quantity(2.0e-3, "m/s2/sqrt(s)",
                           "accelerometer bias random walk (1.6 mg a minute)", _KALIBR,
                           valid=ranges.SPREAD)

# ----- barometer ------------------------------------------------------------------------------
# Goertek SPL06-001 datasheet, pressure oversampling table: 64x ("high precision") gives 0.5 Pa
# rms in a 104.4 ms conversion; 8 conversions/s is the fastest background rate whose
# conversions fit in a second. A conversion averages over its 104 ms (group delay ~52 ms): a
# first-order lag of 0.05 s. Hydrostatics dp = -rho g dz with the ISA sea-level density:
# 0.5 Pa / (1.225 kg/m3 x 9.807 m/s2) = 4.2 cm rms of altitude.
_SPL06 = "SPL06-001 datasheet, 64x oversampling"
BARO_PRESSURE_NOISE = Quantity(0.5, "Pa", "rms noise of one conversion", _SPL06,
                               valid=ranges.SPREAD)
BARO_SAMPLE_PERIOD = Quantity(1.0 / 8.0, "s", "time between conversions; at most one per step",
                              _SPL06 + ": PM_RATE 8/s",
                              valid=ranges.above(0.0, "a conversion takes time"))
BARO_LAG = Quantity(0.05, "s", "first-order time constant of the conversion",
                    _SPL06 + ": a 104 ms average", valid=ranges.TIME_CONSTANT)
AIR_DENSITY = Quantity(1.225, "kg/m3", "rho of the hydrostatic conversion", "ISA sea level",
                       valid=ranges.above(0.0, "the altitude conversion divides by it"))
# Drift: the board warms through a flight; assumed 0.5 Pa (4 cm) rms after a 5 min flight.
BARO_DRIFT_WALK = Quantity(0.5 / math.sqrt(300.0), "Pa/sqrt(s)",
                           "random walk of the barometer's offset",
                           "assumed: 0.5 Pa rms after a 5 min flight", valid=ranges.SPREAD)

# ----- optical flow and ranger ----------------------------------------------------------------
# PixArt PMW3901 flow sensor + ST VL53L1X time-of-flight ranger (the Crazyflie Flow deck v2
# pair), looking down. PMW3901 datasheet: max flow rate 7.4 rad/s, 42 deg field of view,
# working range from 80 mm. Flow noise: Bitcraze fuses 100 Hz readings with a std of 2.0 counts x
# FLOW_RESOLUTION 0.1 = 0.2 pixel of thetapix / Npix = 0.71674 rad / 35 (crazyflie-firmware
# mm_flow.c, flowdeck_v1v2.c): 4.1 mrad per 10 ms, 0.41 rad/s at 100 Hz, a density of
# 0.41 / sqrt(50) = 0.058 rad/s/rtHz (0.58 rad/s per sample at 200 Hz: 0.58 m/s at 1 m).
FLOW_MAX_RATE = Quantity(7.4, "rad/s", "largest trackable flow", "PMW3901 datasheet",
                         valid=ranges.LIMIT)
FLOW_NOISE_DENSITY = Quantity(2.0 * 0.1 * (0.71674 / 35.0) / 0.01 / math.sqrt(0.5 / 0.01),
                              "rad/s/sqrt(Hz)", "white noise density of the angular flow rate",
                              "crazyflie-firmware's flow-deck noise model", valid=ranges.SPREAD)
# Valid range: from the PMW3901's 80 mm to 3 m (the VL53L1X reaches 4 m in the dark, less under
# ambient light; 3 m assumed indoors). The robot resting on its legs is below 80 mm: no flow.
FLOW_MIN_RANGE = Quantity(0.08, "m", "shortest valid flow range", "PMW3901 datasheet: 80 mm",
                          valid=ranges.at_least(0.0, "a distance"))
FLOW_MAX_RANGE = Quantity(3.0, "m", "longest valid flow range", "VL53L1X, assumed indoors",
                          valid=ranges.at_least(0.0, "a distance"))
# ToF noise, Bitcraze's VL53L1X model (crazyflie-firmware zranger2.c):
# std = std_a (1 + exp(k (d - point_a))), k = ln(std_b / std_a) / (point_b - point_a):
# 2.5 mm near the ground, 5 mm at 2.5 m, 0.2 m at 4 m.
RANGE_NOISE_MODEL = Quantities((0.0025, 2.5, 0.2, 4.0), "m",
                               "ToF noise (std_a, point_a, std_b, point_b), models.noise",
                               "crazyflie-firmware's VL53L1X model",
                               valid=ranges.above(0.0, "stds and distances; the model takes the "
                                                       "log of the stds' ratio"))

# ----- motion capture -------------------------------------------------------------------------
# Vicon / OptiTrack class, marker rigid body: sub-mm position jitter, ~0.5 mrad attitude jitter
# (assumed, class figures); latency: capture and processing (~3-5 ms) plus the radio link to the
# robot (~5 ms), assumed 10 ms.
_MOCAP = "assumed: Vicon / OptiTrack class figures"
MOCAP_POSITION_NOISE = Quantity(0.5e-3, "m", "1-sigma motion-capture position jitter per axis",
                                _MOCAP, valid=ranges.SPREAD)
MOCAP_ATTITUDE_NOISE = Quantity(0.5e-3, "rad", "1-sigma motion-capture attitude jitter per axis",
                                _MOCAP, valid=ranges.SPREAD)
MOCAP_LATENCY = Quantity(0.010, "s", "motion-capture delay to the robot",
                         "assumed: capture, processing and radio link",
                         valid=ranges.at_least(0.0, "a delay; 0: none"))

# ----- on-board fusion (components/estimator.py) ----------------------------------------------
# A Mahony explicit complementary filter for the attitude and a 9-state Kalman filter (position,
# velocity, accelerometer bias) for the rest. Alignment: at rest after power-up the gyro bias is
# the mean rate (0.5 s = 100 samples at 200 Hz leave 0.1 dps / 10 = 0.01 dps) and the tilt comes
# from the mean specific force.
ALIGNMENT_TIME = Quantity(0.5, "s", "rest after power-up for the gyro bias and tilt (0: none)",
                          "design: 0.01 dps of bias left",
                          valid=ranges.at_least(0.0, "a span of time; 0: no alignment"))
# Mahony: w = gyro - b + k_P e, b' = -k_I e, e = accelerometer (+ motion-capture) attitude error.
# Tilt error dynamics s^2 + k_P s + k_I: k_P = 0.5 1/s (2 s time constant: accelerations of a
# few seconds barely tilt the reference), k_I = 0.05 1/s2 (zeta = 1.1; the bias settles in ~7 s).
ATTITUDE_GAIN = Quantity(0.5, "1/s", "Mahony k_P", "design: 2 s time constant", valid=ranges.GAIN)
GYRO_BIAS_GAIN = Quantity(0.05, "1/s2", "Mahony k_I", "design: zeta = 1.1", valid=ranges.GAIN)
MOCAP_ATTITUDE_WEIGHT = Quantity(4.0, "1",
                                 "motion-capture attitude error weight against the accelerometer's",
                                 "design",
                                 valid=ranges.at_least(0.0, "a weight; 0: the motion capture's "
                                                            "attitude is not fused"))
# The (low-passed, below) specific force is a gravity reference only while the robot does not
# accelerate, |f| near 1 g: beyond +-10 % its direction is ignored. A full-tilt dash accelerates
# at up to 0.45 g for a second or two, when the direction is that of the thrust, not of gravity.
ACCEL_GATE = Quantity(0.10, "1", "|f| within g (1 +- gate): gravity reference",
                      "design: a fraction of g",
                      valid=ranges.at_least(0.0, "a tolerance about 1 g"))
# The gravity reference is the specific force low-passed first: the wings' lift swing at 2f
# (35-50 Hz, about +-10 m/s2 along Z_B at hover) would otherwise pass the gate only in part of
# its cycle and bias the tilt. tau = 0.1 s (1.6 Hz) damps 40 Hz 25-fold and is still 20 times
# faster than the attitude gain k_P = 0.5 /s lets the reference act.
ACCEL_REFERENCE_FILTER_TIME = Quantity(0.1, "s", "low-pass time constant of the gravity reference",
                                       "design: damps the 2f lift swing",
                                       valid=ranges.TIME_CONSTANT)
# Kalman process noise. Acceleration: the accelerometer's white noise plus what the attitude
# filter leaves: an attitude error delta tilts the rotated specific force by g delta; 0.5 deg of
# error, white at the filter's 2 s time constant, has the density g delta sqrt(2 x 2 s) = 0.17
# m/s2/rtHz (assumed error). Accelerometer bias: the IMU's walk, inflated x 10 for the slowly
# varying part of the attitude error that the bias state absorbs.
ATTITUDE_ERROR_ALLOWANCE = Quantity(math.radians(0.5), "rad",
                                    "attitude error the Kalman filter allows for", "assumed")
VELOCITY_PROCESS_DENSITY = Quantity(
    math.hypot(ACCEL_NOISE_DENSITY, STANDARD_GRAVITY * ATTITUDE_ERROR_ALLOWANCE
               * math.sqrt(2.0 / ATTITUDE_GAIN)), "m/s2/sqrt(Hz)",
    "process noise: white acceleration density", "accelerometer noise and attitude error",
    valid=ranges.SPREAD)
ACCEL_BIAS_PROCESS_WALK = Quantity(10.0 * ACCEL_BIAS_WALK, "m/s2/sqrt(s)",
                                   "process noise: accelerometer bias random walk",
                                   "the IMU's walk x 10", valid=ranges.SPREAD)
# Barometer as the filter sees it at 200 Hz: each 8 Hz conversion repeats 25 times, so its
# 4.2 cm weigh as sqrt(25) x 4.2 = 21 cm per fused sample (its slow drift is left to the ToF).
BARO_ALTITUDE_NOISE = Quantity(BARO_PRESSURE_NOISE / (AIR_DENSITY * STANDARD_GRAVITY)
                               * math.sqrt(SENSOR_RATE * BARO_SAMPLE_PERIOD), "m",
                               "barometer std per fused sample", "hydrostatics, repeated samples",
                               valid=ranges.above(0.0, "a filter's measurement noise: the update "
                                                       "divides by its variance"))
INITIAL_POSITION_STD = Quantity(0.05, "m", "initial position uncertainty",
                                "start position placed by hand, known to a few cm",
                                valid=ranges.SPREAD)
INITIAL_VELOCITY_STD = Quantity(0.05, "m/s", "initial velocity uncertainty", "at rest",
                                valid=ranges.SPREAD)

__all__ = card_names(globals())
