description: >
  The crawl-map's question (triflap crawl-map, docs/robot.md section 8) asked of the whole
  robot: the leg inclination beta and the rear-leg raise dH against the top crawl speed of
  crawl_speed.yaml (the symmetric drive stepped over its range on the coupled model, pymunk
  online). The card's legs are beta = 16.17 deg (0.2822 rad), dH = 3 mm.
scenario: ../crawl_speed.yaml
grid:
  robot.leg_inclination: [0.2094, 0.2822, 0.3491]  # rad: 12, 16.17, 20 deg
  robot.rear_leg_raise: [0.0, 0.003, 0.006]          # m: 0, 3, 6 mm
metrics: [top_speed_cmps, min_speed_cmps, limit_speed_cmps, turn_rate_dps]
