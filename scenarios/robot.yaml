name: robot
description: >
  The whole robot, one wiring for every mode (docs/robot.md 7.5: crawl, take off, fly, land "with
  no change of structure or posture"): the plant of base.yaml with the crawl contact, the IMU and
  motion capture fused by the estimator, the SE(3) flight stack (a planned reference shaped by
  the flight profile, the SE(3) law without yaw control, the mixer), the ground stack (a ground
  path and the ground PID), and the mode supervisor, which routes the active stack's module
  frequency commands (slew-limited) to the frequency drive and arms one stack at a time. The
  modules' vibration reaches the airframe by its one path, scaled by the crawl contact's
  vibration share (0 on the ground, where the side models resolve it at the feet; 1 in the
  air). The robot rests on its feet; scenarios give the paths, the plan and the phases, which
  ask the supervisor for modes (supervisor.request: 0 idle, 1 crawl, 2 takeoff, 3 fly, 4 land).
extends: base.yaml
components:
  crawl: {type: CrawlContact, every: 2, params: {mode: table}}  # 100 Hz: a beat mean, lagged
  drive: {type: FrequencyDrive}
  imu: {type: Imu}
  mocap: {type: MotionCapture}
  estimator: {type: Estimator}
  reference: {type: Reference, every: 2}
  profile: {type: FlightProfile, every: 2}
  se3: {type: Se3Controller, every: 2,
        params: {drag_feedforward: {card: DRAG_COEFFICIENT},
                 integral_gain: {card: SE3_INTEGRAL_GAIN}}}
  mixer: {type: Mixer, every: 2}
  follower: {type: GroundPath, every: 2}
  ground: {type: GroundController, every: 2}
  supervisor: {type: ModeSupervisor}
  imbalance: {type: YawDisturbance, every: 4}  # slow processes at 50 Hz
  gust: {type: Gust, every: 4, params: {intensity: {card: INDOOR_GUST_INTENSITY}}}
connections:
  # plant: the crawl contact between the modules and the airframe's feet; the drive
  - [actuator.frequency, crawl.frequency]
  - [actuator.crank_angle, crawl.crank_angle]
  - [actuator.lift, crawl.lift]
  - [actuator.vibration_amplitude, crawl.vibration_amplitude]
  - [actuator.fluctuation_amplitude, crawl.fluctuation_amplitude]
  - [airframe.on_ground, crawl.on_ground]
  - [crawl.traction_velocity, airframe.traction_velocity]
  - [crawl.traction_yaw_rate, airframe.traction_yaw_rate]
  - [crawl.vibration_share, airframe.vibration_share]
  - [drive.throttle, actuator.throttle]
  - [battery.voltage, drive.voltage]
  - [imbalance.yaw_torque, airframe.yaw_torque]
  - [gust.wind, airframe.wind]
  # sensing and estimation
  - [airframe.body_rates, imu.body_rates]
  - [airframe.specific_force, imu.specific_force]
  - [airframe.position, mocap.position]
  - [airframe.quaternion, mocap.quaternion]
  - [imu.gyro, estimator.gyro]
  - [imu.accel, estimator.accel]
  - [mocap.measured_position, estimator.mocap_position]
  - [mocap.measured_quaternion, estimator.mocap_quaternion]
  - [mocap.valid, estimator.mocap_valid]
  # flight stack
  - [reference.position_reference, profile.planned_position]
  - [reference.velocity_reference, profile.planned_velocity]
  - [reference.acceleration_reference, profile.planned_acceleration]
  - [reference.jerk_reference, profile.planned_jerk]
  - [profile.go, reference.go]
  - [estimator.position, profile.position]
  - [profile.position_reference, se3.position_reference]
  - [profile.velocity_reference, se3.velocity_reference]
  - [profile.acceleration_reference, se3.acceleration_reference]
  - [profile.jerk_reference, se3.jerk_reference]
  - [estimator.position, se3.position]
  - [estimator.velocity, se3.velocity]
  - [estimator.quaternion, se3.quaternion]
  - [estimator.body_rates, se3.body_rates]
  - [estimator.yaw, se3.yaw]
  - [se3.thrust, mixer.thrust]
  - [se3.torque, mixer.torque]
  - [battery.voltage, mixer.voltage]
  # ground stack
  - [mocap.measured_position, follower.position]
  - [follower.target, ground.target]
  - [mocap.measured_position, ground.position]
  - [mocap.yaw, ground.yaw]
  # the mode supervisor between the stacks and the drive
  - [mixer.frequency_command, supervisor.flight_frequency]
  - [ground.frequency_command, supervisor.ground_frequency]
  - [airframe.on_ground, supervisor.on_ground]
  - [estimator.roll, supervisor.roll]
  - [estimator.pitch, supervisor.pitch]
  - [battery.soc, supervisor.soc]
  - [supervisor.frequency_command, drive.frequency_command]
  - [supervisor.flight_armed, se3.armed]
  - [estimator.aligned, se3.estimate_ready]  # held disarmed while the estimator aligns
  - [supervisor.ground_armed, ground.armed]
  - [supervisor.mode, profile.mode]
record:
  signals: ["airframe.position", "airframe.velocity", "airframe.roll", "airframe.pitch",
            "airframe.yaw", "airframe.on_ground", "actuator.frequency", "battery.soc",
            "battery.voltage", "supervisor.mode", "supervisor.frequency_command",
            "profile.position_reference", "crawl.vibration_share"]
  every: 0.02
