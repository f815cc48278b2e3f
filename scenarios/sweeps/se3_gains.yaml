description: >
  SE(3) gains against the tracking error of track.yaml over gust seeds. The position gain is
  swept through the horizontal natural frequency of the card's design, K_p = m w_n^2 with w_n
  1.0, 1.5 (the card's) and 2.0 rad/s (the vertical gain kept); the attitude gain through
  w_R^2 with w_R 4.0, 5.5 (the card's) and 7.0 rad/s (yaw none). The damping gains stay the
  card's, so the damping ratios move with the stiffnesses.
scenario: ../track.yaml
grid:
  se3.position_gain: [[0.0374, 0.0374, 0.23375], [0.08415, 0.08415, 0.23375],
                      [0.1496, 0.1496, 0.23375]]
  se3.attitude_gain: [[16.0, 16.0, 0.0], [30.25, 30.25, 0.0], [49.0, 49.0, 0.0]]
seeds: [0, 1, 2]
metrics: [position_rmse_m, max_error_m]
