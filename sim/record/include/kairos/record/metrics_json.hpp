// metrics.json: the run's figures, read by other tools. Field names are a
// contract: keep them, add new ones freely.
#pragma once

#include <optional>
#include <string>

#include "kairos/record/recorder.hpp"

namespace kairos::record {

/// Why a run stopped.
enum class ExitReason {
  kCompleted,    ///< every step was flown
  kInterrupted,  ///< SIGINT/SIGTERM before the end (or before the start)
};
/// The metrics.json spelling: "completed", "interrupted".
const char* to_string(ExitReason r);

/// A sharded sim's part of the run (kairos-sim --shard S/M): metrics.json
/// gets a "shard" object, which the launcher's merge reads and drops.
struct ShardInfo {
  std::size_t index = 0, count = 1;
  std::string positions;     ///< the positions file, relative to the run directory
  long failure_vehicle = -1;  ///< id of the first vehicle failing the criteria (-1: none)
  double dt_s = 0.0;              ///< the step (min_separation_t_s = step * dt_s)
  double safety_distance_m = 0.0;  ///< the criterion the swarm's min separation must meet (0: none)
};

struct RunInfo {
  std::string scenario;
  std::uint64_t seed = 0;
  std::size_t agents = 0;
  std::string mode;    ///< "inprocess", "lockstep" or "realtime"
  std::string dds;     ///< "none" in process, else the vendor(s)
  double wall_s = 0.0;
  double safety_distance_m = 0.0;
  double ring_radius_m = 0.0;
  double planned_min_separation_m = 0.0;
  double t_b_s = 0.0;
  bool success = false;
  std::string failure;  ///< why success is false ("" when it is true)
  ExitReason exit_reason = ExitReason::kCompleted;
  std::optional<ShardInfo> shard;
};

/// Writes metrics.json (atomically: a temporary file renamed into place).
void write_metrics_json(const std::string& path, const RunInfo& info, const RunMetrics& metrics);

}  // namespace kairos::record
