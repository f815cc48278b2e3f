name: self_righting_front
description: >
  self_righting.yaml on the third edge: the robot lies on its front (the left-right edge,
  pitched -82.9 deg), the back module up; the left and right modules' wings strike.
extends: self_righting.yaml
components:
  airframe: {params: {initial_roll: 0.0, initial_pitch: -1.446354, initial_yaw: 0.0}}
