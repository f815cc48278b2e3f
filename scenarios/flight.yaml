name: flight
description: >
  The robot as it flies on board: the plant of base.yaml plus the MPU6500 IMU, SPL06
  barometer and optical-flow sensor sampled at 200 Hz, the estimator, the cascaded
  attitude/position PID and the mixer on the 100 Hz loop (every 2 communication steps of
  5 ms), the assembly-imbalance yaw torque and Dryden gusts at indoor intensity. It holds the position setpoint
  (unconnected: phases set it). The controllers stay disarmed until the estimator has aligned
  (the robot rests on the ground meanwhile), so no phase has to wait for it. Scenarios extend
  it with phases and metrics.
extends: base.yaml
components:
  imu: {type: Imu}
  barometer: {type: Barometer}
  flow: {type: OpticalFlow}
  estimator: {type: Estimator}
  position: {type: PositionController, every: 2}
  attitude: {type: AttitudeController, every: 2}
  mixer: {type: Mixer, every: 2}
  imbalance: {type: YawDisturbance, every: 4}  # slow processes at 50 Hz
  gust: {type: Gust, every: 4, params: {intensity: {card: INDOOR_GUST_INTENSITY}}}
connections:
  - [airframe.body_rates, imu.body_rates]
  - [airframe.specific_force, imu.specific_force]
  - [airframe.position, barometer.position]
  - [airframe.position, flow.position]
  - [airframe.velocity, flow.velocity]
  - [airframe.quaternion, flow.quaternion]
  - [airframe.body_rates, flow.body_rates]
  - [imu.gyro, estimator.gyro]
  - [imu.accel, estimator.accel]
  - [barometer.altitude, estimator.baro_altitude]
  - [flow.flow_velocity, estimator.flow_velocity]
  - [flow.height, estimator.flow_height]
  - [flow.valid, estimator.flow_valid]
  - [estimator.position, position.position]
  - [estimator.velocity, position.velocity]
  - [estimator.yaw, position.yaw]
  - [position.roll_setpoint, attitude.roll_setpoint]
  - [position.pitch_setpoint, attitude.pitch_setpoint]
  - [position.thrust_command, attitude.thrust_command]
  - [estimator.roll, attitude.roll]
  - [estimator.pitch, attitude.pitch]
  - [estimator.body_rates, attitude.body_rates]
  - [estimator.aligned, position.estimate_ready]  # held disarmed while the estimator aligns
  - [estimator.aligned, attitude.estimate_ready]
  - [attitude.thrust, mixer.thrust]
  - [attitude.torque, mixer.torque]
  - [mixer.throttle, actuator.throttle]
  - [battery.voltage, mixer.voltage]
  - [imbalance.yaw_torque, airframe.yaw_torque]
  - [gust.wind, airframe.wind]
record:
  signals: ["airframe.position", "airframe.velocity", "airframe.roll", "airframe.pitch",
            "airframe.yaw", "airframe.on_ground", "estimator.position", "estimator.roll",
            "estimator.pitch", "actuator.frequency", "battery.soc", "battery.voltage"]
  every: 0.01
