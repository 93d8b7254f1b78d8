#include "shard.hpp"

#include <algorithm>
#include <cctype>

#include "kairos/wire/wire.hpp"

namespace kairos::sim_node {

namespace {
bool whole(const std::string& s, std::size_t& v) {
  if (s.empty() || s.size() > 9) return false;
  v = 0;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  return true;
}
}  // namespace

bool parse_shard(const std::string& text, std::size_t vehicles, ShardSpec& out, std::string& error) {
  const auto slash = text.find('/');
  ShardSpec s;
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.index) || !whole(text.substr(slash + 1), s.count)) {
    error = "--shard '" + text + "' is not S/M (shard S of M sims, 0 <= S < M; e.g. --shard 0/2)";
    return false;
  }
  if (s.count == 0) {
    error = "--shard " + text + ": the number of sims M must be at least 1 (e.g. --shard 0/2)";
    return false;
  }
  if (s.index >= s.count) {
    error = "--shard " + text + ": shard index " + std::to_string(s.index) + " out of range, the shards of " +
            std::to_string(s.count) + " sims are 0-" + std::to_string(s.count - 1);
    return false;
  }
  if (s.count > vehicles) {
    error = "--shard " + text + ": " + std::to_string(s.count) + " sims for " + std::to_string(vehicles) +
            " vehicle(s) leave a sim with none (use at most --agents sims)";
    return false;
  }
  out = s;
  return true;
}

std::vector<std::uint32_t> shard_ids(const ShardSpec& s, std::size_t n) {
  std::vector<std::uint32_t> ids;
  for (std::size_t i = s.index; i < n; i += s.count) ids.push_back(static_cast<std::uint32_t>(i));
  return ids;
}

world::WorldConfig shard_world(world::WorldConfig all, const std::vector<std::uint32_t>& ids) {
  std::vector<world::VehicleSetup> v;
  v.reserve(ids.size());
  for (std::uint32_t id : ids) v.push_back(all.vehicles.at(id));
  all.vehicles = std::move(v);
  all.ids = ids;
  return all;
}

std::vector<dds::msg::SwarmState> shard_swarm(const ShardSpec& s, std::size_t n_total, const std::vector<std::uint32_t>& ids,
                                              std::uint64_t step, double t_s, const std::vector<core::VehicleState>& states,
                                              const std::vector<char>& live) {
  constexpr std::size_t kChunk = dds::msg::SwarmState::kChunk;
  std::vector<dds::msg::SwarmState> out;
  std::vector<core::VehicleState> part;
  std::vector<char> part_live;
  for (std::size_t first = 0, j = 0; first < std::max<std::size_t>(ids.size(), 1); first += kChunk, ++j) {
    const std::size_t last = std::min(ids.size(), first + kChunk);
    part.assign(states.begin() + static_cast<std::ptrdiff_t>(first), states.begin() + static_cast<std::ptrdiff_t>(last));
    part_live.assign(live.begin() + static_cast<std::ptrdiff_t>(first), live.begin() + static_cast<std::ptrdiff_t>(last));
    dds::msg::SwarmState m = wire::to_swarm_chunk(0, step, t_s, part, part_live);
    m.chunk = static_cast<std::uint32_t>(s.index + s.count * j);
    m.n_total = static_cast<std::uint32_t>(n_total);
    for (std::size_t q = 0; q < last - first; ++q) m.vehicles[q].id = ids[first + q];
    out.push_back(m);
  }
  return out;
}

record::SuccessCriteria shard_criteria(record::SuccessCriteria c, const ShardSpec& s) {
  if (s.count > 1) c.safety_distance_m = 0.0;
  return c;
}

record::ShardInfo shard_info(const ShardSpec& s, const record::RunMetrics& m, const record::SuccessCriteria& c) {
  record::ShardInfo info;
  info.index = s.index;
  info.count = s.count;
  info.positions = kPositionsFile;
  info.safety_distance_m = c.safety_distance_m;
  for (const record::VehicleMetrics& v : m.vehicles) {
    record::RunMetrics one;
    one.vehicles = {v};
    if (!record::meets(one, shard_criteria(c, s))) {
      info.failure_vehicle = static_cast<long>(v.id);
      break;
    }
  }
  return info;
}

}  // namespace kairos::sim_node
