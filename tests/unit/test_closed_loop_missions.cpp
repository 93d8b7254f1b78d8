// Closed loop in-process (RigidBody plant + Controller + OrbitSpec
// references, 1 kHz, no I/O): the paper's section V missions, which also
// tune and pin the delivered gain sets catch_gains() and aggressive_gains().
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "kairos/control/controller.hpp"
#include "kairos/dynamics/airframe.hpp"
#include "kairos/dynamics/sensor_noise.hpp"
#include "kairos/plan/trajectory.hpp"

namespace {
using namespace kairos;
constexpr double M_PI_ = 3.14159265358979323846;

struct Cfg {
  plan::VehiclePlan plan;
  core::VehicleState init;
  dynamics::AirframeParams air;
  dynamics::DisturbanceParams dist;
  dynamics::NoiseParams noise;
  double t_end = 10.0, dt = 1e-3;
  control::ControllerParams cp;
  double metric_from = 0, metric_to = 1e9;  // RMS window
};
struct Res {
  std::vector<double> e_tb;  // per phase, true error at t_tbg_end
  std::vector<double> e0;    // per phase, error at phase start
  double t_max_torque = 0, t_first_flip = -1, rms = 0, max_err = 0, max_torque = 0, max_thrust = 0, min_dz_start = 0;
  int flips = 0;
  bool finite = true;
};
inline control::Reference reference(const plan::VehiclePlan& plan, double t) {
  const std::size_t k = plan.active_phase(t);
  const plan::Phase& ph = plan.phases[k];
  const plan::RefSample s = plan::sample(ph.orbit, t);
  control::Reference r;
  r.p_w = s.p_w; r.v_w = s.v_w; r.yaw_rad = plan.yaw_ref_rad;
  r.phase = static_cast<std::uint32_t>(k); r.phase_start_s = ph.t_start_s; r.tbg_end_s = ph.t_tbg_end_s;
  return r;
}
inline Res run(const Cfg& c) {
  Res r;
  dynamics::RigidBody body(c.air, c.dist, c.init);
  dynamics::SensorNoise noise(c.noise, 42, 0);
  control::Controller ctl(c.cp);
  const std::size_t n = static_cast<std::size_t>(std::llround(c.t_end / c.dt));
  r.e_tb.assign(c.plan.phases.size(), -1.0);
  r.e0.assign(c.plan.phases.size(), -1.0);
  double sum2 = 0; std::size_t cnt = 0;
  bool inverted = false;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * c.dt;
    const core::VehicleState& x = body.state();
    const control::Reference ref = reference(c.plan, t);
    const double err = (x.p_w - ref.p_w).norm();
    for (std::size_t i = 0; i < c.plan.phases.size(); ++i) {
      if (std::fabs(t - c.plan.phases[i].t_tbg_end_s) < 0.5 * c.dt) r.e_tb[i] = (x.p_w - plan::sample(c.plan.phases[i].orbit, t).p_w).norm();
      if (std::fabs(t - c.plan.phases[i].t_start_s) < 0.5 * c.dt) r.e0[i] = err;
    }
    if (t > c.metric_from && t <= c.metric_to) { sum2 += err * err; ++cnt; r.max_err = std::max(r.max_err, err); }
    if (t < 1.0) r.min_dz_start = std::min(r.min_dz_start, x.p_w.z() - c.init.p_w.z());
    const double b3z = (x.q_wb * Eigen::Vector3d::UnitZ()).z();
    if (!inverted && b3z < -0.5) { inverted = true; ++r.flips; if (r.t_first_flip < 0) r.t_first_flip = t; }
    if (inverted && b3z > 0.5) inverted = false;
    if (k == n) break;
    const core::VehicleState meas = noise.measure(x);
    const core::Command cmd = ctl.update(t, c.dt, meas, ref);
    if (!core::is_finite(cmd) || !x.p_w.allFinite() || err > 100) { r.finite = false; break; }
    if (cmd.torque_b.cwiseAbs().maxCoeff() > r.max_torque) { r.max_torque = cmd.torque_b.cwiseAbs().maxCoeff(); r.t_max_torque = t; }
    r.max_thrust = std::max(r.max_thrust, cmd.thrust_n);
    body.step(cmd, t, c.dt);
  }
  r.rms = cnt ? std::sqrt(sum2 / static_cast<double>(cnt)) : 0;
  return r;
}

