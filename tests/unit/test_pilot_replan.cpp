// agent::Pilot::replan (issue #16, re-planning without a jump): a newer plan
// revision adopted mid-flight keeps the reference and the sliding surfaces
// continuous, the vehicle still arrives at the absolute t_b, and an older or
// equal revision changes nothing. Both controllers, on the in-process plant
// (sim/dynamics RigidBody + sensor noise, 1 kHz), the catch of paper V-A
// (plan::plan_catch / plan::replan_catch, target (1, 1, 1), t_b = 5 s, circle
// after it, wind from 5 s as in test_closed_loop_missions).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "kairos/agent/pilot.hpp"
#include "kairos/dynamics/airframe.hpp"
#include "kairos/dynamics/sensor_noise.hpp"
#include "kairos/plan/mission.hpp"

namespace {
using namespace kairos;
using control::ControllerType;

constexpr double kDt = 1e-3;
constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kStart(-0.6, -0.3, 0.4);
const Eigen::Vector3d kMove(0.3, 0.0, 0.0);  // the revision moves the target 0.3 m

plan::CatchMission mission(const Eigen::Vector3d& target = Eigen::Vector3d(1, 1, 1)) {
  plan::CatchMission m;
  m.target_w = target;
  return m;
}

plan::VehiclePlan first_plan() { return plan::plan_catch(mission(), {kStart}).vehicles[0]; }

// The planner's revision at t_now from the vehicle's position then: the
// target moved by kMove, the same absolute t_b.
plan::VehiclePlan moved_plan(double t_now, const Eigen::Vector3d& p_now, std::uint32_t plan_id,
                             const Eigen::Vector3d& move = kMove) {
  plan::CatchReplan at;
  at.t_now_s = t_now;
  at.target_w = mission().target_w + move;
  at.ids = {0};
  at.positions_w = {p_now};
  plan::VehiclePlan p = plan::replan_catch(mission(), at).plans.vehicles[0];
  p.plan_id = plan_id;
  return p;
}

control::ControllerConfig config(ControllerType type) {
  control::ControllerConfig c;
  c.type = type;
  return c;
}

// What one step gave: the true position before it, the reference and the
// controller's continuity witnesses.
struct Step {
  Eigen::Vector3d p_true, ref_p, ref_v, ref_a;
  Eigen::Vector3d s, s_q, sigma, u;  // SMC: S (48), S_q (47), sigma (46), u (51); Lee: F_d in u
  core::Command cmd;
};
struct Revision {
  double t_s;
  std::function<plan::VehiclePlan(double, const Eigen::Vector3d&)> make;  // (t_now, true position)
  std::optional<bool> adopted;  // replan()'s answer
};

std::vector<Step> fly(ControllerType type, std::vector<Revision>& revs, double t_end_s) {
  dynamics::AirframeParams air;
  dynamics::DisturbanceParams dist;
  dist.start_s = 5;
  dist.force_w_n = Eigen::Vector3d(0.2, -0.15, 0.15);
  dist.force_amplitude_w_n = Eigen::Vector3d(0.1, 0.05, 0.05);
  dist.frequency_hz = 0.5;
  dist.torque_b_nm = Eigen::Vector3d(5e-3, -3e-3, 2e-3);
  dist.torque_amplitude_b_nm = Eigen::Vector3d(1e-3, 1e-3, 1e-3);
  dynamics::NoiseParams noise;
  noise.position_m = 1e-3;
  noise.velocity_mps = 5e-3;
  noise.attitude_rad = 0.1 * kPi / 180;
  noise.rate_radps = 5e-3;
  core::VehicleState init;
  init.p_w = kStart;
  dynamics::RigidBody body(air, dist, init);
  dynamics::SensorNoise sensor(noise, 42, 0);
  agent::Pilot pilot(config(type), first_plan());

  const auto n = static_cast<std::size_t>(std::llround(t_end_s / kDt));
  std::vector<Step> out;
  out.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const core::VehicleState meas = sensor.measure(body.state());
    for (Revision& r : revs)
      if (!r.adopted && std::llround(r.t_s / kDt) == static_cast<long long>(k))
        r.adopted = pilot.replan(t, meas, r.make(t, body.state().p_w));
    Step st;
    st.p_true = body.state().p_w;
    st.cmd = pilot.update(t, kDt, meas);
    const control::Reference& ref = pilot.last_reference();
    st.ref_p = ref.p_w;
    st.ref_v = ref.v_w;
    st.ref_a = ref.a_w;
    if (const control::Controller* smc = pilot.controller().smc()) {
      const control::PositionSmcState& ps = smc->position().state();
      st.s = ps.s;
      st.s_q = ps.s_q;
      st.sigma = ps.sigma;
      st.u = ps.u;
    } else {
      st.u = pilot.controller().lee()->state().f_d;
    }
    out.push_back(st);
    body.step(st.cmd, t, kDt);
  }
  return out;
}

