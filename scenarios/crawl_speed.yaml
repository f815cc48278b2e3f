name: crawl_speed
description: >
  docs/robot.md section 5's crawl facts measured on the coupled model (actuator -> pymunk crawl ->
  airframe traction, the online side models). The symmetric drive (left = right, back off)
  steps over its range in tenths of the ground-mode drive limit (half the hover frequency,
  8.64 Hz), 4 s a level; then a right-biased drive: the right module at the limit, the left
  at 80 % of it. Speeds are the airframe's own velocity along its crawling direction (-X_B),
  as 2 s means over whole beats, taken from 1 s into a level on (a new drive level first
  shifts the body on its legs by a millimetre or so as the lift changes their load: a
  settling, not crawling). top_speed_cmps and min_speed_cmps are over the sweep (negative
  would mean backward); turn_rate_dps is the yaw rate over the last 3 s of the biased drive
  (positive = counter-clockwise).
extends: ground.yaml
stop: 46
components:
  mocap: null  # the sweep is open loop: no pose needed
phases:
  - {name: drive_10, set: {drive.frequency_command: [0.0, 0.864, 0.864]}, duration: 4}
  - {name: drive_20, set: {drive.frequency_command: [0.0, 1.728, 1.728]}, duration: 4}
  - {name: drive_30, set: {drive.frequency_command: [0.0, 2.592, 2.592]}, duration: 4}
  - {name: drive_40, set: {drive.frequency_command: [0.0, 3.456, 3.456]}, duration: 4}
  - {name: drive_50, set: {drive.frequency_command: [0.0, 4.32, 4.32]}, duration: 4}
  - {name: drive_60, set: {drive.frequency_command: [0.0, 5.184, 5.184]}, duration: 4}
  - {name: drive_70, set: {drive.frequency_command: [0.0, 6.048, 6.048]}, duration: 4}
  - {name: drive_80, set: {drive.frequency_command: [0.0, 6.912, 6.912]}, duration: 4}
  - {name: drive_90, set: {drive.frequency_command: [0.0, 7.776, 7.776]}, duration: 4}
  - {name: drive_100, set: {drive.frequency_command: [0.0, 8.64, 8.64]}, duration: 4}
  - {name: right_bias, set: {drive.frequency_command: [0.0, 6.912, 8.64]}, duration: 6}
metrics:
  top_speed_cmps: {max: "-(airframe.velocity[1] * cos(airframe.yaw) + airframe.velocity[2] * sin(airframe.yaw))", average: 2, when: "time <= 40 and phase_time >= 3", unit: cm/s}
  min_speed_cmps: {min: "-(airframe.velocity[1] * cos(airframe.yaw) + airframe.velocity[2] * sin(airframe.yaw))", average: 2, when: "time <= 40 and phase_time >= 3", unit: cm/s}
  limit_speed_cmps: {final: "-(airframe.velocity[1] * cos(airframe.yaw) + airframe.velocity[2] * sin(airframe.yaw))", average: 2, phase: drive_100, unit: cm/s}
  turn_rate_dps: {final: "airframe.body_rates[3]", average: 3, phase: right_bias, unit: deg/s}
  biased_speed_cmps: {final: "-(airframe.velocity[1] * cos(airframe.yaw) + airframe.velocity[2] * sin(airframe.yaw))", average: 3, phase: right_bias, unit: cm/s}
