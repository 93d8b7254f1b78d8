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

TEST(PilotReplan, FiguresOfARevisionAtOneSecond) {
  for (ControllerType type : {ControllerType::kSmcTbg, ControllerType::kLee}) {
    std::vector<Revision> none;
    std::vector<Revision> revs{{1.0, [](double t, const Eigen::Vector3d& p) { return moved_plan(t, p, 2); }, {}}};
    const std::vector<Step> a = fly(type, none, 9.0), b = fly(type, revs, 9.0);
    const std::size_t k1 = step_of(1.0), kb = step_of(5.0), k8 = step_of(8.0);
    const Eigen::Vector3d p2 = mission().target_w + kMove;
    std::printf("%s: e(t_b) held plan %.3f mm, revised %.3f mm (to the new target), at 8 s %.3f mm\n", name(type),
                1e3 * (a[kb].p_true - mission().target_w).norm(), 1e3 * (b[kb].p_true - p2).norm(),
                1e3 * (b[k8].p_true - a[k8].p_true - kMove).norm());
    for (std::size_t k = k1 - 2; k <= k1 + 2; ++k)
      std::printf("  k %zu  dref %.3e  dS %.3e  dSq %.3e  du %.3e  |u_k - u_k-1| %.3e (held %.3e)\n", k,
                  (b[k].ref_p - a[k].ref_p).norm(), (b[k].s - a[k].s).norm(), (b[k].s_q - a[k].s_q).norm(),
                  (b[k].u - a[k].u).norm(), (b[k].u - b[k - 1].u).norm(), (a[k].u - a[k - 1].u).norm());
  }
}
