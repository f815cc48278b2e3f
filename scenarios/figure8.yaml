name: figure8
description: >
  docs/robot.md experiment 7.6: a figure-8 on the ground tracked with the ground PID. The path is
  the Gerono figure-8 of half-length 1.5 m and half-width 0.5 m (3 m x 1 m, 7.7 m a lap;
  tightest radius 0.38 m), around the origin; the robot starts at its centre, on its feet,
  heading along it. A GroundPath fed with the motion-capture pose gives the look-ahead point
  (pure pursuit, 0.1 m ahead), the GroundController turns distance and heading to the left and
  right module frequencies, FrequencyDrive to throttles. A second GroundPath, fed with the
  airframe's true position, referees: crosstrack_rmse_m is the RMS of the true distance to the
  path, laps the laps completed; the run ends after two laps (and fails if they take over
  600 s). The crawl runs in table mode (the same side model's steady
  speeds, precomputed and cached on disk; the stand-in of docs/robot.md section 8.6 for long runs; --set
  crawl.mode=online runs the pymunk models themselves, ~20x slower).
extends: ground.yaml
stop: 600  # the end is the phase's: two laps
components:
  # heading along the path at its centre, atan2(2 w, a) = 33.7 deg, crawling along -X_B: yaw - pi
  airframe: {params: {initial_position: [0.0, 0.0, 0.0], initial_yaw: -2.5536}}
  crawl: {params: {mode: table}}
  follower: {type: GroundPath, every: 2, params: {shape: figure8}}  # robot card FIGURE_EIGHT_SIZE
  ground: {type: GroundController, every: 2}
  referee: {type: GroundPath, params: {shape: figure8}}
connections:
  - [mocap.measured_position, follower.position]
  - [follower.target, ground.target]
  - [mocap.measured_position, ground.position]
  - [mocap.yaw, ground.yaw]
  - [ground.frequency_command, drive.frequency_command]
  - [airframe.position, referee.position]
phases:
  - {name: laps, until: "referee.laps >= 2", timeout: 600}  # two laps, or the run fails
record:
  signals: ["airframe.position", "airframe.yaw", "follower.target", "referee.crosstrack_error",
            "referee.progress", "referee.laps", "ground.frequency_command", "ground.heading_error",
            "crawl.forward_speed", "crawl.yaw_rate", "battery.soc"]
  every: 0.05
metrics:
  crosstrack_rmse_m: {rmse: "referee.crosstrack_error"}
  crosstrack_max_m: {max_abs: "referee.crosstrack_error"}
  laps: {final: "referee.laps"}
  lap_time_s: {final: "time / max(referee.laps, 1)"}
  mean_speed_cmps: {final: "referee.progress / time", when: "time > 0", unit: cm/s}
