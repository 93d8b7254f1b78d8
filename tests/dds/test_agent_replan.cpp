// kairos-agent's node (agent_node) adopts a plan revision over DDS (issue
// #16): a Plan sample with a newer plan_id for its vehicle is taken on the
// control thread and adopted at the first step at or after its first phase's
// t_start_s; an older one is ignored; every command equals, bit for bit, the
// one an in-process agent::Pilot gives for the same states with the same
// replan() at the same step; the final Status carries the plan_id flown and
// the switch time. This test is the sim and the planner (one participant) for
// one AgentNode running on its own thread, in lockstep (the next state is
// sent only when the command of the last one arrived), on loopback.
// Vendor: KAIROS_DDS; domain: KAIROS_AGENT_REPLAN_DOMAIN (tests/dds/CMakeLists.txt).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "agent_node.hpp"
#include "kairos/agent/pilot.hpp"
#include "kairos/dds/topics.hpp"
#include "kairos/plan/mission.hpp"
#include "kairos/wire/wire.hpp"

namespace {
using namespace kairos;
using namespace std::chrono_literals;
namespace msg = dds::msg;

int test_domain() {
  const char* d = std::getenv("KAIROS_AGENT_REPLAN_DOMAIN");
  return d ? std::atoi(d) : 0;
}

plan::VehiclePlan catch_plan(double t_now, const Eigen::Vector3d& target, std::uint32_t plan_id) {
  plan::CatchMission m;
  plan::CatchReplan at;
  at.t_now_s = t_now;
  at.target_w = target;
  at.ids = {0};
  at.positions_w = {Eigen::Vector3d(-0.6, -0.3, 0.4)};
  at.move_infeasible = false;
  plan::VehiclePlan p = plan::replan_catch(m, at).plans.vehicles[0];
  p.plan_id = plan_id;
  return p;
}

msg::Plan on_wire(const plan::VehiclePlan& p) {
  wire::PlanHeader h;
  h.n_vehicles = 1;
  h.target_w = p.contact_w;
  return wire::to_msg(p, h);
}
}  // namespace

TEST(AgentNodeReplan, AdoptsANewerRevisionAtItsStartStepIgnoresAnOlderOneAndReportsIt) {
  ASSERT_GT(test_domain(), 0) << "KAIROS_AGENT_REPLAN_DOMAIN not set (tests/dds/CMakeLists.txt sets it)";
  const Eigen::Vector3d target(1, 1, 1), move(0.3, 0, 0);
  const plan::VehiclePlan first = catch_plan(0.0, target, 1);
  const plan::VehiclePlan revised = catch_plan(1.0, target + move, 2);  // due at t = 1 s
  const plan::VehiclePlan stale = catch_plan(1.2, target - move, 1);    // older than revision 2: ignored

  agent_node::AgentOptions o;
  o.id = 0;
  o.dt_s = 1e-3;
  o.last_step = 1500;
  o.vendor = dds::resolve_vendor("");
  o.domain = test_domain();
  o.plan_timeout_s = 30;
  o.idle_timeout_s = 10;

  auto p = dds::make_participant(o.vendor, o.domain, {});
  auto plan_w = dds::topics::kPlan.writer(*p);
  auto state_w = dds::topics::vehicle_state(0).writer(*p);
  auto cmd_r = dds::topics::vehicle_command(0).reader(*p);
  auto status_r = dds::topics::kStatus.reader(*p);
  plan_w.write(on_wire(first));

  std::atomic<bool> stop{false};
  int rc = -1;
  std::thread agent([&] { rc = agent_node::AgentNode(o, stop).run(); });
  struct Join {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Join() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } join{agent, stop};
  ASSERT_TRUE(state_w.wait_for_matched(1, 30s) && cmd_r.wait_for_matched(1, 30s)) << "the agent did not match";

  agent::Pilot expected(o.controller, first);
  bool switched = false;
  for (std::uint64_t k = 0; k <= o.last_step; ++k) {
    const double t = static_cast<double>(k) * o.dt_s;
    if (k == 100) plan_w.write(on_wire(revised));
    if (k == 300) plan_w.write(on_wire(stale));
    core::VehicleState x;
    x.p_w = Eigen::Vector3d(-0.6, -0.3, 0.4) + t * Eigen::Vector3d(0.2, 0.1, 0.05);
    x.v_w = Eigen::Vector3d(0.2, 0.1, 0.05);
    const msg::VehicleState sample = wire::to_msg(0, k, t, x);
    state_w.write(sample);
    if (!switched && t >= revised.phases.front().t_start_s) {
      ASSERT_TRUE(expected.replan(t, x, revised));
      switched = true;
    }
    EXPECT_FALSE(expected.replan(t, x, stale));
    const core::Command want = expected.update(t, o.dt_s, x);
    std::optional<msg::Command> got;
    // A state sent before the agent's reader matched it is lost: sent again
    // every 0.5 s (the agent answers a state once; a repeat gets the same command).
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    auto resend = std::chrono::steady_clock::now() + 500ms;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      cmd_r.wait_for_data(50ms);
      while (auto c = cmd_r.take_one())
        if (c->step == k) got = *c;
      if (!got && std::chrono::steady_clock::now() > resend) {
        state_w.write(sample);
        resend += 500ms;
      }
    }
    ASSERT_TRUE(got) << "no command for step " << k;
    const core::Command c = wire::from_msg(*got);
    ASSERT_EQ(c.thrust_n, want.thrust_n) << "step " << k;
    ASSERT_EQ(c.torque_b, want.torque_b) << "step " << k;
  }
  agent.join();
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(expected.plan_id(), 2u);

  // The last status (done) reports the revision flown and its switch.
  std::optional<msg::AgentStatus> last;
  while (auto s = status_r.take_one()) last = *s;
  ASSERT_TRUE(last);
  EXPECT_EQ(last->phase, msg::AgentStatus::kDone);
  EXPECT_EQ(last->plan_id, 2u);
  EXPECT_EQ(last->plan_switch_t_s, 1.0);
  EXPECT_GT(last->plan_switch_ns, 0);
}