// Scenarios
inline Cfg catch_cfg(const control::ControllerParams& cp) {
  Cfg c; c.cp = cp;
  const Eigen::Vector3d contact(1, 1, 1);
  c.plan.contact_w = contact;
  plan::Phase p0; p0.t_start_s = 0; p0.t_tbg_end_s = 5; p0.orbit = plan::hold_at(contact);
  plan::Phase p1; p1.t_start_s = 5; p1.t_tbg_end_s = 8;
  p1.orbit.center_w = contact; p1.orbit.radius_m = 0.5; p1.orbit.rate_radps = 1.0; p1.orbit.phase0_rad = M_PI_; p1.orbit.t_ref_s = 5;
  c.plan.phases = {p0, p1};
  c.noise.position_m = 1e-3; c.noise.velocity_mps = 5e-3; c.noise.attitude_rad = 0.1 * M_PI_ / 180; c.noise.rate_radps = 5e-3;
  c.dist.start_s = 5; c.dist.force_w_n = Eigen::Vector3d(0.2, -0.15, 0.15); c.dist.force_amplitude_w_n = Eigen::Vector3d(0.1, 0.05, 0.05);
  c.dist.frequency_hz = 0.5; c.dist.torque_b_nm = Eigen::Vector3d(5e-3, -3e-3, 2e-3); c.dist.torque_amplitude_b_nm = Eigen::Vector3d(1e-3, 1e-3, 1e-3);
  c.t_end = 14; c.metric_from = 8;
  return c;
}
inline Cfg helix_cfg(const control::ControllerParams& cp) {
  Cfg c; c.cp = cp;
  plan::Phase p0; p0.t_start_s = 0; p0.t_tbg_end_s = 2;
  p0.orbit.center_w = Eigen::Vector3d::Zero(); p0.orbit.radius_m = 0; p0.orbit.radius_rate_mps = 0.1; p0.orbit.rate_radps = 1.0; p0.orbit.climb_mps = 0.2;
  c.plan.phases = {p0};
  c.t_end = 15; c.metric_from = 2;
  return c;
}
inline Cfg loop_cfg(const control::ControllerParams& cp, bool xz) {
  Cfg c; c.cp = cp;
  plan::Phase p0; p0.t_start_s = 0; p0.t_tbg_end_s = 1.5;
  p0.orbit.center_w = Eigen::Vector3d(0, 0, 3); p0.orbit.axis_a_w = -Eigen::Vector3d::UnitZ();
  p0.orbit.axis_b_w = xz ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  p0.orbit.radius_m = 1.0; p0.orbit.rate_radps = 4.2; p0.orbit.turns = 4; p0.orbit.ramp_s = 0.5; p0.orbit.t_ref_s = 2.0;
  c.plan.phases = {p0};
  c.init.p_w = Eigen::Vector3d(0, 0, 2);
  const double dur = 8 * M_PI_ / 4.2 + 0.5;
  c.t_end = 2.0 + dur + 1.5; c.metric_from = 2.0; c.metric_to = 2.0 + dur;
  return c;
}
}  // namespace

// Catch scenario, paper V-A. Sensor noise (white, per axis, 1 kHz):
//  position 1 mm   - motion capture (Vicon-class) is 0.1-0.5 mm; 1 mm is a
//                    conservative figure that also covers fused GNSS-RTK/UWB;
//  velocity 5 mm/s - differentiated mocap after a ~50 Hz filter;
//  attitude 0.1 deg- mocap/AHRS fusion;
//  rates 0.005 rad/s - 3x the white noise of an ICM-20602-class gyro
//                    (0.004 deg/s/sqrt(Hz) over 500 Hz = 0.0016 rad/s).
// Disturbance from t = 5 s (catch_cfg): 0.29 N constant + 0.12 N sinusoid at
// 0.5 Hz, torque 6e-3 N m + 1.7e-3 N m sinusoid, plus the moment of the
// force about the CoP offset of the airframe (plant).
TEST(ClosedLoopCatch, ReachesTheContactPointAtTbThenTracksTheCircleUnderNoiseAndDisturbance) {
  const Cfg c = catch_cfg(control::catch_gains());
  const Res r = run(c);
  ASSERT_TRUE(r.finite);
  const double ratio = r.e_tb[0] / r.e0[0];
  std::printf("[ figures  ] catch: e0 %.3f m, e(t_b=5) %.2f mm (ratio %.2e), e(t_b=8) %.2f mm, RMS after 8 s %.2f mm, "
              "max %.2f mm, take-off fall %.1f mm, max |tau| %.2f N m, max T %.2f N\n",
              r.e0[0], 1e3 * r.e_tb[0], ratio, 1e3 * r.e_tb[1], 1e3 * r.rms, 1e3 * r.max_err, -1e3 * r.min_dz_start,
              r.max_torque, r.max_thrust);
  EXPECT_LE(r.e_tb[0], 2.5e-3); // the TBG leaves 5e-4 of the start error (delta 1e-3) plus noise
  EXPECT_LE(ratio, 2e-3);       // brief: e(t_b)/e0 <= 2e-3 (measured 1.5e-4)
  EXPECT_LE(r.e_tb[1], 5e-3);   // second TBG phase lands on the circle too
  EXPECT_LE(r.rms, 1e-3);       // issue #12: <= 1 mm (measured 0.35 mm; brief: 5 mm)
}

