name: hover
description: >
  docs/robot.md experiment 7.2: hover at 1 m for 60 s with roll/pitch setpoints 0 under passive yaw
  drift, gusts and sensor noise. As on the prototype, the attitude loops hold roll and pitch at
  0 (the position controller's roll/pitch outputs are not wired) while the altitude loop holds
  1 m on the barometer/flow/IMU estimate; the horizontal position is free to drift. The robot
  takes off from the ground first; the metrics cover the 60 s hover phase.
extends: flight.yaml
stop: 75
disconnect: [attitude.roll_setpoint, attitude.pitch_setpoint]
components:
  # altitude hold only: the horizontal loops are off (their tilt would also skew the thrust's
  # tilt compensation), the vertical gains are the robot card's
  position: {params: {position_kp: [0.0, 0.0, {card: VERTICAL_POSITION_KP}],
                      velocity_kp: [0.0, 0.0, {card: VERTICAL_VELOCITY_KP}],
                      velocity_ki: [0.0, 0.0, {card: VERTICAL_VELOCITY_KI}]}}
phases:
  - {name: align, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
  - {name: climb, set: {position.armed: 1, attitude.armed: 1,
                        position.position_setpoint: [0.0, 0.0, 1.0]},
     until: "airframe.position[3] > 0.95", timeout: 8}
  - {name: settle, duration: 4}
  - {name: hover, duration: 60}
metrics:
  # prototype: docs/robot.md experiment 7.2's figures
  roll_rmse_deg: {rmse: airframe.roll, unit: deg, phase: hover, prototype: 4.78}
  pitch_rmse_deg: {rmse: airframe.pitch, unit: deg, phase: hover, prototype: 7.07}
  roll_max_deg: {max_abs: airframe.roll, unit: deg, phase: hover, prototype: 16.65}
  pitch_max_deg: {max_abs: airframe.pitch, unit: deg, phase: hover, prototype: 20.15}
  yaw_drift_deg_per_s: {mean: "airframe.body_rates[3]", unit: deg/s, phase: hover}
  horizontal_drift_m:
    max: "norm(airframe.position[1], airframe.position[2])"
    phase: hover
    note: "free by design, as on the prototype (roll/pitch setpoints 0, altitude hold only):
      how far it got from its take-off spot"
  altitude_rmse_m: {rmse: "airframe.position[3] - 1", phase: hover}
