name: first_flight
description: >
  The README's first scenario: take off from the ground, hover at 0.5 m, fly 1 m along +X_W,
  hold, land, on the on-board flight stack of flight.yaml (IMU, barometer, optical flow,
  estimator, cascaded PID, mixer; no motion capture, so the robot flies on its own estimate).
extends: flight.yaml
stop: null  # the sum of the phases' durations and timeouts
phases:
  - {name: take_off, set: {position.position_setpoint: [0.0, 0.0, 0.5]},
     until: "estimator.position[3] > 0.45", timeout: 8}
  - {name: hover, duration: 5}
  - {name: move, set: {position.position_setpoint: [1.0, 0.0, 0.5]},
     until: "norm(estimator.position[1] - 1, estimator.position[2]) < 0.05", timeout: 10}
  - {name: hold, duration: 3}
  - {name: land, set: {position.climb_rate_mode: 1, position.climb_rate_setpoint: -0.3},
     until: "airframe.on_ground > 0.5", timeout: 10}
  - {name: disarm, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
metrics:
  hover_altitude_rmse_m: {rmse: "airframe.position[3] - 0.5", phase: hover, at_most: 0.05}
  move_time_s: {time_until: "norm(estimator.position[1] - 1, estimator.position[2]) < 0.05",
                phase: move}
  estimate_error_m:
    final: "norm(airframe.position[1] - estimator.position[1], airframe.position[2] - estimator.position[2])"
    phase: hold
  landing_error_m: {final: "norm(airframe.position[1] - 1, airframe.position[2])"}