// Arrival time independent of initial conditions and of the plant: one gain
// set, 20 random starts x mass and inertia scaled by 0.7, 1.0, 1.3.
TEST(ClosedLoopCatch, ArrivesAtTbFromTwentyRandomStartsOnThreePlantsWithOneGainSet) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  double worst = 0.0, worst_ratio = 0.0;
  for (int i = 0; i < 20; ++i) {
    Eigen::Vector3d d;
    do { d = Eigen::Vector3d(U(rng), U(rng), U(rng)); } while (d.norm() > 1 || d.norm() < 0.05);
    const Eigen::Vector3d p0 = Eigen::Vector3d(1, 1, 1) + 3.0 * d;  // within 3 m
    const double tilt = 15.0 * M_PI_ / 180.0 * std::fabs(U(rng));     // <= 15 deg
    const double az = M_PI_ * U(rng);
    const double yaw = 120.0 * M_PI_ / 180.0 * U(rng);                // <= 120 deg
    Eigen::Vector3d w0(U(rng), U(rng), U(rng));
    w0 *= 0.5 / std::max(1.0, w0.norm());                            // <= 0.5 rad/s
    for (double scale : {0.7, 1.0, 1.3}) {
      Cfg c = catch_cfg(control::catch_gains());
      c.init.p_w = p0;
      c.init.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
                    Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(az), std::sin(az), 0)));
      c.init.omega_b = w0;
      c.air.mass_kg *= scale;
      c.air.inertia_kgm2 *= scale;
      c.t_end = 5.0;
      const Res r = run(c);
      ASSERT_TRUE(r.finite) << i << " x" << scale;
      EXPECT_LE(r.e_tb[0], 5e-3) << "start " << i << " plant x" << scale << " e0 " << r.e0[0];
      worst = std::max(worst, r.e_tb[0]);
      worst_ratio = std::max(worst_ratio, r.e_tb[0] / r.e0[0]);
    }
  }
  std::printf("[ figures  ] sweep 20x3: worst e(t_b) %.2f mm, worst ratio %.2e\n", 1e3 * worst, worst_ratio);
}

TEST(ClosedLoopCatch, DefaultParamsAreTheCatchGains) {
  const control::ControllerParams d{}, c = control::catch_gains();
  EXPECT_EQ(d.position.kd, c.position.kd);
  EXPECT_EQ(d.position.gamma, c.position.gamma);
  EXPECT_EQ(d.attitude.kd, c.attitude.kd);
  EXPECT_EQ(d.attitude.alpha, c.attitude.alpha);
  EXPECT_EQ(d.u_filter_hz, c.u_filter_hz);
}

TEST(ClosedLoopCatch, ModelFreeTakeOffFallsOnlyAFewCentimetres) {
  // sigma(t0) = 0 -> u(t0) = 0: the vehicle falls until sigma has built the
  // weight. Measured on the heaviest plant (x1.3), no noise, from rest.
  for (double scale : {0.7, 1.0, 1.3}) {
    Cfg c = catch_cfg(control::catch_gains());
    c.noise = {};
    c.air.mass_kg *= scale;
    c.air.inertia_kgm2 *= scale;
    c.t_end = 1.0;
    const Res r = run(c);
    std::printf("[ figures  ] take-off fall, mass %.2f kg: %.1f mm\n", c.air.mass_kg, -1e3 * r.min_dz_start);
    EXPECT_GT(r.min_dz_start, -0.06);  // "a few cm"
    EXPECT_LT(r.min_dz_start, -0.005); // and it does fall: no hidden gravity feed-forward
  }
}

// Helix, paper V-B / Fig. 3: from rest at the origin, 1 rad/s, radius
// growing at 0.1 m/s, climbing at 0.2 m/s; TBG window [0, 2] s.
TEST(ClosedLoopAggressive, AscendingHelixFromTheGroundIsTrackedWithinFiveMillimetres) {
  const Res r = run(helix_cfg(control::aggressive_gains()));
  ASSERT_TRUE(r.finite);
  std::printf("[ figures  ] helix: e(t_b=2) %.3f mm, RMS after t_b %.3f mm, max %.3f mm, fall %.1f mm, max |tau| %.2f\n",
              1e3 * r.e_tb[0], 1e3 * r.rms, 1e3 * r.max_err, -1e3 * r.min_dz_start, r.max_torque);
  EXPECT_LE(r.rms, 5e-3);
}

// Loops, paper V-B / Fig. 4: radius 1 m at 4.2 rad/s (17.6 m/s^2 > g at the
// top: thrust points down), 4 turns, 0.5 s rate ramps, no noise.
void expect_four_flips(bool xz) {
  const Res r = run(loop_cfg(control::aggressive_gains(), xz));
  ASSERT_TRUE(r.finite);
  std::printf("[ figures  ] loops %s: flips %d, RMS during loops %.2f mm, max %.2f mm, max |tau| %.2f N m, max T %.2f N\n",
              xz ? "x-z" : "y-z", r.flips, 1e3 * r.rms, 1e3 * r.max_err, r.max_torque, r.max_thrust);
  EXPECT_EQ(r.flips, 4);
  EXPECT_LE(r.rms, 1e-2);   // brief: <= 1 cm (measured ~5.3 mm)
  EXPECT_LE(r.max_err, 2e-2);
}
TEST(ClosedLoopAggressive, FourVerticalLoopsInTheYzPlaneFlipFourTimesWithoutDiverging) { expect_four_flips(false); }
TEST(ClosedLoopAggressive, FourVerticalLoopsInTheXzPlaneFlipFourTimesWithoutDiverging) { expect_four_flips(true); }
