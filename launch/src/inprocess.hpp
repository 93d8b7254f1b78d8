// The in-process run: plant, plan and every controller in one process, one
// thread. The reference the distributed run must reproduce bit for bit.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "kairos/scenario/scenario.hpp"

namespace kairos::launch {

struct RunOptions {
  std::size_t agents = 0;      ///< 0: the scenario's default
  std::uint64_t seed = 0;      ///< used when has_seed
  bool has_seed = false;
  std::string out_dir;         ///< run directory (created)
  double log_hz = 0.0;         ///< 0: the scenario's (thinned for large N)
  bool plot = true;
  bool progress = false;       ///< progress line on stderr
  bool record = false;         ///< write run.mcap: every kairos topic, stamped with sim time
  std::uint64_t delay_steps = 0;  ///< commands computed at step k are integrated at step k + D
};

/// Resolved run parameters shared by every mode.
struct RunSetup {
  std::size_t agents;
  std::uint64_t seed;
  std::uint64_t steps;      ///< last step index (duration / dt)
  std::uint64_t log_every;  ///< CSV decimation
};
RunSetup resolve(const scenario::Scenario& s, const RunOptions& o);

/// Runs the scenario in process; returns the exit code (0 success, 1 criteria not met, 130 interrupted).
int run_inprocess(const scenario::Scenario& s, const RunOptions& o, const std::atomic<bool>& stop);

/// Renders plot.png in `dir` with Debian's python3 + matplotlib; false (with
/// a one-line warning on stderr) when that is not possible. Data is never touched.
bool render_plot(const std::string& dir);

/// Runs `python3 DATA_DIR/script args...` (bounded to 120 s); false, with a
/// one-line warning naming `product`, when it cannot.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& product);

}  // namespace kairos::launch