std::size_t step_of(double t) { return static_cast<std::size_t>(std::llround(t / kDt)); }

const char* name(ControllerType t) { return control::to_string(t); }

}  // namespace

TEST(PilotReplan, StartsWithTheFirstPlansRevision) {
  const agent::Pilot pilot(config(ControllerType::kSmcTbg), first_plan());
  EXPECT_EQ(pilot.plan_id(), 1u);
  EXPECT_EQ(pilot.switched_t_s(), -1.0);
}

// The revision at t1 = 1 s moves the target 0.3 m. Up to t1 both flights are
// the same to the bit (same plant, same noise draws), so any difference at the
// switch is the revision's. Tolerances: over one step the transition moves
// the reference by 10 |dp| (dt / T)^3 = 5e-11 m and its velocity by
// 30 |dp| dt^2 / T^3 = 1.4e-7 m/s (T = t_b - t1 = 4 s), and K_d = 15 N s/m
// turns such a velocity into micronewtons; the bounds below are 20x those,
// and 5 orders below the step-to-step change of u from sensor noise (~0.3 N).
// A switch that jumped would show the 0.3 m offset: S by rho(t1) 0.3 m/s,
// u by K_d rho(t1) 0.3 = tens of N (SMC), F_d by k_x 0.3 = 45 N (Lee).
TEST(PilotReplan, ARevisionAtOneSecondIsContinuousAndArrivesAtTheSameTb) {
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    SCOPED_TRACE(name(type));
    std::vector<Revision> none;
    std::vector<Revision> revs{{1.0, [](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 2); }, {}}};
    const std::vector<Step> a = fly(type, none, 5.5), b = fly(type, revs, 5.5);
    ASSERT_TRUE(revs[0].adopted.value_or(false));
    const std::size_t k1 = step_of(1.0), kb = step_of(5.0);
    for (std::size_t k = 0; k < k1; ++k) ASSERT_EQ(b[k].cmd.thrust_n, a[k].cmd.thrust_n) << k;
    for (std::size_t k = k1; k <= k1 + 1; ++k) {
      EXPECT_LT((b[k].ref_p - a[k].ref_p).norm(), 1e-9) << k;
      EXPECT_LT((b[k].ref_v - a[k].ref_v).norm(), 3e-6) << k;
      EXPECT_LT((b[k].ref_a - a[k].ref_a).norm(), 1e-3) << k;
      EXPECT_LT((b[k].s - a[k].s).norm(), 3e-6) << k;      // S (48); Lee: 0 = 0
      EXPECT_LT((b[k].s_q - a[k].s_q).norm(), 3e-6) << k;  // S_q (47)
      EXPECT_LT((b[k].sigma - a[k].sigma).norm(), 1e-9) << k;
      EXPECT_LT((b[k].u - a[k].u).norm(), 1e-2) << k;  // u (51) / F_d
      EXPECT_LT(std::fabs(b[k].cmd.thrust_n - a[k].cmd.thrust_n), 1e-2) << k;
    }
    // The same absolute t_b: the reference reaches the new contact point at
    // rest (checked one step before t_b, where the circle phase starts), and
    // the vehicle is within the catch's 5 mm of it at t_b.
    const Eigen::Vector3d p2 = mission().target_w + kMove;
    EXPECT_LT((b[kb - 1].ref_p - p2).norm(), 1e-9);
    EXPECT_LT(b[kb - 1].ref_v.norm(), 1e-6);
    const double e_held = (a[kb].p_true - mission().target_w).norm(), e_rev = (b[kb].p_true - p2).norm();
    std::printf("[ figures  ] %s: e(t_b) %.3f mm held plan, %.3f mm revised at 1 s (0.3 m move)\n", name(type),
                1e3 * e_held, 1e3 * e_rev);
    EXPECT_LT(e_rev, 5e-3);
  }
}

