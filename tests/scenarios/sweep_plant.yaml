name: sweep_plant
description: >
  A short plant run for the sweep tests: the three modules on a fixed throttle, the robot
  held in gusts (its lift and the wind's draw are what change with the parameters and seeds).
extends: ../../scenarios/base.yaml
stop: 0.3
components:
  actuator: {inputs: {throttle: [0.6, 0.6, 0.6]}}
  airframe: {params: {held: true}}
  gust: {type: Gust, params: {intensity: [1.0, 1.0, 0.5]}}
connections:
  - [gust.wind, airframe.wind]
metrics:
  peak_lift_gf: {max: "actuator.lift[1]", unit: gf}
  final_wind: {final: "gust.wind[1]"}
