name: hover_hold
description: >
  The hover a user expects: take off, then hold [0, 0, 1] for 60 s on the flight stack of
  flight.yaml with motion capture fused by the estimator (as endurance_hover.yaml), in the
  still air of a closed motion-capture arena. The card's indoor draught limit (ASHRAE 55,
  0.2 m/s; `--set gust.enabled=true`) pushes the slow horizontal loop (position P 0.74 1/s)
  to about 0.07 m RMSE: the bound is for still air. hover.yaml is the prototype's experiment,
  with the position free.
extends: flight.yaml
stop: null  # the sum of the phases' durations and timeouts
components:
  mocap: {type: MotionCapture}
  gust: {params: {enabled: false}}  # still air; the yaw imbalance stays
connections:
  - [airframe.position, mocap.position]
  - [airframe.quaternion, mocap.quaternion]
  - [mocap.measured_position, estimator.mocap_position]
  - [mocap.measured_quaternion, estimator.mocap_quaternion]
  - [mocap.valid, estimator.mocap_valid]
phases:
  - {name: climb, set: {position.position_setpoint: [0.0, 0.0, 1.0]},
     until: "airframe.position[3] > 0.95", timeout: 8}
  - {name: settle, duration: 4}
  - {name: hover, duration: 60}
metrics:
  position_rmse_m:
    rmse: "norm(airframe.position[1], airframe.position[2], airframe.position[3] - 1)"
    phase: hover
    at_most: 0.05
  max_error_m:
    max: "norm(airframe.position[1], airframe.position[2], airframe.position[3] - 1)"
    phase: hover
  roll_rmse_deg: {rmse: airframe.roll, unit: deg, phase: hover}
  pitch_rmse_deg: {rmse: airframe.pitch, unit: deg, phase: hover}
  yaw_drift_deg_per_s: {mean: "airframe.body_rates[3]", unit: deg/s, phase: hover}
