"""On-board and external sensors, one module per sensor (docs/robot.md section 1, avionics).

Each sensor is its own component whose inputs carry the names of the airframe outputs they read
(``airframe.body_rates -> imu.body_rates``) and whose noise figures come from the robot card's
"sensors" section (datasheet values with their sources). Randomness comes only from the
component's seeded ``rng``. A sensor samples once per step of its own: its sample rate is the
rate the scenario gives it (``every:`` times the communication step).

Modules: ``imu`` (Imu), ``barometer`` (Barometer), ``optical_flow`` (OpticalFlow),
``motion_capture`` (MotionCapture). Shared: ``frames`` (quaternions, rotations, Z-X-Y Euler
angles), ``noise`` (white-noise and random-walk scaling, first-order lag, Bitcraze's range-noise
model) and ``sampled`` (base of the sensors whose sample is one compiled law per step).
"""
