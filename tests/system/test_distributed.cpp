// The distributed run, process by process (not via the launcher): kairos-sim +
// kairos-planner + 2 kairos-agent on catch.yaml. Lockstep must reproduce the
// in-process trajectory.csv byte for byte, on every vendor and across vendors.
// Each test uses its own DDS domain, KAIROS_TEST_DOMAIN_BASE + 0..11 (reserved
// for this binary by tests/system/CMakeLists.txt), so that ctest may run them in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

using kairos::test::ProcessResult;
using kairos::test::read_file;
using kairos::test::read_json;
using kairos::test::run_process;

namespace {

const std::string kCatch = std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml";
constexpr auto kTimeout = std::chrono::seconds(120);
// The domain of test number `offset` (0..11, one per test).
int domain(int offset) { return KAIROS_TEST_DOMAIN_BASE + offset; }

struct RunResult {
  ProcessResult sim, planner, intruder;
  std::vector<ProcessResult> agents;
  std::string dir;
};

struct RunSpec {
  std::string name;
  int domain = -1;  // set by every test: domain(offset)
  std::string sim_dds = "cyclone", planner_dds = "cyclone";
  std::vector<std::string> agent_dds{"cyclone", "cyclone"};
  std::vector<std::vector<std::string>> agent_extra{{}, {}};  // e.g. {"--fault=nan-at-step:5"}
  std::vector<std::string> sim_extra;
  std::string intruder_thrust;  // non-empty: a foreign process answers vehicle 0's states with this thrust
};

// Starts every process at once (one thread each; run_process bounds each one).
RunResult run_distributed(const RunSpec& spec) {
  RunResult r;
  r.dir = kairos::test::fresh_dir(spec.name);
  const std::string dom = std::to_string(spec.domain);
  std::vector<std::string> sim{KAIROS_SIM_BIN, "--scenario", kCatch, "--agents", std::to_string(spec.agent_dds.size()),
                               "--dds", spec.sim_dds, "--domain", dom, "--out", r.dir, "--start-timeout-s", "60"};
  sim.insert(sim.end(), spec.sim_extra.begin(), spec.sim_extra.end());
  const std::vector<std::string> planner{KAIROS_PLANNER_BIN, "--scenario", kCatch, "--agents",
                                         std::to_string(spec.agent_dds.size()), "--dds", spec.planner_dds, "--domain", dom,
                                         "--out", r.dir, "--start-timeout-s", "60"};
  r.agents.resize(spec.agent_dds.size());
  std::vector<std::thread> threads;
  threads.emplace_back([&] { r.sim = run_process(sim, kTimeout); });
  threads.emplace_back([&] { r.planner = run_process(planner, kTimeout); });
  for (std::size_t i = 0; i < spec.agent_dds.size(); ++i) {
    std::vector<std::string> a{KAIROS_AGENT_BIN, "--id", std::to_string(i), "--scenario", kCatch, "--dds", spec.agent_dds[i],
                               "--domain", dom, "--plan-timeout-s", "60"};
    if (i < spec.agent_extra.size()) a.insert(a.end(), spec.agent_extra[i].begin(), spec.agent_extra[i].end());
    threads.emplace_back([&r, i, a] { r.agents[i] = run_process(a, kTimeout); });
  }
  if (!spec.intruder_thrust.empty())
    threads.emplace_back([&] {
      r.intruder = run_process({KAIROS_PROBE_BIN, "--role", "intruder", "--dds", spec.sim_dds, "--domain", dom, "--vehicle",
                                "0", "--thrust", spec.intruder_thrust, "--timeout-ms", "90000"},
                               kTimeout);
    });
  for (auto& t : threads) t.join();
  return r;
}

std::string describe(const RunResult& r) {
  std::string s = "--- sim (" + std::to_string(r.sim.exit_code) + ")\n" + r.sim.output + "--- planner (" +
                  std::to_string(r.planner.exit_code) + ")\n" + r.planner.output;
  if (!r.intruder.output.empty()) s += "--- intruder (" + std::to_string(r.intruder.exit_code) + ")\n" + r.intruder.output;
  for (std::size_t i = 0; i < r.agents.size(); ++i)
    s += "--- agent " + std::to_string(i) + " (" + std::to_string(r.agents[i].exit_code) + ")\n" + r.agents[i].output;
  return s;
}

// The reference: `kairos run catch.yaml --inprocess --no-plot` (same seed), once.
const std::string& reference_csv() {
  static const std::string csv = [] {
    const std::string dir = kairos::test::fresh_dir("inprocess-ref");
    const ProcessResult p = run_process({KAIROS_BIN, "run", kCatch, "--inprocess", "--no-plot", "--out", dir}, kTimeout);
    EXPECT_EQ(p.exit_code, 0) << p.output;
    return read_file(dir + "/trajectory.csv");
  }();
  return csv;
}

void expect_lockstep_identical(const RunSpec& spec) {
  const RunResult r = run_distributed(spec);
  ASSERT_FALSE(r.sim.timed_out) << describe(r);
  EXPECT_EQ(r.sim.exit_code, 0) << describe(r);
  EXPECT_EQ(r.planner.exit_code, 0) << describe(r);
  for (const auto& a : r.agents) EXPECT_EQ(a.exit_code, 0) << describe(r);

  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  EXPECT_EQ(m["mode"], "lockstep");
  EXPECT_EQ(m["success"], true) << m.dump(2);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["missing_commands"], 0);
    EXPECT_EQ(v["lost"], false);
  }
  const auto pj = read_json(r.dir + "/planner.json");
  ASSERT_TRUE(pj.is_object()) << describe(r);
  EXPECT_EQ(pj["success"], true) << pj.dump(2);
  for (const auto& v : pj["vehicles"]) EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();

  const std::string csv = read_file(r.dir + "/trajectory.csv");
  const std::string& ref = reference_csv();
  ASSERT_FALSE(ref.empty());
  ASSERT_EQ(csv.size(), ref.size()) << "trajectory.csv differs in size from the in-process run";
  if (csv != ref) {
    std::size_t i = 0;
    while (i < csv.size() && csv[i] == ref[i]) ++i;
    const std::size_t line = static_cast<std::size_t>(std::count(ref.begin(), ref.begin() + static_cast<long>(i), '\n')) + 1;
    FAIL() << "trajectory.csv differs from the in-process run at byte " << i << " (line " << line << ")";
  }
}

}  // namespace

