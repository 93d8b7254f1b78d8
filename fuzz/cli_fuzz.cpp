// Fuzz target: the command-line parsers. Input: one selector byte, two bytes
// of agent count, then NUL-separated argv words.
//  * `kairos run ...`: launch::parse_args then launch::apply_run_flags, the
//    launcher's whole command line. They never exit, never throw; a usage
//    error is exit code 3 with a message, --help is 0 with the help text; an
//    accepted command line has every value in its documented range (finite
//    positive rates, a domain 0-232, fault and --only ids below the agent count).
//  * `kairos sweep ...`: the same, its values in their ranges.
//  * kairos-agent's --fault SPEC (agent_node::parse_fault): never throws;
//    an accepted spec is "none"/"" or KIND:K.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "agent_node.hpp"
#include "cli.hpp"
#include "kairos/node/exit_codes.hpp"
#include "fuzz_input.hpp"

namespace {
using namespace kairos;
constexpr const char* kTarget = "fuzz_cli";
constexpr std::size_t kMaxWords = 64;

void expect(bool ok, const std::string& what) {
  if (!ok) fuzz::fail(kTarget, what);
}

void launcher(std::size_t agents, const std::string& words) {
  std::vector<std::string> args{"kairos"};
  std::size_t start = 0;
  while (start <= words.size() && args.size() < kMaxWords) {
    const std::size_t end = std::min(words.find('\0', start), words.size());
    args.push_back(words.substr(start, end - start));
    start = end + 1;
  }
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  auto parsed = launch::parse_args(static_cast<int>(argv.size()), argv.data(), out, err);
  if (const int* rc = std::get_if<int>(&parsed)) {
    expect(*rc == 0 || *rc == node::kExitUsage, "parse_args returned exit code " + std::to_string(*rc));
    expect(*rc != 0 || !out.str().empty(), "exit 0 without help text");
    expect(*rc == 0 || !err.str().empty(), "usage error without a message");
    return;
  }
  launch::Cli& c = std::get<launch::Cli>(parsed);
  if (c.sweep) {  // `kairos sweep ...`: every value in its documented range
    const launch::SweepCli& w = c.sweep_cli;
    expect(w.opt.cases >= 4 && w.opt.cases <= 1000000, "--cases out of range accepted");
    expect(w.opt.mass_spread >= 0.0 && w.opt.mass_spread <= 0.9, "--mass-spread outside 0-0.9 accepted");
    expect(w.opt.inertia_spread >= 0.0 && w.opt.inertia_spread <= 0.9, "--inertia-spread outside 0-0.9 accepted");
    expect(w.jobs <= 4096, "--jobs out of range accepted");
    return;
  }
  expect(c.opt.agents == 0 || (c.opt.agents >= 1 && c.opt.agents <= 100000), "--agents out of range accepted");
  expect(c.opt.log_hz == 0.0 || (std::isfinite(c.opt.log_hz) && c.opt.log_hz > 0.0), "--log-hz not finite positive");
  expect(std::isfinite(c.dist.rate) && c.dist.rate > 0.0, "--rate not finite positive");
  expect(c.dist.mode == "lockstep" || c.dist.mode == "realtime", "--mode outside lockstep|realtime");
  const std::string e = launch::apply_run_flags(c, agents);
  if (!e.empty()) {
    expect(e.find('\n') == std::string::npos, "apply_run_flags error is not one line: " + e);
    return;
  }
  expect(c.dist.domain >= -1 && c.dist.domain <= 232, "--domain outside 0-232 accepted");
  for (const auto& f : c.dist.faults) expect(f.first < agents, "--fault id beyond the agents accepted");
  for (const std::size_t a : c.dist.only_agents) expect(a < agents, "--only agent beyond the agents accepted");
}

void fault(const std::string& text) {
  const auto f = agent_node::parse_fault(text);
  if (!f) return;
  if (f->kind == agent_node::Fault::kNone) {
    expect(text.empty() || text == "none", "'" + text + "' parsed as no fault");
    return;
  }
  expect(text.find(':') != std::string::npos, "a fault without ':' accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const std::uint8_t which = in.byte();
  const std::size_t agents = 1 + in.raw<std::uint16_t>() % 1000;
  const std::string words = in.rest();
  if (which % 4 == 3) fault(words);
  else launcher(agents, words);
  return 0;
}
