sim: {dt_s: 0.001, duration_s: 6}
mission: {type: catch, t_b_s: 5}
agents: 3
