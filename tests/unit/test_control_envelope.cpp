// Robustness over the airframe envelope, through the WHOLE run: one vehicle
// of scenarios/catch.yaml (its plan, wind from 5 s, sensor noise, 12 s) on
// world::World + agent::Pilot, exactly as the in-process runner flies it,
// with mass and each principal inertia scaled INDEPENDENTLY in 0.7 .. 1.3.
// The controller is the shipped catch gain set; it never sees m or J.
//
// KAIROS_ENVELOPE_CASES=N (environment) adds N seeded random cases (random
// initial condition and random plant) to the Sweep test and prints every
// case: the investigation harness of issue #12 (KAIROS_ENVELOPE_GAINS: see
// sweep_gains()).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kairos/agent/pilot.hpp"
#include "kairos/plan/trajectory.hpp"
#include "kairos/scenario/scenario.hpp"
#include "kairos/world/world.hpp"

namespace {
using namespace kairos;
constexpr double kPi = 3.14159265358979323846;

struct Case {
  std::string name;
  scenario::InitialCondition ic;
  double mass_scale = 1.0;
  Eigen::Vector3d inertia_scale = Eigen::Vector3d::Ones();
};

struct Figures {
  double e_tb = -1, e_tb2 = -1;   // true error at t_b = 5 s and at the end of the second window (8 s) [m]
  double rms_after = 0;           // RMS error after the second window [m]
  double max_err_after_tb = 0;    // largest error after t_b [m]
  double max_rate = 0, t_max_rate = 0;  // largest |omega| after 1 s [rad/s]
  double max_thrust = 0, max_torque = 0;
  double first_rate_over_2 = -1;  // first time after 1 s with |omega| > 2 rad/s
  std::uint64_t saturated_steps = 0;
  bool diverged = false;
  double t_diverged = -1;
};

const scenario::Scenario& catch_scenario() {
  static const scenario::Scenario s = scenario::load(KAIROS_SCENARIO_DIR "/catch.yaml");
  return s;
}

// J' = S^1/2 J S^1/2, S = diag(inertia_scale): the principal moments (the
// diagonal, the off-diagonal products being small) scale independently and J'
// stays symmetric positive definite.
Eigen::Matrix3d scaled_inertia(const Eigen::Matrix3d& j, const Eigen::Vector3d& s) {
  const Eigen::Vector3d r = s.cwiseSqrt();
  return r.asDiagonal() * j * r.asDiagonal();
}

Figures fly(const Case& c, const control::ControllerParams& gains) {
  scenario::Scenario s = catch_scenario();
  s.vehicles = {c.ic};
  const auto initial = scenario::initial_states(s, 1, s.seed);
  const plan::PlanResult plans = scenario::make_plans(s, initial);
  world::WorldConfig wc = scenario::world_config(s, initial, s.seed);
  wc.vehicles[0].airframe.mass_kg *= c.mass_scale;
  wc.vehicles[0].airframe.inertia_kgm2 = scaled_inertia(wc.vehicles[0].airframe.inertia_kgm2, c.inertia_scale);
  world::World world(wc);
  agent::Pilot pilot(gains, plans.vehicles[0]);
  const plan::VehiclePlan& vp = plans.vehicles[0];
  const double t_b = vp.phases[0].t_tbg_end_s;
  const double t_b2 = vp.phases.size() > 1 ? vp.phases[1].t_tbg_end_s : t_b;

  Figures f;
  double sum2 = 0, e0 = 0;
  std::uint32_t phase = 0;
  std::size_t n2 = 0;
  const std::uint64_t steps = scenario::last_step(s);
  std::vector<core::Command> cmd(1);
  for (std::uint64_t k = 0; k <= steps; ++k) {
    const double t = world.time_s();
    const auto& meas = world.measure();
    cmd[0] = pilot.update(t, s.dt_s, meas[0]);
    const core::VehicleState& x = world.truth(0);
    const control::Reference ref = agent::Pilot::reference_at(vp, t);
    const double err = (x.p_w - ref.p_w).norm();
    if (k == 0 || ref.phase != phase) { phase = ref.phase; e0 = err; }
    if (std::fabs(t - t_b) < 0.5 * s.dt_s) f.e_tb = (x.p_w - plan::sample(vp.phases[0].orbit, t).p_w).norm();
    if (std::fabs(t - t_b2) < 0.5 * s.dt_s) f.e_tb2 = err;
    if (t > t_b2) { sum2 += err * err; ++n2; }
    if (t >= t_b) f.max_err_after_tb = std::max(f.max_err_after_tb, err);
    const double w = x.omega_b.norm();
    if (t > 1.0 && w > f.max_rate) { f.max_rate = w; f.t_max_rate = t; }
    if (t > 1.0 && w > 2.0 && f.first_rate_over_2 < 0) f.first_rate_over_2 = t;
    f.max_thrust = std::max(f.max_thrust, cmd[0].thrust_n);
    f.max_torque = std::max(f.max_torque, cmd[0].torque_b.cwiseAbs().maxCoeff());
    if (pilot.controller().saturated()) ++f.saturated_steps;
    // Diverged: no longer flying the mission: inside a TBG window farther
    // than the window started (x1.5, plus 0.2 m), 10 cm off after the last
    // window, a spin, or a non-finite state.
    if (!x.p_w.allFinite() || err > (t < t_b2 ? 1.5 * e0 + 0.2 : 0.1) || w > 30.0) {
      f.diverged = true;
      f.t_diverged = t;
      break;
    }
    if (k < steps) world.step(cmd);
  }
  f.rms_after = n2 ? std::sqrt(sum2 / static_cast<double>(n2)) : 0.0;
  return f;
}

scenario::InitialCondition paper_ic(int i) { return catch_scenario().vehicles.at(static_cast<std::size_t>(i)); }

// Seeded random initial condition (issue #12: within 3 m of the target, tilt
// <= 15 deg, yaw <= 120 deg, rates <= 0.5 rad/s, velocities <= 0.5 m/s).
scenario::InitialCondition random_ic(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  const Eigen::Vector3d target = catch_scenario().catch_mission.target_w;
  scenario::InitialCondition ic;
  Eigen::Vector3d d;
  do { d = Eigen::Vector3d(U(rng), U(rng), U(rng)); } while (d.norm() > 1.0 || d.norm() < 0.15);
  ic.position_w_m = target + 3.0 * d;
  ic.position_w_m.z() = std::max(ic.position_w_m.z(), 0.2);
  Eigen::Vector3d v(U(rng), U(rng), U(rng));
  ic.velocity_w_mps = v * (0.5 / std::max(1.0, v.norm()));
  const double tilt = 15.0 * std::fabs(U(rng)), az = kPi * U(rng);
  ic.roll_deg = tilt * std::cos(az);
  ic.pitch_deg = tilt * std::sin(az);
  ic.yaw_deg = 120.0 * U(rng);
  Eigen::Vector3d w(U(rng), U(rng), U(rng));
  ic.rates_b_radps = w * (0.5 / std::max(1.0, w.norm()));
  return ic;
}

void print(const Case& c, const Figures& f) {
  std::printf("[ case     ] %-14s m x%.2f J x(%.2f %.2f %.2f): e(5) %6.3f mm e(8) %6.3f mm RMS>8 %6.3f mm max>5 %7.2f mm "
              "|w|max %5.2f @%5.2f (>2 from %5.2f) Tmax %6.2f taumax %.3f sat %llu%s\n",
              c.name.c_str(), c.mass_scale, c.inertia_scale.x(), c.inertia_scale.y(), c.inertia_scale.z(), 1e3 * f.e_tb,
              1e3 * f.e_tb2, 1e3 * f.rms_after, 1e3 * f.max_err_after_tb, f.max_rate, f.t_max_rate, f.first_rate_over_2,
              f.max_thrust, f.max_torque, static_cast<unsigned long long>(f.saturated_steps),
              f.diverged ? (" DIVERGED at " + std::to_string(f.t_diverged)).c_str() : "");
}

// KAIROS_ENVELOPE_GAINS="key=value,..." overrides catch_gains() in the
// Sweep test (investigation only).
control::ControllerParams sweep_gains() {
  control::ControllerParams g = control::catch_gains();
  const char* env = std::getenv("KAIROS_ENVELOPE_GAINS");
  if (!env) return g;
  std::string all(env);
  std::size_t pos = 0;
  while (pos < all.size()) {
    std::size_t end = all.find(',', pos);
    if (end == std::string::npos) end = all.size();
    const std::string kv = all.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    const double v = std::atof(kv.c_str() + eq + 1);
    if (k == "pkd") g.position.kd.setConstant(v);
    else if (k == "palpha") g.position.alpha.setConstant(v);
    else if (k == "pgamma") g.position.gamma.setConstant(v);
    else if (k == "pphi") g.position.phi = v;
    else if (k == "pk") g.position.k = v;
    else if (k == "pdelta") g.position.tbg_delta = v;
    else if (k == "akd") g.attitude.kd.setConstant(v);
    else if (k == "aalpha") g.attitude.alpha = v;
    else if (k == "agamma") g.attitude.gamma.setConstant(v);
    else if (k == "aphi") g.attitude.phi = v;
    else if (k == "ak") g.attitude.k = v;
    else if (k == "atbg") g.attitude.tbg_s = v;
    else if (k == "uhz") g.u_filter_hz = v;
    else if (k == "tilt") g.desired.tilt_rate_max = v;
    else if (k == "tmax") g.attitude.torque_max_nm.setConstant(v);
    else ADD_FAILURE() << "unknown gain " << k;
  }
  return g;
}


// Through the whole run: no divergence, e(t_b) <= 2.5 mm (the position TBG
// with delta = 1e-3 leaves 5e-4 of a 2-3 m start, plus noise: worst 2.1 mm
// over these cases; #12's target is 1 mm), RMS on the circle (after the
// second window) <= 1 mm, and the command inside the safety envelope.
void expect_holds(const Case& c, const Figures& f, const control::ControllerParams& g) {
  print(c, f);
  EXPECT_FALSE(f.diverged) << c.name << " diverged at " << f.t_diverged << " s";
  EXPECT_LE(f.e_tb, 2.5e-3) << c.name;
  EXPECT_GE(f.e_tb, 0.0) << c.name;
  EXPECT_LE(f.rms_after, 1e-3) << c.name;
  // After t_b the 0.5 m move onto the circle is a TBG transient; it must
  // stay a fraction of that move, never a new excursion.
  EXPECT_LE(f.max_err_after_tb, 0.52) << c.name;
  EXPECT_LE(f.max_thrust, g.position.u_max_n) << c.name;
  EXPECT_LE(f.max_torque, g.attitude.torque_max_nm.maxCoeff()) << c.name;
  // With the envelope sized for the airframe, flying the mission never reaches it.
  EXPECT_EQ(f.saturated_steps, 0u) << c.name;
}

}  // namespace

