name: figure8_flow
description: >
  The figure-8 of figure8.yaml with the pose from the robot's own sensors instead of motion
  capture (docs/robot.md section 4: "pose from optical flow or motion capture"): the MPU6500 IMU and
  the optical-flow module feed the on-board estimator, whose position and yaw close the ground
  loop. A what-if: the card's PMW3901 reads from 80 mm and the robot stands 35 mm high, so
  here its range floor is lowered to 20 mm, as for a near-field flow lens, with the same noise
  model (the VL53L1X ranger also reads from ~40 mm). The robot rests 1 s, disarmed, while the
  estimator aligns (gyro bias, tilt). With no magnetometer the heading follows the gyro's bias
  walk, so the true path drifts off the estimated one: the referee measures how far.
extends: figure8.yaml
stop: null  # the sum of the phases: the align second plus the laps' 600 s
components:
  mocap: null
  imu: {type: Imu}
  flow: {type: OpticalFlow, params: {min_range: 0.02}}  # near-field: the what-if
  estimator: {type: Estimator, params: {initial_yaw: -2.5536, use_barometer: false}}
connections:
  - [airframe.body_rates, imu.body_rates]
  - [airframe.specific_force, imu.specific_force]
  - [airframe.position, flow.position]
  - [airframe.velocity, flow.velocity]
  - [airframe.quaternion, flow.quaternion]
  - [airframe.body_rates, flow.body_rates]
  - [imu.gyro, estimator.gyro]
  - [imu.accel, estimator.accel]
  - [flow.flow_velocity, estimator.flow_velocity]
  - [flow.height, estimator.flow_height]
  - [flow.valid, estimator.flow_valid]
  - [estimator.position, follower.position]
  - [estimator.position, ground.position]
  - [estimator.yaw, ground.yaw]
  - [estimator.aligned, ground.estimate_ready]  # held disarmed while the estimator aligns
phases:
  - {name: align, set: {ground.armed: 0.0}, duration: 1.0}
  - {name: laps, set: {ground.armed: 1.0}, until: "referee.laps >= 2", timeout: 600}
metrics:
  estimate_error_m:
    final: "norm(estimator.position[1] - airframe.position[1], estimator.position[2] - airframe.position[2])"
  heading_error_deg:  # wrapped to (-180, 180]
    final: "atan2(sin(estimator.yaw - airframe.yaw), cos(estimator.yaw - airframe.yaw))"
    unit: deg
