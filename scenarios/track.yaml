name: track
description: >
  docs/robot.md experiment 7.4's tracking part: the SE(3) geometric controller without yaw control
  follows a smooth 3D minimum-snap reference (about 10 s, a loop through five waypoints) with
  motion-capture feedback fused by the estimator, under the passive yaw drift of the assembly
  imbalance and indoor gusts. The robot starts hovering at the first waypoint. The controller
  runs docs/robot.md's law with its documented extensions on: the drag feed-forward at the
  card's drag coefficient, integral action at the card's SE3_INTEGRAL_GAIN (K_p w_n / 4), the
  attitude integral (SE3_ATTITUDE_INTEGRAL_GAIN) and the force observer
  (SE3_OBSERVER_BANDWIDTH), and the Mixer takes its duty from the motor fit (docs/robot.md
  section 10.1). Without them the exact law lags the moving reference by c_D v / K_p and
  settles about 0.15 m high on the mismatch between commanded and produced lift
  (--set se3.drag_feedforward=0 --set se3.integral_gain=[0,0,0]
  --set se3.attitude_integral_gain=[0,0] --set se3.observer_bandwidth=[0,0,0]
  --set mixer.duty_model=throttle_map flies it).
extends: base.yaml
stop: 12
components:
  airframe: {params: {start_on_ground: false, initial_position: [0.0, 0.0, 1.0]}}
  actuator: {params: {initial_frequency: [{card: HOVER_FREQUENCY}, {card: HOVER_FREQUENCY},
                                          {card: HOVER_FREQUENCY}]}}
  imu: {type: Imu}
  mocap: {type: MotionCapture}
  estimator: {type: Estimator, params: {alignment_time: 0.0, initial_position: [0.0, 0.0, 1.0],
                                        use_barometer: false}}
  reference:
    type: Reference
    every: 2
    params:
      start_time: 1.0
      plan_text: |
        waypoints: [[0, 0, 1], [1.0, 0.5, 1.3], [1.5, 1.5, 1.0], [0.5, 2.0, 0.7], [-0.5, 1.0, 1.2], [0, 0, 1]]
        durations: [2, 2, 2, 2, 2]
  se3: {type: Se3Controller, every: 2,
        params: {drag_feedforward: {card: DRAG_COEFFICIENT},
                 integral_gain: {card: SE3_INTEGRAL_GAIN},
                 attitude_integral_gain: {card: SE3_ATTITUDE_INTEGRAL_GAIN},
                 observer_bandwidth: {card: SE3_OBSERVER_BANDWIDTH}}}
  mixer: {type: Mixer, every: 2, params: {duty_model: motor_fit}}
  imbalance: {type: YawDisturbance, every: 4}  # slow processes at 50 Hz
  gust: {type: Gust, every: 4, params: {intensity: {card: INDOOR_GUST_INTENSITY}}}
connections:
  - [airframe.body_rates, imu.body_rates]
  - [airframe.specific_force, imu.specific_force]
  - [airframe.position, mocap.position]
  - [airframe.quaternion, mocap.quaternion]
  - [imu.gyro, estimator.gyro]
  - [imu.accel, estimator.accel]
  - [mocap.measured_position, estimator.mocap_position]
  - [mocap.measured_quaternion, estimator.mocap_quaternion]
  - [mocap.valid, estimator.mocap_valid]
  - [reference.position_reference, se3.position_reference]
  - [reference.velocity_reference, se3.velocity_reference]
  - [reference.acceleration_reference, se3.acceleration_reference]
  - [reference.jerk_reference, se3.jerk_reference]
  - [estimator.position, se3.position]
  - [estimator.velocity, se3.velocity]
  - [estimator.quaternion, se3.quaternion]
  - [estimator.body_rates, se3.body_rates]
  - [estimator.yaw, se3.yaw]
  - [estimator.aligned, se3.estimate_ready]  # ready at once: no alignment in flight
  - [se3.thrust, mixer.thrust]
  - [se3.torque, mixer.torque]
  - [mixer.throttle, actuator.throttle]
  - [battery.voltage, mixer.voltage]
  - [imbalance.yaw_torque, airframe.yaw_torque]
  - [gust.wind, airframe.wind]
record:
  signals: ["airframe.position", "reference.position_reference", "airframe.roll",
            "airframe.pitch", "airframe.yaw", "estimator.position", "actuator.frequency"]
  every: 0.01
metrics:
  position_rmse_m:
    rmse: "norm(airframe.position[1] - reference.position_reference[1], airframe.position[2] - reference.position_reference[2], airframe.position[3] - reference.position_reference[3])"
    when: "time >= 1"
  max_error_m:
    max: "norm(airframe.position[1] - reference.position_reference[1], airframe.position[2] - reference.position_reference[2], airframe.position[3] - reference.position_reference[3])"
    when: "time >= 1"
  yaw_drift_deg_per_s: {mean: "airframe.body_rates[3]", unit: deg/s}
