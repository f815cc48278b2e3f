name: self_righting_landing
description: >
  docs/robot.md 7.7 and 9.5: a landing that tips over, then rights and crawls. The robot of
  robot.yaml, crawling (supervisor request 1), comes down from 5 mm tilted 75 deg about its
  back-left edge (as after a module lost its lift) and lands on that edge: it falls onto its
  side. The supervisor cuts the drive on its first sample on the ground beyond the static
  tipping angle (47.8 deg), confirms the tip-over (60 deg on the ground for 0.2 s) and goes to
  righting; the righting contact (the roll-plane model of self_righting.yaml) carries the
  tipped body, the righting controller rights it, and the supervisor goes on into crawl
  (righted_into 1) along a straight path. The estimator starts without a rest to align on
  (alignment_time 0, as a start in flight) and takes its attitude from motion capture. The
  communication step is 1 ms, as self_righting.yaml's. A tip-over from the feet ends on the
  back instead (section 9.5): falling from the tipping point the body gains about 3 mJ, more
  than the 1.3 mJ that hold it on its side, even with the drive cut.
extends: robot.yaml
step: 0.001
stop: null
components:
  battery: {every: 20}
  airframe: {params: {start_on_ground: false, initial_position: [0.0, 0.0, 0.0535],
                      # R = exp(beta e), e = n x Z_B of the back-left edge, beta = -75 deg
                      initial_roll: 0.990894, initial_pitch: 1.078844, initial_yaw: -0.625768}}
  actuator: {params: {initial_crank_angle: [4.712389, 4.712389, 4.712389]}}
  estimator: {params: {alignment_time: 0.0, use_barometer: false}}
  supervisor: {params: {initial_mode: 1, righted_into: 1}}
  follower: {params: {shape: polyline, waypoints: "[[0, 0], [-2, 0]]"}}
  righting_contact: {type: RightingContact}
  righting: {type: RightingController, every: 10}
  imbalance: null
  gust: null
  reference: null  # no flight: the flight stack goes
  profile: null
  se3: null
  mixer: null
connections:
  - [airframe.position, righting_contact.position]
  - [airframe.velocity, righting_contact.velocity]
  - [airframe.quaternion, righting_contact.quaternion]
  - [airframe.body_rates, righting_contact.body_rates]
  - [airframe.on_ground, righting_contact.on_ground]
  - [actuator.crank_angle, righting_contact.crank_angle]
  - [actuator.frequency, righting_contact.frequency]
  - [actuator.lift, righting_contact.lift]
  - [actuator.lift_fluctuation, righting_contact.lift_fluctuation]
  - [actuator.radial_vibration, righting_contact.radial_vibration]
  - [righting_contact.handover, airframe.handover]
  - [righting_contact.handover_position, airframe.handover_position]
  - [righting_contact.handover_velocity, airframe.handover_velocity]
  - [righting_contact.handover_quaternion, airframe.handover_quaternion]
  - [righting_contact.handover_body_rates, airframe.handover_body_rates]
  - [righting_contact.handover_acceleration, airframe.handover_acceleration]
  - [righting_contact.load_torque, actuator.load_torque]
  - [estimator.quaternion, righting.quaternion]
  - [imu.gyro, righting.body_rates]
  - [airframe.on_ground, righting.on_ground]
  - [supervisor.righting_armed, righting.armed]
  - [righting.frequency_command, supervisor.righting_frequency]
  - [righting.done, supervisor.righting_done]
phases:
  - {name: landing, set: {supervisor.request: 1}, until: "supervisor.mode == 5", timeout: 2}
  - {name: righting, until: "supervisor.mode == 1", timeout: 10}
  - {name: crawl, duration: 5}
metrics:
  righting_time_s: {time_until: "cos(airframe.roll) * cos(airframe.pitch) > 0.984808 and airframe.on_ground > 0.5",
                    phase: righting, note: "from the switch to righting to upright within 10 deg"}
  attempts: {final: righting.attempts}
  lowest_upright_cos: {min: "cos(airframe.roll) * cos(airframe.pitch)", phase: landing,
                       note: "cos of the largest tilt in the fall: 0.12 lying on the side, below 0 toward the back"}
  crawl_distance_cm: {change: "-airframe.position[1]", phase: crawl, unit: cm,
                      note: "crawled along the path (-X_W) after righting"}
  upright_at_end: {final: "cos(airframe.roll) * cos(airframe.pitch)", note: "cos of the tilt"}
record:
  signals: ["airframe.position", "airframe.roll", "airframe.pitch", "airframe.on_ground",
            "actuator.frequency", "supervisor.mode", "supervisor.drive_cut", "estimator.roll",
            "estimator.pitch",
            "righting_contact.handover", "righting_contact.plane_angle", "righting.*"]
  every: 0.005
