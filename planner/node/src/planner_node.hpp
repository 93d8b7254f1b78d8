// The planner node: waits for the sim's SwarmState of step 0 (the TRUE
// initial states, equal double for double to scenario::initial_states()),
// plans with scenario::make_plans exactly as the in-process run does,
// publishes one Plan per vehicle (transient local) and reports each vehicle's
// arrival error at t_b from the swarm stream.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "kairos/dds/dds.hpp"
#include "kairos/scenario/core.hpp"

namespace kairos::planner_node {

struct PlannerOptions {
  scenario::Core scenario;
  std::size_t agents = 0;
  dds::Vendor vendor = dds::Vendor::Cyclone;
  int domain = 0;
  dds::Security security;
  std::string out_dir;
  double start_timeout_s = 60.0;
  double idle_timeout_s = 10.0;  ///< the sim is gone when no swarm sample arrives for this long
};

/// Runs the planner; returns the process exit code.
int run(const PlannerOptions& o, const std::atomic<bool>& stop);

}  // namespace kairos::planner_node
