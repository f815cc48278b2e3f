name: rc_flight
description: >
  A short piloted pattern, as a pilot flies the prototype in remote-control mode: the SBUS
  receiver's sticks set roll and pitch for the attitude loops and, with the mode switch in
  altitude hold, a climb rate for the altitude loop (the position controller with its
  horizontal loops off). Take off at 0.5 m/s, hold, roll right and back, pitch forward and
  back, descend at 0.3 m/s, touch down and disarm.
extends: flight.yaml
stop: null  # the sum of the phases: 24.5 s
disconnect: [attitude.roll_setpoint, attitude.pitch_setpoint]
components:
  rc:
    type: RemoteControl
    params:
      interpolation: linear
      table: |
        # t, roll_deg, pitch_deg, climb_mps, mode (1 = altitude hold)
        0,   0,  0,  0.0, 1
        1.0, 0,  0,  0.0, 1
        1.2, 0,  0,  0.5, 1
        3.0, 0,  0,  0.5, 1
        3.2, 0,  0,  0.0, 1
        5.0, 0,  0,  0.0, 1
        5.5, 10, 0,  0.0, 1
        7.0, 10, 0,  0.0, 1
        7.5, -10, 0, 0.0, 1
        9.0, -10, 0, 0.0, 1
        9.5, 0,  0,  0.0, 1
        10.5, 0, 10, 0.0, 1
        12.0, 0, 10, 0.0, 1
        12.5, 0, -10, 0.0, 1
        14.0, 0, -10, 0.0, 1
        14.5, 0,  0, 0.0, 1
        15.5, 0,  0, -0.3, 1
        24.0, 0,  0, -0.3, 1
  position: {params: {position_kp: [0.0, 0.0, {card: VERTICAL_POSITION_KP}],
                      velocity_kp: [0.0, 0.0, {card: VERTICAL_VELOCITY_KP}],
                      velocity_ki: [0.0, 0.0, {card: VERTICAL_VELOCITY_KI}]}}
connections:
  - [rc.roll_setpoint, attitude.roll_setpoint]
  - [rc.pitch_setpoint, attitude.pitch_setpoint]
  - [rc.climb_rate_setpoint, position.climb_rate_setpoint]
  - [rc.mode, position.climb_rate_mode]
phases:
  - {name: align, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
  - {name: fly, set: {position.armed: 1, attitude.armed: 1}, duration: 14.5}
  - {name: descend, until: "airframe.on_ground > 0.5", timeout: 8}
  - {name: touchdown, set: {position.armed: 0, attitude.armed: 0}, duration: 1}
record:
  signals: ["rc.*", "airframe.position", "airframe.roll", "airframe.pitch", "airframe.yaw",
            "estimator.roll", "estimator.pitch", "airframe.on_ground"]
  every: 0.01
metrics:
  roll_tracking_rmse_deg: {rmse: "airframe.roll - rc.roll_setpoint", unit: deg, phase: fly}
  pitch_tracking_rmse_deg: {rmse: "airframe.pitch - rc.pitch_setpoint", unit: deg, phase: fly}
  max_altitude_m: {max: "airframe.position[3]"}
  landed: {min: airframe.on_ground, phase: touchdown}