TEST(PilotReplan, AnOlderOrEqualRevisionChangesNothing) {
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    SCOPED_TRACE(name(type));
    std::vector<Revision> none;
    std::vector<Revision> stale{{1.0, [](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 1); }, {}},
                                {1.5, [](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 0); }, {}}};
    const std::vector<Step> a = fly(type, none, 2.0), b = fly(type, stale, 2.0);
    EXPECT_FALSE(stale[0].adopted.value_or(true));
    EXPECT_FALSE(stale[1].adopted.value_or(true));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(b[k].cmd.thrust_n, a[k].cmd.thrust_n) << k;
      ASSERT_EQ(b[k].cmd.torque_b, a[k].cmd.torque_b) << k;
    }
  }
  // Revision 3 held, then 2 arrives late: ignored.
  agent::Pilot pilot(config(ControllerType::kSmcTbg), first_plan());
  core::VehicleState x;
  x.p_w = kStart;
  pilot.update(0.0, kDt, x);
  EXPECT_TRUE(pilot.replan(0.5, x, moved_plan(0.5, kStart, 3)));
  EXPECT_FALSE(pilot.replan(0.6, x, moved_plan(0.6, kStart, 2, -kMove)));
  EXPECT_EQ(pilot.plan_id(), 3u);
  EXPECT_EQ(pilot.switched_t_s(), 0.5);
  EXPECT_EQ(pilot.plan().contact_w, mission().target_w + kMove);
}

TEST(PilotReplan, BadRevisionsAreRejectedWithAReason) {
  agent::Pilot pilot(config(ControllerType::kSmcTbg), first_plan());
  core::VehicleState x;
  plan::VehiclePlan other = moved_plan(0.5, kStart, 2);
  other.vehicle_id = 3;
  EXPECT_THROW(pilot.replan(0.5, x, other), std::invalid_argument);
  plan::VehiclePlan empty = moved_plan(0.5, kStart, 2);
  empty.phases.clear();
  EXPECT_THROW(pilot.replan(0.5, x, empty), std::invalid_argument);
  EXPECT_EQ(pilot.plan_id(), 1u);
}

// A late estimator correction: 3 mm, 0.2 s before t_b (window 0.2 s >= the
// 0.1 s floor and the 0.07 s that 3 mm needs at 4 m/s^2): still on time.
TEST(PilotReplan, ALateSmallCorrectionStillArrivesAtTb) {
  const Eigen::Vector3d small(0.0, 0.003, 0.0);
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    SCOPED_TRACE(name(type));
    std::vector<Revision> revs{
        {4.8, [&](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 2, small); }, {}}};
    const std::vector<Step> b = fly(type, revs, 5.0);
    ASSERT_TRUE(revs[0].adopted.value_or(false));
    const std::size_t kb = step_of(5.0);
    const Eigen::Vector3d p2 = mission().target_w + small;
    EXPECT_LT((b[kb - 1].ref_p - p2).norm(), 1e-8);  // 10 |dp| (dt / T)^3 = 3.8e-9 m left one step before
    const double e = (b[kb].p_true - p2).norm();
    std::printf("[ figures  ] %s: e(t_b) %.3f mm after a 3 mm correction at t_b - 0.2 s\n", name(type), 1e3 * e);
    EXPECT_LT(e, 5e-3);
  }
}

