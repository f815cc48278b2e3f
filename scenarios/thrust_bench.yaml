name: thrust_bench
description: >
  docs/robot.md experiment 7.1, the thrust bench, with the robot clamped in a fixture (held
  airframe). Phase `map`: a module set on a lab supply held at the throttle map's reference
  voltage (`supply_bench`) takes a slow throttle ramp from 0.2 to 1 over 40 s, tracing the
  quadratic throttle -> frequency map and the linear frequency -> lift line of docs/robot.md
  section 1; the ramp is slow against the 40 ms spin-up lag, which biases the hover throttle
  by about 0.8 / 40 s x 40 ms = 0.001. Phase `full_throttle`: the robot's own modules on its
  full battery go to full throttle, as the prototype's maximum frequency, lift and lift/weight
  were measured.
extends: base.yaml
stop: 42
components:
  airframe: {params: {held: true}}
  ramp: {type: Ramp, params: {initial: 0.2, final: 1.0, start: 0.5, duration: 40.0}}
  supply_bench: {type: FlappingActuator}
connections:
  - [ramp.value, "supply_bench.throttle[1]"]
  - [ramp.value, "supply_bench.throttle[2]"]
  - [ramp.value, "supply_bench.throttle[3]"]
phases:
  - {name: map, duration: 41}
  - {name: full_throttle, set: {actuator.throttle: [1.0, 1.0, 1.0]}, duration: 1}
record:
  signals: ["ramp.value", "supply_bench.frequency", "supply_bench.lift", "actuator.frequency",
            "actuator.lift", "battery.voltage"]
  every: 0.05
metrics:
  max_frequency_hz: {max: "actuator.frequency[1]", phase: full_throttle}
  max_lift_gf: {max: "actuator.lift[1]", unit: gf, phase: full_throttle}
  max_lift_gf_left: {max: "actuator.lift[2]", unit: gf, phase: full_throttle}
  max_lift_gf_right: {max: "actuator.lift[3]", unit: gf, phase: full_throttle}
  lift_to_weight:
    max: "(actuator.lift[1] + actuator.lift[2] + actuator.lift[3]) / (airframe.mass * airframe.gravity)"
    phase: full_throttle
  hover_frequency_hz:
    min: "supply_bench.frequency[1]"
    when: "supply_bench.lift[1] + supply_bench.lift[2] + supply_bench.lift[3] >= airframe.mass * airframe.gravity"
    phase: map
  hover_throttle:
    min: "ramp.value"
    when: "supply_bench.lift[1] + supply_bench.lift[2] + supply_bench.lift[3] >= airframe.mass * airframe.gravity"
    phase: map
  map_frequency_at_full_throttle_hz: {final: "supply_bench.frequency[1]", phase: map}
