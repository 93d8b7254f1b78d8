// `kairos sweep` on the command line: its options (parsed by cli.cpp's
// parse_args, so the fuzz target sees them too).
#pragma once

#include <string>

#include "kairos/sweep/sweep.hpp"

namespace CLI {
class App;
}

namespace kairos::launch {

struct SweepCli {
  std::string scenario_path;
  sweep::Options opt;
  std::string out_dir;   ///< default runs/sweep-<scenario name>
  unsigned jobs = 0;     ///< 0: every core
  bool no_plot = false;
};

/// The `sweep` subcommand's arguments, bound to c.
void add_sweep_options(CLI::App& sub, SweepCli& c);

}  // namespace kairos::launch
