# Aerobatic vertical loops in the yz plane (paper section V-B, Fig. 4):
# four loops of radius 1 m at 4.2 rad/s. The centripetal acceleration (17.6
# m/s^2) exceeds g at the top, so the thrust direction turns through 360 deg
# once per loop: four full flips, through inverted flight. Ideal conditions.
description: four vertical loops in the yz plane, thrust axis turning 360 deg each

sim:
  dt_s: 0.001
  duration_s: 9.0            # the loops end at 8.48 s; then 0.5 s of hover
  seed: 1
  log_hz: 1000

controller:
  preset: aggressive

mission:
  type: track
  t0_s: 0.0
  t_b_s: 2.0                 # TBG window ends as the loops begin: "after t_b" = during the loops
  formation_offset_w_m: [2.0, 0.0, 0.0]   # vehicle i flies its loop shifted by i * this
  orbit:
    center_w_m: [0.0, 0.0, 2.0]
    axis_a_w: [0.0, 0.0, -1.0]   # theta = 0 at the bottom of the loop
    axis_b_w: [0.0, 1.0, 0.0]
    radius_m: 1.0
    rate_radps: 4.2
    t_ref_s: 2.0             # loops start at t = 2 s
    turns: 4
    ramp_s: 0.5              # rate ramps in and out over 0.5 s

agents: 1
vehicles:
  - position_w_m: [0.0, 0.0, 1.0]   # hovering at the bottom of the loop

success:
  rms_after_tb_max_m: 0.01
  min_full_flips: 4
