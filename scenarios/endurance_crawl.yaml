name: endurance_crawl
description: >
  docs/robot.md experiment 7.8, crawling: from a full cell the robot crawls at a constant 5 cm/s
  under the ground PID, on motion capture, around a 9 m x 3 m figure-8 (three times experiment
  7.6's, whose 0.38 m lobes cannot be rounded at that pace: robot card,
  ENDURANCE_FIGURE_EIGHT_SIZE), the crawl in table mode. The follower's target is paced: it
  moves along the path at ENDURANCE_CRAWL_SPEED from the start (a moving carrot) and the
  distance loop holds the robot about 5 cm behind it. Criterion, the phase's end: the robot can
  no longer keep the pace once it is more than 0.5 m behind the carrot (follower.lag, arc
  length: 10 s at the pace, almost three times the 0.18 m a lobe costs on a full cell, from
  which the robot catches up on the straights), or the cell reaches its cut-off
  (battery.depleted); after 30 min the run fails. The endurance is a prediction of the battery,
  motor and crawl models, none of which is fitted to it. What sets it: the two side modules at
  the ground drive (8.64 Hz, the inner one less on a lobe) draw a winding current set mostly by
  the crank's dry friction, about 1.7 A each, at a duty of 0.29 on a full cell; FrequencyDrive
  raises the duty as the cell's voltage sags (0.42 at the end), so the cell current rises from
  1.1 to 1.5 A with the avionics' 120 mA (1.21 A on average). The drive never runs out of duty
  (8.64 Hz needs full duty only below 2.4 V), and loaded with 1.5 A the empty cell still gives
  3.1 V (its OCV of 3.27 V less 0.1 Ohm x 1.5 A), above the 3.0 V cut-off: the crawl uses the
  whole 380 mAh, and the cut-off that ends it is the charge running out, 1368 C / 1.21 A.
extends: ground.yaml
# 10 ms steps (ground.yaml: 5 ms) and the rates below keep the run within seconds of wall time;
# against 5 ms steps at ground.yaml's rates the endurance moves by 0.14 %, within the gait's
# scatter. Valid because the actuator's solution is exact for any step, the airframe keeps its
# 1 kHz RK4 inside each step, and the table crawl's lag (0.116 s, exact over a step with its
# inputs held) is sampled six times by the 50 Hz steps of the crawl and the ground PID
# (ground.yaml's every: 2). Motion capture runs at every step, 100 Hz, so that its 10 ms latency
# stays one sample.
step: 0.01
stop: 1800
components:
  # at the figure-8's centre, heading along it, atan2(2 w, a) = 33.7 deg, crawling along -X_B
  airframe: {params: {initial_position: [0.0, 0.0, 0.0], initial_yaw: -2.5536}}
  battery: {every: 2}  # 50 Hz, as in base.yaml
  crawl: {params: {mode: table}}
  # 25 Hz: at 5 cm/s the carrot moves 2 mm a sample, against the 5 cm the robot stays behind it
  follower: {type: GroundPath, every: 4,
             params: {shape: figure8, size: {card: ENDURANCE_FIGURE_EIGHT_SIZE},
                      pace: {card: ENDURANCE_CRAWL_SPEED}}}
  ground: {type: GroundController, every: 2}
connections:
  - [mocap.measured_position, follower.position]
  - [follower.target, ground.target]
  - [mocap.measured_position, ground.position]
  - [mocap.yaw, ground.yaw]
  - [ground.frequency_command, drive.frequency_command]
phases:
  - {name: crawl, until: "follower.lag > 0.5 or battery.depleted > 0.5", timeout: 1800}
record:
  signals: ["airframe.position", "airframe.yaw", "follower.target", "follower.lag",
            "follower.progress", "follower.crosstrack_error", "ground.frequency_command",
            "drive.throttle", "actuator.current", "actuator.total_current", "battery.*"]
  every: 0.5
metrics:
  crawl_endurance_min: {final: phase_time, phase: crawl, unit: min}
  mean_current_ma: {mean: actuator.total_current, phase: crawl, unit: mA}
  mean_speed_cmps: {final: "follower.progress / time", when: "time > 0", unit: cm/s}
  max_lag_m: {max: follower.lag, phase: crawl}
  final_duty: {final: "max(drive.throttle[2], drive.throttle[3])", phase: crawl}
  cell_cut_off: {final: battery.depleted, phase: crawl}  # 1: the cut-off ended it
