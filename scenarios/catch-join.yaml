# Cooperative catch of a balloon at (1, 1, 1) m by four vehicles; vehicle 3
# joins 1 s late. Until then it hovers at its start pose with its own pilot,
# out of the team (no contact point): the other three fly a three-slot ring.
# At t = 1 s the planner takes it in, re-spaces the ring for four, assigns
# the slots by minimum sum of squares from where everyone is and re-checks
# the separation bound; the joiner can reach its slot by t_b = 5 s within
# the airframe's 4 m/s^2, so all four meet on time. (Joining later than its
# reach allows, it would be reported late and given the earliest meeting.)
description: four-vehicle catch, vehicle 3 joins 1 s late, the ring re-spaced for four, all on time at t_b = 5 s

sim:
  dt_s: 0.001          # fixed RK4 step and controller sample time [s]
  duration_s: 12.0     # [s]
  seed: 1              # sensor noise and spawned initial conditions
  log_hz: 1000         # trajectory.csv rows per simulated second

airframe:              # the plant only: the controller never sees these
  mass_kg: 0.5
  inertia_kgm2: [[5.8e-3, -1.2e-4, 2.0e-4], [-1.2e-4, 6.1e-3, -1.5e-4], [2.0e-4, -1.5e-4, 1.0e-2]]
  cop_offset_b_m: [0.01, -0.005, 0.03]   # where F_ext acts, body frame [m]

disturbance:           # wind from t = 5 s: constant + 0.5 Hz gust
  start_s: 5.0
  force_w_n: [0.3, -0.2, 0.1]
  force_amplitude_w_n: [0.1, 0.1, 0.05]
  torque_b_nm: [5.0e-3, -3.0e-3, 2.0e-3]
  torque_amplitude_b_nm: [2.0e-3, 2.0e-3, 1.0e-3]
  frequency_hz: 0.5

noise:                 # white, zero mean; motion-capture class sensors
  position_m: 0.001
  velocity_mps: 0.005
  attitude_rad: 0.0017   # 0.1 deg
  rate_radps: 0.005

controller:            # which controller flies (kairos run --controller overrides it)
  type: smc_tbg        # smc_tbg: the paper's model-free quaternion SMC + TBG (the keys below, no m, no J); lee: Lee SE(3) (controller.lee)
  preset: catch        # start from agent/control/src/gains.cpp catch_gains(); keys below override
  u_filter_hz: 20.0    # u is low-passed before building T_d, q_d and u' (rejects sensor noise); 10 Hz loses the light airframes
  position:            # eqs (41)-(51), per axis
    kd: 15.0           # K_bar_d [N s/m]
    alpha: 8.0         # alpha_bar after the TBG windows [1/s]
    gamma: 5.0         # gamma_bar [m/s^2]: K_d gamma = 75 N/s lifts the weight within ~0.1 s of t0
    k: 10.0            # k_bar of S_bar_d [1/s]
    switching: sat     # sat(x/phi) (sgn: the paper's, chatters with noise)
    phi: 0.5           # [m/s]
    tbg_delta: 1.0e-3  # z(t_b)/z(t0) = (delta/(1+delta))^(1+eps) = 5e-4
    tbg_epsilon: 0.1
  attitude:            # eqs (4)-(23)
    kd: 0.8            # K_d [N m s/rad]
    alpha: 50.0        # [1/s]
    gamma: 20.0        # [rad/s^2]
    k: 20.0            # [1/s]
    switching: sat
    phi: 1.0           # [rad/s]
    tbg_s: 0.5         # attitude TBG window from t0 [s]
  lee:                 # Lee, Leok, McClamroch SE(3) tracking + position integral (agent/control/lee.hpp)
    mass_kg: 0.5       # the controller's BELIEF of the airframe (model-based), not the plant's
    inertia_kgm2: [[5.8e-3, -1.2e-4, 2.0e-4], [-1.2e-4, 6.1e-3, -1.5e-4], [2.0e-4, -1.5e-4, 1.0e-2]]
    kx: 150.0          # [N/m]    triple pole at -10 rad/s on 0.5 kg: kv = 3 m l, kx = 3 m l^2, ki = m l^3
    kv: 15.0           # [N s/m]
    ki: 500.0          # [N/(m s)] position integral (0: the paper's controller)
    integral_max_ms: 0.01    # [m s] integral force at most ki * 0.01 = 5 N
    kr: [32.6, 34.3, 56.3]   # [N m/rad]   75 rad/s on the nominal principal moments
    kw: [0.78, 0.82, 1.35]   # [N m s/rad] damping 0.9

mission:
  type: catch
  target_w_m: [1.0, 1.0, 1.0]   # the balloon
  t0_s: 0.0
  t_b_s: 5.0                    # meeting time
  ring_radius_m: 0.25           # contact points on a ring around the target
  safety_distance_m: 0.3
  circle:                       # after t_b: the paper's circle around the target
    enabled: true
    radius_m: 0.5
    rate_radps: 1.0
    capture_s: 3.0              # second TBG window [t_b, t_b + 3 s]
  replan:
    accel_max_mps2: 4.0         # a joiner out of reach of its contact point by t_b gets a later meeting

joins:                          # vehicles joining the team late
  - vehicle: 3                  # hovers at its start pose (its own pilot) until then
    at_s: 1.0

agents: 4
vehicles:
  - position_w_m: [-0.6, -0.3, 0.4]
    roll_deg: 5.0
    yaw_deg: 30.0
  - position_w_m: [2.7, 2.2, 0.6]
    pitch_deg: -8.0
    yaw_deg: -60.0
    rates_b_radps: [0.2, -0.1, 0.3]

spawn:                 # initial conditions when --agents exceeds the list above
  ring_gap_min_m: 1.0
  ring_gap_max_m: 3.0
  altitude_jitter_m: 0.5
  tilt_max_deg: 15.0
  yaw_max_deg: 120.0
  rate_max_radps: 0.5

success:
  arrival_error_max_m: 0.005    # every vehicle within 5 mm of its contact point at t_b
  arrival_ratio_max: 2.0e-3     # e(t_b)/e(t0)
  rms_after_tb_max_m: 0.005     # on the circle, after the second TBG window
  check_separation: true        # min pairwise distance >= safety_distance_m
