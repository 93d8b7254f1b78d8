// Plans for tests that drive the Recorder directly.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "kairos/plan/trajectory.hpp"

namespace kairos::test {

// Vehicle `id` holds at p; its one TBG window ends at t_b.
inline plan::VehiclePlan hold_plan(std::uint32_t id, const Eigen::Vector3d& p, double t_b) {
  plan::VehiclePlan vp;
  vp.vehicle_id = id;
  vp.contact_w = p;
  vp.phases.push_back({0.0, t_b, plan::hold_at(p)});
  return vp;
}

}  // namespace kairos::test
