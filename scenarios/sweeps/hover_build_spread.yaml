description: >
  The hover of docs/robot.md experiment 7.2 on hand-built robots: each sample draws every
  departure from the drawing within its tolerance (components/card/build.py, docs/robot.md
  section 11) and flies the hover twice, on two gust and noise seeds. Every range is the card's
  tolerance, from its source, never fitted to the prototype's figures.
scenario: ../hover.yaml
samples:
  count: 40
  seed: 11
  parameters:
    # LIFT_TOLERANCE: +-5 % per module (hand-made film wings)
    robot.module_lift_factor: {uniform: [0.95, 1.05], size: 3}
    # MOTOR_CONSTANT_TOLERANCE: +-10 % per motor (coreless motors' no-load speed)
    robot.motor_constant_factor: {uniform: [0.90, 1.10], size: 3}
    # COM_TOLERANCE: +-1.08 mm per axis (mass budget, parts placed by hand)
    robot.com_offset: {uniform: [-0.00108, 0.00108], size: 3}
    # ARM_ANGLE_TOLERANCE: 60 +- 1 deg
    robot.arm_angle: {uniform: [1.02974, 1.06465]}
    # IMU_MOUNTING_TOLERANCE: +-2.58 deg per axis (foam tape, MPU-6500 cross-axis)
    imu.mounting_angles: {uniform: [-0.045, 0.045], size: 3}
    # VIBRATION_FACTOR_RANGE: the card's amplitudes within a factor 2 either way
    robot.aero_vibration: {log_uniform: [2.0453e-4, 8.1811e-4]}
    robot.inertial_vibration: {log_uniform: [5.4864e-4, 2.19455e-3]}
seeds: [0, 1]
metrics: [roll_rmse_deg, pitch_rmse_deg, roll_max_deg, pitch_max_deg, yaw_drift_deg_per_s,
          altitude_rmse_m]