// Mass x each principal inertia axis, independently, at 0.7 / 1.0 / 1.3
// (3 x 27 plants) from the paper's second initial condition (the one with
// initial rates); the envelope corners "light x heavy inertia" and the
// reverse are among them.
TEST(ControlEnvelope, MassTimesEachInertiaAxisAtCornersAndCentreHoldsThroughTheWholeRun) {
  const control::ControllerParams g = control::catch_gains();
  const double v[3] = {0.7, 1.0, 1.3};
  for (double m : v)
    for (double jx : v)
      for (double jy : v)
        for (double jz : v) {
          const Case c{"paper1", paper_ic(1), m, Eigen::Vector3d(jx, jy, jz)};
          expect_holds(c, fly(c, g), g);
        }
}

// Both paper initial conditions on the extreme plants (mass and inertia
// scaled together and crossed), and 16 seeded random initial conditions,
// every other one on a random plant.
TEST(ControlEnvelope, PaperAndSeededRandomInitialConditionsHoldThroughTheWholeRun) {
  const control::ControllerParams g = control::catch_gains();
  std::vector<Case> cases;
  for (int ic = 0; ic < 2; ++ic)
    for (double m : {0.7, 1.3})
      for (double j : {0.7, 1.3}) cases.push_back({"paper" + std::to_string(ic), paper_ic(ic), m, Eigen::Vector3d::Constant(j)});
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> S(0.7, 1.3);
  for (int i = 0; i < 16; ++i) {
    Case c{"random" + std::to_string(i), random_ic(rng)};
    if (i % 2 == 1) { c.mass_scale = S(rng); c.inertia_scale = Eigen::Vector3d(S(rng), S(rng), S(rng)); }
    cases.push_back(c);
  }
  for (const Case& c : cases) expect_holds(c, fly(c, g), g);
}

