// Fuzz target: the scenario loader. Arbitrary text -> scenario::parse; the
// only error the API documents is ScenarioError (any other exception, a
// crash or a sanitizer report is a bug). A file that loads must satisfy what
// the loader validates, and the run set-up derived from it (initial states,
// plans, step counts, world) must be computable without crash or throw
// (make_plans documents ScenarioError as well).
#include <algorithm>
#include <cmath>
#include <string>

#include "fuzz_input.hpp"
#include "kairos/scenario/scenario.hpp"

namespace {
constexpr const char* kTarget = "fuzz_scenario";
// Bound on the vehicles planned per input: CAPT is cubic in the count and
// the derived set-up is the same code for 8 vehicles as for 100 000.
constexpr std::size_t kMaxAgents = 8;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kairos;
  const std::string text(reinterpret_cast<const char*>(data), size);
  scenario::Scenario s;
  try {
    s = scenario::parse(text, "fuzz.yaml");
  } catch (const scenario::ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.yaml: ", 0) != 0 ||
        std::any_of(what.begin(), what.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
      fuzz::fail(kTarget, "error is not one line naming the file: " + what);
    return 0;
  }
  if (!(s.dt_s >= 1e-5 && s.dt_s <= 0.1)) fuzz::fail(kTarget, "dt_s outside [1e-5, 0.1] accepted");
  if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s)) fuzz::fail(kTarget, "duration_s not finite positive");
  if (!(s.t_b_s() <= s.duration_s)) fuzz::fail(kTarget, "t_b after duration accepted");
  if (s.default_agents < 1 || s.default_agents > 100000) fuzz::fail(kTarget, "agents outside [1, 100000] accepted");

  const std::size_t n = std::min(s.default_agents, kMaxAgents);
  const auto initial = scenario::initial_states(s, n, s.seed);
  if (initial.size() != n) fuzz::fail(kTarget, "initial_states returned the wrong count");
  try {
    const plan::PlanResult plans = scenario::make_plans(s, initial);
    if (plans.vehicles.size() != n) fuzz::fail(kTarget, "make_plans returned the wrong count");
    for (const auto& vp : plans.vehicles)
      if (vp.phases.empty() || vp.phases.size() > 2) fuzz::fail(kTarget, "a plan without phases or with more than two");
  } catch (const scenario::ScenarioError&) {
  }
  (void)scenario::last_step(s);
  if (scenario::log_every(s, 0.0, n) < 1) fuzz::fail(kTarget, "log_every below 1");
  if (scenario::world_config(s, initial, s.seed).vehicles.size() != n) fuzz::fail(kTarget, "world_config count");
  return 0;
}
