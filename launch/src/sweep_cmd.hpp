// `kairos sweep SCENARIO ...`: the shell around kairos/sweep/sweep.hpp: the
// thread pool, the progress line, sweep.json and sweep.png.
#pragma once

#include <atomic>

#include "sweep_cli.hpp"

namespace kairos::launch {

/// Exit code: 0 every case passed, 1 some case diverged or failed the
/// scenario's criteria, 3 bad usage, 130 interrupted.
int run_sweep(SweepCli& c, const std::atomic<bool>& stop);

}  // namespace kairos::launch