// Issue 13: a process unrelated to the run answers every state of vehicle 0
// on its command topic. The sim takes vehicle 0's commands from its agent's
// participant only (pinned at the ready handshake): the intruder's samples are
// counted and ignored, the trajectory is the in-process one byte for byte.
static void expect_intruder_ignored(const std::string& name, int dom, const std::string& thrust,
                                    const std::string& vendor = "cyclone") {
  RunSpec s;
  s.name = name;
  s.domain = dom;
  s.intruder_thrust = thrust;
  s.sim_dds = s.planner_dds = vendor;
  s.agent_dds = {vendor, vendor};
  const RunResult r = run_distributed(s);
  ASSERT_FALSE(r.sim.timed_out) << describe(r);
  EXPECT_EQ(r.sim.exit_code, 0) << describe(r);
  EXPECT_EQ(r.intruder.exit_code, 0) << describe(r);
  EXPECT_NE(r.sim.output.find("not its agent"), std::string::npos) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  const auto& v0 = m["vehicles"][0];
  EXPECT_GT(v0["foreign_commands"].get<int>(), 0) << m.dump(2);
  EXPECT_EQ(v0["rejected_commands"], 0) << m.dump(2);  // foreign samples are not the agent's rejected ones
  EXPECT_EQ(v0["lost"], false) << m.dump(2);
  EXPECT_LE(v0["arrival_error_m"].get<double>(), 0.005) << v0.dump();
  EXPECT_EQ(m["vehicles"][1]["foreign_commands"], 0);
  const std::string csv = read_file(r.dir + "/trajectory.csv");
  EXPECT_TRUE(csv == reference_csv()) << "trajectory.csv with the intruder differs from the in-process run";
}

#ifdef KAIROS_TEST_CYCLONE
TEST(SystemLockstep, CatchOverCycloneEqualsInProcess) {
  RunSpec s;
  s.name = "lockstep-cyclone";
  s.domain = domain(0);
  expect_lockstep_identical(s);
}

