// kairos-agent: one vehicle's controller process (see agent_node.hpp).
//
//   kairos-agent --id I --scenario F [--dds V] [--domain D] [--plan-timeout-s 60]
//                [--idle-timeout-s 10] [--playout-steps 0] [--controller smc_tbg|lee]
//                [--fault none|nan-at-step:K|hang-at-step:K|exit-at-step:K|kill-at-step:K]
//
// --fault is a TEST HOOK for the system tests (fault injection), not a feature:
//   nan-at-step:K   sends a NaN thrust at step K, then continues normally
//   hang-at-step:K  stops answering from step K but stays alive
//   exit-at-step:K  calls _exit(1) at step K (a crash: no clean DDS shutdown)
// Exit codes: 0 answered the last step, 2 middleware / sim gone / no plan,
// 3 usage (bad flags, bad scenario, id not in the plan), 130 SIGINT/SIGTERM.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agent_node.hpp"
#include "kairos/node/common.hpp"
#include "kairos/scenario/agent.hpp"
#include "kairos/security/security.hpp"

int main(int argc, char** argv) {
  using namespace kairos;
  node::mark_process_start();
  CLI::App app{"kairos-agent: one quadrotor's controller (quaternion SMC + TBG, or Lee SE(3)) over DDS", "kairos-agent"};
  unsigned id = 0;
  std::string scenario_path, fault_text = "none", controller_text;
  node::DdsFlags dds_flags;
  agent_node::AgentOptions o;
  app.add_option("--id", id, "vehicle id (0-based)")->required();
  app.add_option("--scenario", scenario_path, "scenario file (only controller, dt and duration are read)")->required();
  node::add_dds_flags(app, dds_flags);
  app.add_option("--plan-timeout-s", o.plan_timeout_s, "give up when no plan arrives within this (default 60)")
      ->check(node::finite_positive());
  app.add_option("--idle-timeout-s", o.idle_timeout_s, "exit when no state arrives for this long (default 10)")
      ->check(node::finite_positive());
  app.add_option("--playout-steps", o.playout_steps,
                 "the sim's playout delay (kairos-sim --playout-steps, the same number): each command is computed for "
                 "the step it is applied at, from the state predicted there (default 0: none)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--controller", controller_text, "smc_tbg or lee: overrides the scenario's controller.type")
      ->check(CLI::IsMember({"smc_tbg", "lee"}));
  app.add_option("--fault", fault_text,
                 "TEST HOOK (fault injection): none|nan-at-step:K|hang-at-step:K|exit-at-step:K|kill-at-step:K (default none)");
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  const auto fault = agent_node::parse_fault(fault_text);
  if (!fault) {
    std::fprintf(stderr, "kairos-agent: --fault '%s' not understood: use none, nan-at-step:K, hang-at-step:K, exit-at-step:K or kill-at-step:K\n",
                 fault_text.c_str());
    return node::kExitUsage;
  }
  o.fault = *fault;
  o.id = id;
  const auto& stop = node::install_stop_handlers();
  try {
    const scenario::AgentScenario s = scenario::load_agent(scenario_path);
    // The controller section, dt and duration only (no plant section).
    o.controller = s.controller;
    o.replan_limits.accel_max_mps2 = s.catch_mission.accel_max_mps2;
    if (!controller_text.empty()) o.controller.type = *control::parse_controller_type(controller_text);
    o.dt_s = s.dt_s;
    o.last_step = scenario::last_step(s);
    // A scripted loss of this vehicle (section faults): the sim stops its
    // motors at that step and sends it no state from there; its agent is done
    // with the step before.
    for (const scenario::Fault& f : s.faults)
      if (f.vehicle == id) {
        const std::uint64_t lost = scenario::step_at(s, f.lost_at_s);
        o.last_step = std::min(o.last_step, lost > 0 ? lost - 1 : 0);
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-agent: %s\n", e.what());
    return node::kExitUsage;
  }
  try {
    o.vendor = dds::resolve_vendor(dds_flags.dds);
    o.security = node::security_for(dds_flags, security::agent_identity(id));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-agent: %s\n", e.what());
    return node::kExitUsage;
  }
  o.domain = dds_flags.domain;
  try {
    agent_node::AgentNode n(o, stop);
    return n.run();
  } catch (const dds::SecurityError& e) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: %s (check --secure %s: kairos security check)\n", id, e.what(),
                 dds_flags.secure.c_str());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: middleware error: %s\n", id, e.what());
    return node::kExitMiddleware;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: error: %s\n", id, e.what());
    return node::kExitMiddleware;
  }
}
