// Exact conversions between the wire structs (kairos::dds::msg, the mirror of
// idl/kairos.idl) and kairos' core / plan types.
//
// Exactness is the contract: every double is copied as is (no normalisation,
// no recomputation), so a state, a command or a plan that crosses the wire
// compares equal, double for double, to the one that was sent. The lockstep
// distributed run relies on this to reproduce the in-process run bit for bit.
//
// Quaternions: the wire is scalar first (w, x, y, z); Eigen stores x, y, z, w.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/dds/messages.hpp"
#include "kairos/plan/trajectory.hpp"

namespace kairos::wire {

namespace msg = kairos::dds::msg;

/// A message that cannot be converted (e.g. a plan with too many phases).
class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --- vehicle state -------------------------------------------------------
msg::VehicleState to_msg(std::uint32_t id, std::uint64_t step, double t_s, const core::VehicleState& x,
                         std::int64_t stamp_ns = 0);
core::VehicleState from_msg(const msg::VehicleState& m);

// --- command -------------------------------------------------------------
msg::Command to_msg(std::uint32_t id, std::uint64_t step, const core::Command& c, std::int64_t state_stamp_ns = 0,
                    std::int64_t stamp_ns = 0);
core::Command from_msg(const msg::Command& m);

// --- plan ----------------------------------------------------------------
/// Header fields of a Plan that the VehiclePlan itself does not carry
/// (plan_id is VehiclePlan::plan_id).
struct PlanHeader {
  std::uint32_t n_vehicles = 0;
  Eigen::Vector3d target_w = Eigen::Vector3d::Zero();  ///< the mission's meeting point (catch: the balloon)
};
/// Throws WireError when the plan has more than msg::Plan::kMaxPhases phases.
/// t_b_s is the end of the first TBG window (phases[0].t_tbg_end_s, 0 without phases).
msg::Plan to_msg(const plan::VehiclePlan& p, const PlanHeader& h);
/// Throws WireError when n_phases is above kMaxPhases.
plan::VehiclePlan from_msg(const msg::Plan& m);
PlanHeader header_of(const msg::Plan& m);

msg::Phase to_msg(const plan::Phase& ph);
plan::Phase from_msg(const msg::Phase& m);

// --- target fix ------------------------------------------------------------
/// The sim's noisy fix of target `target` (0: the catch's balloon) at step k.
msg::TargetFix to_msg(std::uint32_t target, std::uint64_t step, double t_s, const Eigen::Vector3d& fix_w,
                      std::int64_t stamp_ns = 0);
/// The fix's position. Throws WireError when it is not finite: no estimator
/// may fold such a fix in (it would make every later plan NaN).
Eigen::Vector3d fix_position(const msg::TargetFix& m);

// --- swarm (true states, chunks of 32) --------------------------------------
msg::SwarmVehicle to_swarm_vehicle(std::uint32_t id, bool alive, const core::VehicleState& x);
core::VehicleState from_swarm_vehicle(const msg::SwarmVehicle& v);

/// Valid entries of a received chunk (vehicles[0 .. count-1]). Throws
/// WireError when count is above kChunk: such a sample breaks the contract.
std::size_t swarm_count(const msg::SwarmState& s);

/// Number of SwarmState chunks for n vehicles (ceil(n / 32), at least 1).
std::size_t swarm_chunks(std::size_t n);
/// Chunk c of the swarm at `step` (vehicles c*32 .. min(n, c*32+32)-1);
/// alive[i] != 0 marks a simulated vehicle (empty: all alive).
msg::SwarmState to_swarm_chunk(std::uint32_t chunk, std::uint64_t step, double t_s,
                               const std::vector<core::VehicleState>& states, const std::vector<char>& alive = {});

}  // namespace kairos::wire
