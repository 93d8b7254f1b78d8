// Which vehicles one kairos-sim integrates when the swarm is split over M
// sims (`kairos-sim --shard S/M`): vehicle i belongs to shard i mod M. The
// vehicles do not interact in the plant (each airframe, its disturbance and
// its sensor-noise stream depend on its own state and id only), so shard S
// steps its vehicles exactly as one sim would, bit for bit; only the
// swarm-wide figures (min separation) need every shard's states, and the
// launcher computes them from the shards' positions.bin (docs/distributed.md,
// "Sharded sim").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/dds/messages.hpp"
#include "kairos/record/metrics_json.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/world/world.hpp"

namespace kairos::sim_node {

/// A sharded sim's true positions of every step, in its run directory
/// (record::RecorderOptions::positions_path).
inline constexpr const char* kPositionsFile = "positions.bin";

struct ShardSpec {
  std::size_t index = 0;  ///< S, 0 <= S < count
  std::size_t count = 1;  ///< M, 1 <= M <= vehicles
};

/// "S/M" -> the spec, or "" and the one-line reason in `error` (checked
/// against the swarm size: every shard flies at least one vehicle).
bool parse_shard(const std::string& text, std::size_t vehicles, ShardSpec& out, std::string& error);

/// The vehicle ids of shard `s` in a swarm of n, ascending.
std::vector<std::uint32_t> shard_ids(const ShardSpec& s, std::size_t n);

/// The swarm's world config cut down to the vehicles `ids` (each keeps its
/// setup and, through WorldConfig::ids, its sensor-noise stream).
world::WorldConfig shard_world(world::WorldConfig all, const std::vector<std::uint32_t>& ids);

/// SwarmState instances of one shard's vehicles at step k: its vehicles in
/// id order, 32 per sample, keyed S + M j (j = 0, 1, ...) so that no two
/// shards write one instance (a keep-last reader would drop one of them).
/// With M = 1 these are exactly wire::to_swarm_chunk's chunks 0..; with
/// M > 1 a chunk holds ids S, S + M, ... (every reader places vehicles by
/// SwarmVehicle.id). `states` and `live` are indexed like `ids`.
std::vector<dds::msg::SwarmState> shard_swarm(const ShardSpec& s, std::size_t n_total, const std::vector<std::uint32_t>& ids,
                                              std::uint64_t step, double t_s, const std::vector<core::VehicleState>& states,
                                              const std::vector<char>& live);

/// The criteria a shard checks itself: every vehicle's. The separation is
/// the swarm's, pairs across shards included: the launcher checks it after
/// the merge (M = 1: unchanged).
record::SuccessCriteria shard_criteria(record::SuccessCriteria c, const ShardSpec& s);
/// metrics.json's "shard" object for this shard's metrics `m`.
record::ShardInfo shard_info(const ShardSpec& s, const record::RunMetrics& m, const record::SuccessCriteria& c);
/// Per-vehicle figures indexed locally (like `ids`) -> indexed by id, n in all.
template <class T>
std::vector<T> by_id(const std::vector<T>& local, const std::vector<std::uint32_t>& ids, std::size_t n) {
  std::vector<T> out(n);
  for (std::size_t i = 0; i < local.size() && i < ids.size(); ++i) out[ids[i]] = local[i];
  return out;
}

}  // namespace kairos::sim_node
