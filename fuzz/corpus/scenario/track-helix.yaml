sim: {duration_s: 4}
mission:
  type: track
  t_b_s: 3
  orbit: {radius_m: 1, radius_rate_mps: 0.1, rate_radps: 2, climb_mps: 0.2, turns: 2, ramp_s: 1}
  formation_offset_w_m: [1, 0, 0]
agents: 4
