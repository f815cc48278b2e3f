name: dash
description: >
  Level flight at full tilt (the drag calibration's check, docs/robot.md section 3): after climbing
  to 1.5 m (the flow sensor, 3 m range, must see the ground at 46 deg tilt), the attitude loops hold a pitch of 46.5 deg, the largest tilt at which full lift
  still carries the weight, while the altitude loop holds the height; the robot accelerates
  to the speed where drag balances the horizontal thrust. As in hover.yaml the position
  controller only holds altitude (its roll/pitch outputs are not wired).
extends: flight.yaml
stop: 30
disconnect: [attitude.roll_setpoint, attitude.pitch_setpoint]
components:
  position: {params: {position_kp: [0.0, 0.0, {card: VERTICAL_POSITION_KP}],
                      velocity_kp: [0.0, 0.0, {card: VERTICAL_VELOCITY_KP}],
                      velocity_ki: [0.0, 0.0, {card: VERTICAL_VELOCITY_KI}]}}
  gust: {params: {enabled: false}}
phases:
  - {name: align, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
  - {name: climb, set: {position.armed: 1, attitude.armed: 1,
                        position.position_setpoint: [0.0, 0.0, 1.5]},
     until: "airframe.position[3] > 1.45", timeout: 8}
  - {name: settle, duration: 2}
  - {name: dash, set: {attitude.pitch_setpoint: 0.8116}, duration: 5}
  - {name: brake, set: {attitude.pitch_setpoint: 0.0}, duration: 4}
metrics:
  max_speed_mps:
    max: "norm(airframe.velocity[1], airframe.velocity[2])"
    phase: dash
  final_dash_speed_mps:
    final: "norm(airframe.velocity[1], airframe.velocity[2])"
    phase: dash
  altitude_change_m: {min: "airframe.position[3] - 1.5", phase: dash}
  pitch_during_dash_deg: {mean: airframe.pitch, unit: deg, phase: dash}
