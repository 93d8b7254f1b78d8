vehicles:
  - {position_w_m: [0, 0, 1], roll_deg: 180, pitch_deg: 90, yaw_deg: -180}
  - {position_w_m: 2, velocity_w_mps: [1, 2]}
  - 7