// An agent that sends a NaN thrust at step 2500 and repeats that answer to
// every re-send of state 2500 (the agent answers a state once and repeats its
// cached command): the NaN never answers the step, so vehicle 1 gets no valid
// command for step 2500 and is lost after the step timeout, named as an agent
// that sends invalid commands (not as hung), motors stopped; vehicle 0 flies on.
TEST(SystemFaults, NanCommandIsRejectedAndCounted) {
  RunSpec s;
  s.name = "fault-nan";
  s.domain = domain(3);
  s.agent_extra = {{}, {"--fault=nan-at-step:2500", "--idle-timeout-s", "2"}};
  s.sim_extra = {"--step-timeout-ms", "500"};
  const RunResult r = run_distributed(s);
  EXPECT_NE(r.sim.output.find("non-finite"), std::string::npos) << describe(r);
  EXPECT_EQ(r.sim.exit_code, 1) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  const auto& v1 = m["vehicles"][1];
  // The NaN and each repeat of it (one per 100 ms re-send, until the 500 ms timeout).
  EXPECT_GE(v1["rejected_commands"].get<int>(), 1) << m.dump(2);
  EXPECT_EQ(v1["lost"], true) << m.dump(2);
  EXPECT_EQ(v1["lost_reason"].get<std::string>().rfind("agent sends invalid commands", 0), 0u) << m.dump(2);
  EXPECT_NEAR(v1["lost_at_s"].get<double>(), 2.5, 1e-9);
  const auto& v0 = m["vehicles"][0];
  EXPECT_EQ(v0["rejected_commands"], 0);
  EXPECT_EQ(v0["lost"], false);
  EXPECT_LE(v0["arrival_error_m"].get<double>(), 0.005);
  EXPECT_EQ(r.agents[0].exit_code, 0) << describe(r);
}

