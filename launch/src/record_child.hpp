// `kairos run --record` over DDS: kairos-record as one more supervised child,
// started before every other process so that its readers exist before the
// sim's first sample, and stopped (SIGTERM: it takes what its readers hold,
// then finishes the file) once the others are done.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "supervisor.hpp"

namespace kairos::launch {

struct RecordChild {
  std::string bin_dir;     ///< where kairos-record is
  std::string dds;         ///< vendor ("" = KAIROS_DDS, else cyclone)
  int domain = 0;
  std::string out_dir;     ///< run.mcap goes here
  std::size_t vehicles = 0;
  double budget_s = 0;     ///< the run's bound: the recorder's start and idle timeouts
  std::vector<std::string> env;  ///< extra environment entries (discovery_plan.hpp)
};

/// Spawns kairos-record and waits (at most 20 s) until it reports its readers
/// created. Returns its child index; throws std::runtime_error naming the
/// problem (with the last line of its log) when it exits or does not get ready.
std::size_t start_recorder(Supervisor& sup, const RecordChild& r, const std::string& logs_dir);

/// Sends SIGTERM and waits (at most `grace`) for it to finish the file.
/// Returns "" when it exited 0 or 130 (stopped as asked), else an error line.
std::string stop_recorder(Supervisor& sup, std::size_t child, std::chrono::milliseconds grace);

}  // namespace kairos::launch
