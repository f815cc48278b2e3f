name: vtol
description: >
  docs/robot.md experiment 7.3: vertical take-off and landing in altitude-hold mode on the on-board
  fusion of barometer, optical flow and IMU (no motion capture). The robot waits disarmed on
  the ground while the estimator aligns, climbs to 1 m on the position controller (which also
  holds x, y on the flow velocity), holds 10 s, descends at 0.3 m/s in climb-rate mode until
  its feet touch, and is disarmed.
extends: flight.yaml
stop: 40
phases:
  - {name: align, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
  - {name: takeoff, set: {position.armed: 1, attitude.armed: 1,
                          position.position_setpoint: [0.0, 0.0, 1.0]},
     until: "airframe.position[3] > 0.95", timeout: 8}
  - {name: settle, duration: 3}
  - {name: hold, duration: 10}
  - {name: descend, set: {position.climb_rate_mode: 1, position.climb_rate_setpoint: -0.3},
     until: "airframe.on_ground > 0.5", timeout: 10}
  - {name: touchdown, set: {position.armed: 0, attitude.armed: 0}, duration: 2}
metrics:
  altitude_rmse_m: {rmse: "airframe.position[3] - 1", phase: hold}
  estimated_altitude_rmse_m: {rmse: "estimator.position[3] - 1", phase: hold}
  landed: {min: airframe.on_ground, phase: touchdown}
  touchdown_speed_mps: {max_abs: "airframe.velocity[3]", phase: touchdown}
  takeoff_time_s: {time_until: "airframe.position[3] > 0.95", phase: takeoff}
  horizontal_drift_m:
    max: "norm(airframe.position[1], airframe.position[2])"