// An agent that dies mid-flight: the sim names it (liveliness), stops its
// motors, flies the other one to the end and exits 1.
TEST(SystemFaults, DeadAgentIsLostAndTheRunGoesOn) {
  RunSpec s;
  s.name = "fault-exit";
  s.domain = domain(4);
  s.agent_extra = {{}, {"--fault=exit-at-step:3000"}};
  const RunResult r = run_distributed(s);
  EXPECT_EQ(r.sim.exit_code, 1) << describe(r);
  EXPECT_EQ(r.agents[0].exit_code, 0) << describe(r);
  EXPECT_EQ(r.agents[1].exit_code, 1) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  EXPECT_EQ(m["steps"], 12001);
  const auto& v1 = m["vehicles"][1];
  EXPECT_EQ(v1["lost"], true) << m.dump(2);
  EXPECT_EQ(v1["lost_reason"], "agent process died (liveliness lost)") << m.dump(2);
  EXPECT_NEAR(v1["lost_at_s"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(m["vehicles"][0]["lost"], false);
  EXPECT_LE(m["vehicles"][0]["arrival_error_m"].get<double>(), 0.005);
}

// An agent that hangs (alive, silent): lost after --step-timeout-ms.
TEST(SystemFaults, HungAgentIsLostAfterTheStepTimeout) {
  RunSpec s;
  s.name = "fault-hang";
  s.domain = domain(5);
  s.agent_extra = {{"--fault=hang-at-step:4000", "--idle-timeout-s", "2"}, {}};
  s.sim_extra = {"--step-timeout-ms", "500"};
  const RunResult r = run_distributed(s);
  EXPECT_EQ(r.sim.exit_code, 1) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  const auto& v0 = m["vehicles"][0];
  EXPECT_EQ(v0["lost"], true) << m.dump(2);
  EXPECT_EQ(v0["lost_reason"], "no command for 500 ms (agent hung)");
  EXPECT_NEAR(v0["lost_at_s"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(m["vehicles"][1]["lost"], false);
  EXPECT_EQ(r.agents[1].exit_code, 0) << describe(r);
  EXPECT_EQ(r.agents[0].exit_code, 2) << describe(r);  // the hung one: no more states, idle timeout
}

// Realtime at 2x: transport latency in the loop; still a catch at t_b and a
// run that meets every criterion. On a loaded host the sim's catch-up bursts
// (up to 5 ms of wall clock, 10 steps at rate 2) and the agents' scheduling
// delays age a held command by up to ~50 steps: without a playout delay the
// loop (rate loop ~130 rad/s) then diverged on the circle in 3 of 4 suite
// runs. A playout of kPlayoutSteps (10 ms of wall clock) makes that delay
// fixed and known, and the agents predict over it. It still depends on the
// scheduler keeping a 2 kHz pace (label retry, tests/system/CMakeLists.txt);
// lockstep is the deterministic check.
constexpr const char* kPlayoutSteps = "20";
TEST(SystemRealtime, CatchAtTwiceRealTime) {
  RunSpec s;
  s.name = "realtime-cyclone";
  s.domain = domain(6);
  s.sim_extra = {"--mode", "realtime", "--rate", "2", "--playout-steps", kPlayoutSteps};
  s.agent_extra = {{"--playout-steps", kPlayoutSteps}, {"--playout-steps", kPlayoutSteps}};
  const RunResult r = run_distributed(s);
  EXPECT_EQ(r.sim.exit_code, 0) << describe(r);
  for (const auto& a : r.agents) EXPECT_EQ(a.exit_code, 0) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  EXPECT_EQ(m["mode"], "realtime");
  EXPECT_TRUE(m.contains("command_age_p99_steps"));
  EXPECT_TRUE(m.contains("command_age_histogram"));
  EXPECT_EQ(m["steps"], 12001);
  for (const auto& v : m["vehicles"]) {
    EXPECT_EQ(v["lost"], false);
    EXPECT_TRUE(v.contains("command_age_p99_steps"));
    ASSERT_TRUE(v["arrival_error_m"].is_number()) << v.dump();
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump() << " realtime_overruns " << m["realtime_overruns"];
  }
}

// A 40-step playout (a 40 ms loop delay, as 20 ms one-way at real time) in
// lockstep, so deterministic: the sim integrates each answer 40 steps after
// its state, the agents predict over those steps. Measured 1.67 / 1.32 mm at
// t_b (1.53 / 1.38 with no delay), RMS after t_b 1.27 / 1.14 mm: the
// scenario's criteria (5 mm) hold.
TEST(SystemLockstep, CatchHoldsOverAFortyStepPlayoutDelay) {
  RunSpec s;
  s.name = "lockstep-playout40";
  s.domain = domain(11);
  s.sim_extra = {"--playout-steps", "40"};
  s.agent_extra = {{"--playout-steps", "40"}, {"--playout-steps", "40"}};
  const RunResult r = run_distributed(s);
  ASSERT_FALSE(r.sim.timed_out) << describe(r);
  EXPECT_EQ(r.sim.exit_code, 0) << describe(r);
  const auto m = read_json(r.dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << describe(r);
  EXPECT_EQ(m["success"], true) << m.dump(2);
  for (const auto& v : m["vehicles"]) {
    ASSERT_TRUE(v["arrival_error_m"].is_number()) << v.dump();
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_LE(v["rms_error_after_tb_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["missing_commands"], 0);
  }
}

TEST(SystemIntegrity, ForeignNanWriterIsIgnored) { expect_intruder_ignored("intruder-nan", domain(8), "nan"); }
TEST(SystemIntegrity, ForeignHugeThrustWriterIsIgnored) { expect_intruder_ignored("intruder-1e4", domain(9), "1e4"); }

TEST(SystemUsage, AgentIdOutsideThePlan) {
  RunSpec s;
  s.name = "bad-id";
  s.domain = domain(7);
  s.agent_dds = {"cyclone"};
  s.agent_extra = {{}};
  // One vehicle in the run, plus a stray agent with id 5.
  std::thread t([&] { (void)run_distributed(s); });
  const ProcessResult a = run_process({KAIROS_AGENT_BIN, "--id", "5", "--scenario", kCatch, "--domain", std::to_string(domain(7)),
                                       "--plan-timeout-s", "30"},
                                      kTimeout);
  t.join();
  EXPECT_EQ(a.exit_code, 3) << a.output;
  EXPECT_NE(a.output.find("vehicle id 5 does not exist: the plan has 1 vehicles (ids 0..0)"), std::string::npos) << a.output;
}
#endif

#ifdef KAIROS_TEST_FASTDDS
// The same over Fast DDS (its writer GUIDs come from SampleInfo::sample_identity).
TEST(SystemIntegrity, ForeignNanWriterIsIgnoredOverFastDds) {
  expect_intruder_ignored("intruder-nan-fastdds", domain(10), "nan", "fastdds");
}

TEST(SystemLockstep, CatchOverFastDdsEqualsInProcess) {
  RunSpec s;
  s.name = "lockstep-fastdds";
  s.domain = domain(1);
  s.sim_dds = s.planner_dds = "fastdds";
  s.agent_dds = {"fastdds", "fastdds"};
  expect_lockstep_identical(s);
}
#endif

#if defined(KAIROS_TEST_FASTDDS) && defined(KAIROS_TEST_CYCLONE)
TEST(SystemLockstep, MixedVendorsEqualInProcess) {
  RunSpec s;
  s.name = "lockstep-mixed";
  s.domain = domain(2);
  s.sim_dds = s.planner_dds = "fastdds";
  s.agent_dds = {"cyclone", "cyclone"};
  expect_lockstep_identical(s);
}
#endif
