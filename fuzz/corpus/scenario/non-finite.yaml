sim: {dt_s: .nan, duration_s: .inf}
airframe: {mass_kg: -.inf}
