#include "sweep_cli.hpp"

#include <CLI/CLI.hpp>

namespace kairos::launch {

void add_sweep_options(CLI::App& sub, SweepCli& c) {
  sub.add_option("scenario", c.scenario_path, "scenario file, e.g. scenarios/catch.yaml")->required();
  sub.add_option("--controller", c.opt.controller, "smc_tbg or lee: the controller flown in every case (default: the scenario's controller.type)");
  sub.add_option("--cases", c.opt.cases, "number of cases, the 4 envelope corners included (default 100)")
      ->check(CLI::Range(4, 1000000));
  sub.add_option("--seed", c.opt.seed, "seed of the case sampling and of each case's sensor noise (default 1)");
  sub.add_option("--mass-spread", c.opt.mass_spread, "mass scaled in 1 +- spread (default 0.3)")->check(CLI::Range(0.0, 0.9));
  sub.add_option("--inertia-spread", c.opt.inertia_spread,
                 "each principal moment of inertia scaled independently in 1 +- spread (default 0.3)")
      ->check(CLI::Range(0.0, 0.9));
  sub.add_option("--delay-steps", c.opt.delay_steps, "command delay: computed at step k, applied at k + D (default 0)")
      ->check(CLI::Range(0, 100000));
  sub.add_option("--out", c.out_dir, "output directory (default: runs/sweep-<scenario name>)");
  sub.add_option("--jobs,-j", c.jobs, "worker threads (default: every core)")->check(CLI::Range(1, 4096));
  sub.add_flag("--no-plot", c.no_plot, "do not render sweep.png");
}

}  // namespace kairos::launch
