name: ground
description: >
  The robot in ground mode: the plant of base.yaml with the crawl model coupled to the
  airframe. The left and right modules shake the body on its elastic legs; CrawlContact's
  pymunk side models (online, 1e-4 s inside each 5 ms step) turn the shaking into the traction
  targets of the airframe's feet, so the airframe stays the only owner of the pose, and its
  contact state switches the crawl on and off (lifted off, the crawl outputs nothing). The
  modules are driven through FrequencyDrive (the inverse throttle map, battery-compensated)
  from its frequency commands, left open for phases or a ground controller; a motion-capture
  system measures the pose. The modules' vibration (radial at f, lift swing at 2f) reaches
  the airframe by its one path, scaled by the crawl's vibration share: on the ground the side
  models resolve it at the feet and the rigid body takes none of it; lifted off, all of it
  (CrawlContact's docstring says why). Scenarios extend it.
extends: base.yaml
components:
  crawl: {type: CrawlContact, every: 2}  # 100 Hz: its traction is a beat mean lagged by 0.12 s
  drive: {type: FrequencyDrive}
  mocap: {type: MotionCapture}
connections:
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
  - [airframe.position, mocap.position]
  - [airframe.quaternion, mocap.quaternion]
record:
  signals: ["airframe.position", "airframe.velocity", "airframe.yaw", "airframe.roll",
            "airframe.pitch", "airframe.on_ground", "actuator.frequency", "crawl.side_speed",
            "crawl.forward_speed", "crawl.yaw_rate", "crawl.foot_load", "battery.soc"]
  every: 0.01
