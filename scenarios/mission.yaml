name: mission
description: >
  docs/robot.md 7.5, the main job: one robot, one wiring (robot.yaml), every mode in one run.
  The robot starts on its feet at (-1.3, 0.2) heading +x and crawls (table crawl; --set
  crawl.mode=online runs the pymunk side models in the loop) 1.33 m along a ground path to
  the take-off spot at the origin; takes off vertically to 1 m; flies a minimum-snap path
  planned by CasADi over a box obstacle 1.1 m high, kept 0.15 m clear; descends onto the pad
  at (3, 0) and lands; and crawls on at least 0.5 m. The mode supervisor switches take-off to flight at
  lift-off and landing to crawling at touch-down by itself; the phases ask for the modes and
  end on conditions, each with a timeout that fails the run. The ground path runs through the
  flight's ground track, so the same path follower (on motion capture) and referee (on the
  true position) serve both crawls. Metrics per segment: the crawls' cross-track RMSE, the
  take-off time (request to the path's start at 1 m), the flight's position RMSE and max error
  against the flown reference, min_clearance_m to the box, the landing error on the pad, the
  charge each segment used, and the total time.
extends: robot.yaml
stop: 300
components:
  airframe: {params: {initial_position: [-1.3, 0.2, 0.0], initial_yaw: 3.141592653589793}}
  estimator: {params: {initial_position: [-1.3, 0.2, 0.0346], initial_yaw: 3.141592653589793}}
  follower:
    params: &ground_path  # the crawl out, the flight's ground track, the crawl on
      shape: polyline
      waypoints: "[[-1.3, 0.2], [-0.6, 0.2], [0, 0], [3, 0], [3.8, 0]]"
  referee: {type: GroundPath, params: *ground_path}
  reference:
    params:
      plan_text: |
        waypoints: [[0, 0, 1], [3, 0, 1]]
        obstacles: [{min: [1.2, -0.5, 0.0], max: [1.8, 0.5, 1.1]}]
        clearance: 0.15
connections:
  - [airframe.position, referee.position]
  - [airframe.position, reference.position]
phases:
  - {name: align, set: {supervisor.request: 0}, duration: 1}
  - {name: crawl_out, set: {supervisor.request: 1}, until: "referee.progress >= 1.31",
     timeout: 90}
  - {name: takeoff, set: {supervisor.request: 2}, until: "profile.go > 0.5", timeout: 10}
  - {name: fly, until: "reference.done > 0.5", timeout: 30}
  - {name: land, set: {supervisor.request: 4}, until: "supervisor.mode == 1", timeout: 15}
  - {name: crawl_on, until: "referee.progress >= 4.84", timeout: 120}
record:
  signals: ["airframe.position", "airframe.velocity", "airframe.roll", "airframe.pitch",
            "airframe.yaw", "airframe.on_ground", "actuator.frequency", "battery.soc",
            "battery.voltage", "supervisor.mode", "supervisor.frequency_command",
            "profile.position_reference", "referee.crosstrack_error", "referee.progress",
            "crawl.vibration_share"]
  every: 0.02
metrics:
  crawl_out_crosstrack_rmse_m: {rmse: referee.crosstrack_error, phase: crawl_out}
  crawl_on_crosstrack_rmse_m: {rmse: referee.crosstrack_error, phase: crawl_on}
  takeoff_time_s: {time_until: "profile.go > 0.5", phase: takeoff}
  flight_position_rmse_m:
    rmse: "norm(airframe.position[1] - profile.position_reference[1], airframe.position[2] - profile.position_reference[2], airframe.position[3] - profile.position_reference[3])"
    phase: fly
  flight_max_error_m:
    max: "norm(airframe.position[1] - profile.position_reference[1], airframe.position[2] - profile.position_reference[2], airframe.position[3] - profile.position_reference[3])"
    phase: fly
  # the reference measures the flown position against its plan's own box
  min_clearance_m: {min: reference.clearance}
  landing_error_m: {final: "norm(airframe.position[1] - 3, airframe.position[2])", phase: land}
  crawl_out_charge_mah: {change: "-battery.soc * battery.capacity", unit: mAh, phase: crawl_out}
  takeoff_charge_mah: {change: "-battery.soc * battery.capacity", unit: mAh, phase: takeoff}
  fly_charge_mah: {change: "-battery.soc * battery.capacity", unit: mAh, phase: fly}
  land_charge_mah: {change: "-battery.soc * battery.capacity", unit: mAh, phase: land}
  crawl_on_charge_mah: {change: "-battery.soc * battery.capacity", unit: mAh, phase: crawl_on}
  total_time_s: {final: time}
  mode_changes: {final: "supervisor.events - supervisor.refusals"}
  refusals: {final: supervisor.refusals}
  refusal_reason: {final: supervisor.refusal_reason}  # 1 battery, 2 tipped over, 3 not allowed
