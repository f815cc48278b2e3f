name: obstacle
description: >
  docs/robot.md experiment 7.4: take off, fly a minimum-snap path over a box obstacle with
  motion-capture feedback and the SE(3) controller without yaw control, land. The planner
  keeps the path outside the box inflated by the clearance; min_clearance_m is the least
  signed distance from the flown path to the box itself (negative means a hit), which the
  reference measures against its plan's obstacles. The robot waits
  disarmed for 1 s, then the reference starts from its resting point on the ground. The last
  waypoint lies on the ground plane, below the 35 mm resting height of the centre of mass:
  the controller (track.yaml's: docs/robot.md's law with drag feed-forward and integral action)
  presses towards it until the feet touch; `landed` reports whether they did before it is
  disarmed.
extends: track.yaml
stop: null  # the sum of the phases: 17 s
components:
  airframe: {params: {start_on_ground: true, initial_position: [0.0, 0.0, 0.0]}}
  actuator: {params: {initial_frequency: [0.0, 0.0, 0.0]}}
  estimator: {params: {initial_position: [0.0, 0.0, 0.0346]}}
  # track.yaml's three precision changes stay off (docs/robot.md section 10.1): measured on this
  # flight (seed 0), all three on bring the RMSE from 0.150 to 0.112 m but cut the box closer,
  # the least clearance 0.257 -> 0.162 m (the observer alone 0.153 m), inside the planner's
  # 0.2 m; the clearance is what this scenario is about
  se3: {params: {attitude_integral_gain: [0.0, 0.0], observer_bandwidth: [0.0, 0.0, 0.0]}}
  mixer: {params: {duty_model: throttle_map}}
  reference:
    params:
      start_time: 1.0
      plan_text: |
        waypoints: [[0, 0, 0.0346], [0, 0, 0.6], [3.0, 0, 0.6], [3.0, 0, 0.0]]
        obstacles: [{min: [1.2, -0.5, 0.0], max: [1.8, 0.5, 0.7]}]
        clearance: 0.2
connections:
  - [airframe.position, reference.position]
phases:
  - {name: wait, set: {se3.armed: 0}, duration: 1}
  - {name: fly, set: {se3.armed: 1}, until: "reference.done > 0.5", timeout: 12}
  - {name: land, duration: 3}
  - {name: disarm, set: {se3.armed: 0}, duration: 1}
record:
  signals: ["airframe.position", "reference.position_reference", "airframe.roll",
            "airframe.pitch", "airframe.yaw", "airframe.on_ground", "actuator.frequency",
            "reference.clearance"]
  every: 0.01
metrics:
  position_rmse_m:
    rmse: "norm(airframe.position[1] - reference.position_reference[1], airframe.position[2] - reference.position_reference[2], airframe.position[3] - reference.position_reference[3])"
    phase: fly
  max_error_m:
    max: "norm(airframe.position[1] - reference.position_reference[1], airframe.position[2] - reference.position_reference[2], airframe.position[3] - reference.position_reference[3])"
    phase: fly
  # the reference measures the flown position against its plan's own boxes
  min_clearance_m: {min: reference.clearance}
  landed: {max: airframe.on_ground, phase: land}