// 0.3 m, 0.2 s before t_b: that needs sqrt(10/sqrt(3) 0.3 / 4) = 0.66 s at
// 4 m/s^2, so the transition is stretched to 0.66 s instead of asking 26 m/s^2:
// the reference never exceeds accel_max (the quintic from rest peaks exactly
// at it) and is continuous; at t_b the circle phase takes over as planned.
TEST(PilotReplan, ATooShortWindowIsStretchedToTheAirframesAcceleration) {
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    SCOPED_TRACE(name(type));
    std::vector<Revision> none;
    std::vector<Revision> revs{{4.8, [](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 2); }, {}}};
    const std::vector<Step> a = fly(type, none, 5.0), b = fly(type, revs, 5.0);
    ASSERT_TRUE(revs[0].adopted.value_or(false));
    const std::size_t k1 = step_of(4.8), kb = step_of(5.0);
    EXPECT_LT((b[k1].ref_p - a[k1].ref_p).norm(), 1e-9);
    EXPECT_LT((b[k1].ref_v - a[k1].ref_v).norm(), 1e-6);
    double a_max = 0.0;
    for (std::size_t k = k1; k < kb; ++k) a_max = std::max(a_max, (b[k].ref_a - a[k].ref_a).norm());
    EXPECT_LT(a_max, plan::CatchMission{}.accel_max_mps2 * (1 + 1e-9));
    EXPECT_GT(a_max, 1.0);  // it did move
    const double joined_s = plan::min_tbg_window_s(kMove.norm(), plan::CatchMission{}.accel_max_mps2);
    EXPECT_GT(4.8 + joined_s, 5.0);
  }
}

// After t_b the catch circles the target (second phase, TBG window 5..8 s).
// A revision at 6 s re-centres the circle 0.3 m away: the transition joins the
// new circle at the same window end, 8 s. A revision at 9 s, after that window,
// has no window left: it is joined after the shortest window for 0.3 m (0.66 s).
plan::VehiclePlan recentred(std::uint32_t plan_id) {
  plan::VehiclePlan p = first_plan();
  p.plan_id = plan_id;
  p.contact_w += kMove;
  for (plan::Phase& ph : p.phases) ph.orbit.center_w += kMove;
  return p;
}

TEST(PilotReplan, ARevisionAfterTbRecentresTheCircleWithoutAJump) {
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    SCOPED_TRACE(name(type));
    for (double t_rev : {6.0, 9.0}) {
      std::vector<Revision> none;
      std::vector<Revision> revs{{t_rev, [](double, const Eigen::Vector3d&) { return recentred(2); }, {}}};
      const std::vector<Step> a = fly(type, none, 11.0), b = fly(type, revs, 11.0);
      ASSERT_TRUE(revs[0].adopted.value_or(false));
      const std::size_t k1 = step_of(t_rev);
      EXPECT_LT((b[k1].ref_p - a[k1].ref_p).norm(), 1e-9);
      EXPECT_LT((b[k1].ref_v - a[k1].ref_v).norm(), 1e-5);
      EXPECT_LT((b[k1].s - a[k1].s).norm(), 1e-4);
      EXPECT_LT((b[k1].u - a[k1].u).norm(), 1e-2);
      const double t_join =
          t_rev < 8.0 ? 8.0 : t_rev + plan::min_tbg_window_s(kMove.norm(), plan::CatchMission{}.accel_max_mps2);
      const std::size_t kj = step_of(std::ceil(t_join / kDt) * kDt);
      // From the join on, the reference is the new circle: the held one moved by 0.3 m.
      EXPECT_LT((b[kj].ref_p - a[kj].ref_p - kMove).norm(), 1e-9);
      double worst_after = 0.0, worst_held = 0.0;
      for (std::size_t k = kj; k < b.size(); ++k) {
        worst_after = std::max(worst_after, (b[k].p_true - b[k].ref_p).norm());
        worst_held = std::max(worst_held, (a[k].p_true - a[k].ref_p).norm());
      }
      std::printf("[ figures  ] %s: re-centred at %.0f s: largest error to the new circle after %.2f s %.3f mm "
                  "(held circle %.3f mm)\n",
                  name(type), t_rev, t_join, 1e3 * worst_after, 1e3 * worst_held);
      // 5 mm and more for the SMC joined at 9.66 s: after its TBG window it has
      // only the constant gains (48) to follow the 0.66 s transition, and the
      // lag it built decays after the join (4.5 mm measured).
      EXPECT_LT(worst_after, 10e-3);
    }
  }
}