// A controller driven to diverge (attitude K_d 20x too small for the plant)
// still never commands outside the envelope, and says so.
TEST(ControlEnvelope, ADivergingControllerStaysInsideTheEnvelopeAndReportsSaturation) {
  control::ControllerParams g = control::catch_gains();
  g.attitude.kd.setConstant(0.04);
  g.position.kd.setConstant(60.0);
  const Case c{"paper0", paper_ic(0), 0.7, Eigen::Vector3d::Constant(1.3)};
  const Figures f = fly(c, g);
  print(c, f);
  EXPECT_TRUE(f.diverged);  // the premise: these gains do lose the vehicle
  EXPECT_GT(f.saturated_steps, 0u);
  EXPECT_LE(f.max_thrust, g.position.u_max_n);
  EXPECT_LE(f.max_torque, g.attitude.torque_max_nm.maxCoeff());
}

// Investigation harness (issue #12): the paper's initial conditions x mass
// and inertia 0.7/1.0/1.3 plus KAIROS_ENVELOPE_CASES random cases, with
// KAIROS_ENVELOPE_GAINS overrides; every case printed, targets asserted.
TEST(ControlEnvelope, Sweep) {
  std::vector<Case> cases;
  const double lo = 0.7, hi = 1.3;
  for (int ic = 0; ic < 2; ++ic)
    for (double m : {lo, 1.0, hi})
      for (double j : {lo, 1.0, hi}) cases.push_back({"paper" + std::to_string(ic), paper_ic(ic), m, Eigen::Vector3d::Constant(j)});
  const char* env = std::getenv("KAIROS_ENVELOPE_CASES");
  const int extra = env ? std::atoi(env) : 0;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> S(lo, hi);
  for (int i = 0; i < extra; ++i) {
    Case c{"random" + std::to_string(i), random_ic(rng)};
    if (i % 2 == 1) { c.mass_scale = S(rng); c.inertia_scale = Eigen::Vector3d(S(rng), S(rng), S(rng)); }
    cases.push_back(c);
  }
  int diverged = 0;
  double worst_tb = 0, worst_rms = 0;
  const control::ControllerParams g = sweep_gains();
  for (const Case& c : cases) {
    const Figures f = fly(c, g);
    expect_holds(c, f, g);
    if (f.diverged) { ++diverged; continue; }
    worst_tb = std::max(worst_tb, f.e_tb);
    worst_rms = std::max(worst_rms, f.rms_after);
  }
  std::printf("[ figures  ] %zu cases: %d diverged, worst e(t_b) %.3f mm, worst RMS after 8 s %.3f mm\n", cases.size(),
              diverged, 1e3 * worst_tb, 1e3 * worst_rms);
}
