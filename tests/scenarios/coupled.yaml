name: coupled
description: >
  Two first-order systems fed back on each other, the second at half the rate: the smallest
  scenario that exercises wiring, multi-rate stepping, phases, recording and metrics.
step: 0.01
components:
  fast: {type: LinearSystem, params: {a: -1.0, b: 0.8, x0: 1.0}}
  slow: {type: LinearSystem, params: {a: -3.0, b: 1.5}, every: 2}
connections:
  - [fast.y, slow.u]
  - [slow.y, fast.u]
phases:
  - {name: settle, duration: 2}
  - {name: wait, until: "abs(fast.y) < 0.5", timeout: 5}
record: {signals: ["fast.y", "slow.y"], every: 0.05}
metrics:
  fast_rms: {rmse: fast.y}
  slow_peak: {max: slow.y}
  wait_time: {time_until: "abs(fast.y) < 0.5", phase: wait}
