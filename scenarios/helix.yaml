# Ascending helix (paper section V-B, Fig. 3): 1/(2 pi) Hz (1 rad/s) with a
# growing radius, taking off from the ground; ideal conditions (no noise, no
# wind). The TBG brings the vehicle onto the moving helix by t_b = 3 s.
description: ascending helix at 1/(2 pi) Hz with increasing radius, from the ground

sim:
  dt_s: 0.001
  duration_s: 15.0
  seed: 1
  log_hz: 1000

controller:
  preset: aggressive

mission:
  type: track
  t0_s: 0.0
  t_b_s: 3.0
  orbit:
    center_w_m: [0.0, 0.0, 0.5]
    radius_m: 0.5
    radius_rate_mps: 0.05     # radius grows 5 cm per second
    rate_radps: 1.0           # 1/(2 pi) Hz
    climb_mps: 0.2

agents: 1
vehicles:
  - position_w_m: [0.0, 0.0, 0.0]   # on the ground

success:
  rms_after_tb_max_m: 0.005
