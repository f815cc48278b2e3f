name: endurance_hover
description: >
  docs/robot.md section 6 and experiment 7.8, hover: from a full cell the robot takes off and
  holds its position at 1 m on the on-board flight stack of flight.yaml until it can no longer
  hover. The estimator also fuses motion capture: on the barometer and optical flow alone its
  position estimate walks, and the robot wanders up to 2 m away in the 6.5 min; a position hold of
  minutes needs an absolute fix. Criterion, the hover phase's end: hover can no longer be held
  once the robot has sunk more than 10 cm below its setpoint, or once the cell reaches its cut-off
  (battery.depleted), which would switch it off; after 10 min the run fails. Why 10 cm: the held
  hover's own excursions (gusts, sensor noise) reach about 5 cm, while at the end of the charge
  the position loop asks for its largest lift (its vertical-acceleration limit), the sagging cell
  cannot give it and the robot sinks for good, from 8 to 50 cm below in under 3 s, so the figure
  hardly depends on the threshold (8 cm: -0.004 min, 30 cm: +0.024 min). The throttles are then
  near 0.8, not 1 (the Mixer's V_ref / V compensation asks a sagging cell for less duty than it
  needs), so "throttles saturated and the altitude falling" would never hold on this stack.
  hover_endurance_min runs from the start of the hover (the climb reaching 0.95 m) to the
  criterion. docs/robot.md's 6.5 min is the calibration target of the card's motor section (V_ref
  and R, robot card); nothing is tuned to it here.
extends: flight.yaml
stop: 609  # the phases' longest: align 1 s, climb 8 s, hover 600 s
# the flight stack's own rates (sensors 200 Hz, control 100 Hz): the attitude loop needs them,
# and the whole run takes about ten seconds of wall time
components:
  mocap: {type: MotionCapture}
connections:
  - [airframe.position, mocap.position]
  - [airframe.quaternion, mocap.quaternion]
  - [mocap.measured_position, estimator.mocap_position]
  - [mocap.measured_quaternion, estimator.mocap_quaternion]
  - [mocap.valid, estimator.mocap_valid]
phases:
  - {name: align, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
  - {name: climb, set: {position.armed: 1, attitude.armed: 1,
                        position.position_setpoint: [0.0, 0.0, 1.0]},
     until: "airframe.position[3] > 0.95", timeout: 8}
  - {name: hover,
     until: "position.position_setpoint[3] - airframe.position[3] > 0.1 or battery.depleted > 0.5",
     timeout: 600}
record:
  signals: ["airframe.position", "airframe.roll", "airframe.pitch", "estimator.position",
            "position.thrust_command", "mixer.throttle", "actuator.frequency",
            "actuator.total_current", "battery.*"]
  every: 0.1
metrics:
  hover_endurance_min: {final: phase_time, phase: hover, unit: min}
  mean_current_ma: {mean: actuator.total_current, phase: hover, unit: mA}
  charge_left_pct: {final: battery.soc, phase: hover, unit: "%"}
  horizontal_drift_m: {max: "norm(airframe.position[1], airframe.position[2])", phase: hover}
  cell_cut_off: {final: battery.depleted, phase: hover}  # 1: the cut-off ended it
