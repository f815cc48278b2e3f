name: ground_waypoints
description: >
  Waypoint following on the ground (docs/robot.md section 4, ground mode): each phase sets the
  GroundController's target and lasts until the controller reports it reached (within its 5 cm
  arrival radius, where it turns the drive off) and the robot has stopped. The
  pose comes from motion capture; the crawl runs in table mode. The robot starts facing -X_W
  (it crawls along -X_B) and visits three points, the last behind it, so it has to turn about.
  (phase_time > 0.5: the controller has seen the new target before its distance counts.)
extends: ground.yaml
stop: 120
components:
  crawl: {params: {mode: table}}
  ground: {type: GroundController, every: 2}
connections:
  - [mocap.measured_position, ground.position]
  - [mocap.yaw, ground.yaw]
  - [ground.frequency_command, drive.frequency_command]
phases:
  - {name: ahead, set: {ground.target: [-0.4, 0.15]}, until: "phase_time > 0.5 and ground.arrived > 0.5 and norm(airframe.velocity[1], airframe.velocity[2]) < 0.002", timeout: 40}
  - {name: left, set: {ground.target: [-0.5, 0.5]}, until: "phase_time > 0.5 and ground.arrived > 0.5 and norm(airframe.velocity[1], airframe.velocity[2]) < 0.002", timeout: 40}
  - {name: back, set: {ground.target: [0.0, 0.2]}, until: "phase_time > 0.5 and ground.arrived > 0.5 and norm(airframe.velocity[1], airframe.velocity[2]) < 0.002", timeout: 40}
metrics:
  ahead_miss_m: {final: "norm(airframe.position[1] + 0.4, airframe.position[2] - 0.15)", phase: ahead}
  left_miss_m: {final: "norm(airframe.position[1] + 0.5, airframe.position[2] - 0.5)", phase: left}
  back_miss_m: {final: "norm(airframe.position[1], airframe.position[2] - 0.2)", phase: back}
  mission_time_s: {final: "time"}
