name: self_righting_right
description: >
  self_righting.yaml from the other side: the robot lies on its right side (the back-right
  edge, plane angle -82.9 deg), the mirror image of the left side about X_B.
extends: self_righting.yaml
components:
  airframe: {params: {initial_roll: -1.033955, initial_pitch: 1.325651, initial_yaw: 0.835437}}
