name: self_righting
description: >
  docs/robot.md 7.7: the robot lies on its left side (the back-left edge, at rest on its module
  tips and feet, plane angle -82.9 deg) and rights itself with its wings. The roll-plane model
  of RightingContact carries the tipped body (its striking wings load the cranks, so a blocked
  wing stalls) and hands the state to the airframe, the one owner of the body's state; the
  RightingController, on the IMU (through the estimator, aligned at rest first), drives the
  two modules nearest the ground at the hover frequency and cuts the power when the roll
  energy carries the body over its tipping point. The communication step is 1 ms: the striking
  wing's load reaches its crank one step late, and the wing-crank mode (the wing's 58 N/m
  through the crank's 2.7e-6 kg m2, a period near 19 ms) needs far more than the 5 ms of the
  base. On its back the robot cannot right itself with its wings: it rests on its module drives'
  tops, 15 mm above the module plane, so the wings sweep 11 mm above the floor and parallel to
  it, and their lift presses the body down (see docs/robot.md section 9.5).
extends: base.yaml
step: 0.001
stop: null
components:
  battery: {every: 20}
  airframe: {params: {start_on_ground: false, initial_position: [0.0, 0.0, 0.0462],
                      # R = exp(beta e), e = n x Z_B of the back-left edge, beta = -82.87 deg
                      initial_roll: 1.033955, initial_pitch: 1.325651, initial_yaw: -0.835437}}
  actuator: {params: {initial_crank_angle: [4.712389, 4.712389, 4.712389]}}  # wings drawn in
  contact: {type: RightingContact}
  imu: {type: Imu, every: 5}
  estimator: {type: Estimator, every: 5, params: {use_barometer: false}}
  righting: {type: RightingController, every: 10}
  drive: {type: FrequencyDrive}
connections:
  - [airframe.position, contact.position]
  - [airframe.velocity, contact.velocity]
  - [airframe.quaternion, contact.quaternion]
  - [airframe.body_rates, contact.body_rates]
  - [airframe.on_ground, contact.on_ground]
  - [actuator.crank_angle, contact.crank_angle]
  - [actuator.frequency, contact.frequency]
  - [actuator.lift, contact.lift]
  - [actuator.lift_fluctuation, contact.lift_fluctuation]
  - [actuator.radial_vibration, contact.radial_vibration]
  - [contact.handover, airframe.handover]
  - [contact.handover_position, airframe.handover_position]
  - [contact.handover_velocity, airframe.handover_velocity]
  - [contact.handover_quaternion, airframe.handover_quaternion]
  - [contact.handover_body_rates, airframe.handover_body_rates]
  - [contact.handover_acceleration, airframe.handover_acceleration]
  - [contact.load_torque, actuator.load_torque]
  - [airframe.body_rates, imu.body_rates]
  - [airframe.specific_force, imu.specific_force]
  - [imu.gyro, estimator.gyro]
  - [imu.accel, estimator.accel]
  - [estimator.quaternion, righting.quaternion]
  - [imu.gyro, righting.body_rates]
  - [airframe.on_ground, righting.on_ground]
  - [righting.frequency_command, drive.frequency_command]
  - [drive.throttle, actuator.throttle]
  - [battery.voltage, drive.voltage]
phases:
  - {name: align, until: "estimator.aligned > 0.5", timeout: 3}
  - {name: righting, set: {righting.armed: 1}, until: "righting.done > 0.5", timeout: 10}
  - {name: settle, duration: 1}
metrics:
  righting_time_s: {time_until: "cos(airframe.roll) * cos(airframe.pitch) > 0.984808 and airframe.on_ground > 0.5",
                    phase: righting, note: "from the start of righting to upright within 10 deg"}
  attempts: {final: righting.attempts}
  upright_at_end: {final: "cos(airframe.roll) * cos(airframe.pitch)", note: "cos of the tilt"}
record:
  signals: ["airframe.position", "airframe.roll", "airframe.pitch", "airframe.on_ground",
            "actuator.frequency", "actuator.load_torque", "contact.handover", "contact.plane_angle",
            "contact.wing_force", "contact.plane_energy", "righting.*"]
  every: 0.005
