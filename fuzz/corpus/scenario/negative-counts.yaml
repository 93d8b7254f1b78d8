agents: -1
sim: {seed: -5}
success: {min_full_flips: -3}
