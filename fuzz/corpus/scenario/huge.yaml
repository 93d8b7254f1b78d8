sim: {duration_s: 1e308, log_hz: 1e-3}
mission: {target_w_m: 1e308, ring_radius_m: 1e308, safety_distance_m: 1e308}
spawn: {altitude_jitter_m: 1e308, ring_gap_max_m: 1e308}
agents: 100000
