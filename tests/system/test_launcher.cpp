// The distributed system through the `kairos run` launcher: sim, planner and
// agent processes over DDS, each vendor and mixed, faults and shutdown.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <dirent.h>
#include <set>
#include <thread>

#include "kairos_run.hpp"

using namespace kairos::test;

// Each test uses its own domain, kDomainBase + 0..11 (reserved for this binary by
// tests/system/CMakeLists.txt), so that ctest can run them in parallel.
namespace {
RunResult kairos_run(const std::string& name, std::vector<std::string> extra, int timeout_s = 240) {
  RunResult r;
  r.dir = fresh_dir(name);
  std::vector<std::string> argv{kBin, "run", kCatch, "--out", r.dir, "--no-plot"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.proc = run_process(argv, std::chrono::seconds(timeout_s));
  r.metrics = read_json(r.dir + "/metrics.json");
  return r;
}

// kairos processes whose command line names this domain (none may outlive a run).
int processes_on_domain(int domain) {
  int n = 0;
  DIR* d = opendir("/proc");
  if (!d) return 0;
  while (dirent* e = readdir(d)) {
    if (!std::isdigit(static_cast<unsigned char>(e->d_name[0]))) continue;
    std::string cmd = read_file(std::string("/proc/") + e->d_name + "/cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find("kairos-") != std::string::npos && cmd.find("--domain " + std::to_string(domain) + " ") != std::string::npos)
      ++n;
  }
  closedir(d);
  return n;
}

std::set<std::string> dev_shm() {
  std::set<std::string> names;
  if (DIR* d = opendir("/dev/shm")) {
    while (dirent* e = readdir(d)) names.insert(e->d_name);
    closedir(d);
  }
  return names;
}

void expect_catch(const RunResult& r, double tol_m) {
  ASSERT_TRUE(r.metrics.is_object()) << r.proc.output;
  ASSERT_EQ(r.metrics["vehicles"].size(), 2u);
  for (const auto& v : r.metrics["vehicles"]) EXPECT_LE(v["arrival_error_m"].get<double>(), tol_m) << v.dump();
}

void lockstep_matches_inprocess(const std::string& name, std::vector<std::string> vendor_args, int domain) {
  vendor_args.insert(vendor_args.end(), {"--domain", std::to_string(domain)});
  const RunResult r = kairos_run(name, vendor_args);
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  expect_catch(r, 0.005);
  EXPECT_EQ(r.metrics["mode"], "lockstep");
  for (const auto& v : r.metrics["vehicles"]) EXPECT_EQ(v["missing_commands"].get<int>(), 0);
  const std::string csv = read_file(r.dir + "/trajectory.csv");
  ASSERT_GT(csv.size(), 1000000u);
  EXPECT_TRUE(csv == inprocess_catch_csv()) << "lockstep trajectory differs from the in-process run";
  EXPECT_EQ(processes_on_domain(domain), 0);
}
}  // namespace

TEST(Launcher, LockstepCatchOverCycloneArrivesWithin5mmAndEqualsTheInProcessRunByteForByte) {
  lockstep_matches_inprocess("ls-cyclone", {"--dds", "cyclone"}, kDomainBase + 0);
}

TEST(Launcher, MixedVendorsSimOnFastDdsAgentsOnCycloneEqualTheInProcessRun) {
  lockstep_matches_inprocess("ls-mixed", {"--dds-sim", "fastdds", "--dds-planner", "fastdds", "--dds-agents", "cyclone"},
                             kDomainBase + 2);
}

TEST(Launcher, EightAgentsInLockstepArriveWithin5mmKeepTheSafetyDistanceAndMissNoCommand) {
  const RunResult r = kairos_run("ls-8", {"--agents", "8", "--domain", std::to_string(kDomainBase + 3)});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  ASSERT_EQ(r.metrics["vehicles"].size(), 8u);
  for (const auto& v : r.metrics["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["missing_commands"].get<int>(), 0) << v.dump();
  }
  EXPECT_GE(r.metrics["min_separation_m"].get<double>(), r.metrics["safety_distance_m"].get<double>());
}

// Depends on the scheduler keeping the 1 kHz pace (label retry,
// tests/system/CMakeLists.txt).
TEST(LauncherRealtime, CatchOnEachVendorArrivesWithin1cmAndReportsCommandAges) {
  int domain = kDomainBase + 4;
  for (const char* v : {"cyclone", "fastdds"}) {
    const RunResult r = kairos_run(std::string("rt-") + v, {"--mode", "realtime", "--dds", v, "--domain", std::to_string(domain++)});
    ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
    expect_catch(r, 0.01);
    EXPECT_EQ(r.metrics["mode"], "realtime");
    EXPECT_TRUE(r.metrics.contains("command_age_p99_steps"));
    for (const auto& veh : r.metrics["vehicles"]) {
      EXPECT_TRUE(veh.contains("late_commands")) << veh.dump();
      EXPECT_TRUE(veh.contains("command_age_p99_steps")) << veh.dump();
    }
  }
}

TEST(Launcher, AnAgentStartedOneSecondLateStillGetsThePlanAndArrivesOnTime) {
  const int domain = kDomainBase + 6;
  const std::string dir = fresh_dir("late");
  pid_t first = fork();
  if (first == 0) {
    execl(kBin.c_str(), kBin.c_str(), "run", kCatch.c_str(), "--only", "sim,planner,agents=0", "--domain",
          std::to_string(domain).c_str(), "--out", dir.c_str(), "--no-plot", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto late = run_process({kBin, "run", kCatch, "--only", "agents=1", "--domain", std::to_string(domain), "--out",
                                 dir + "/late-agent", "--no-plot"},
                                std::chrono::seconds(180));
  int status = 0;
  for (int i = 0; i < 1800 && waitpid(first, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (waitpid(first, &status, WNOHANG) == 0) {
    kill(first, SIGKILL);
    waitpid(first, &status, 0);
  }
  EXPECT_EQ(late.exit_code, 0) << late.output;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto m = read_json(dir + "/metrics.json");
  ASSERT_TRUE(m.is_object());
  for (const auto& v : m["vehicles"]) EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
  EXPECT_EQ(processes_on_domain(domain), 0);
}

TEST(Launcher, SigkillOfOneAgentAtTwoSecondsLosesOnlyThatVehicleAndLeavesNoOrphans) {
  const int domain = kDomainBase + 7;
  const RunResult r = kairos_run("kill", {"--fault", "1:kill-at-step:2000", "--domain", std::to_string(domain)});
  EXPECT_EQ(r.proc.exit_code, 1) << r.proc.output;
  ASSERT_TRUE(r.metrics.is_object()) << r.proc.output;
  const auto& v0 = r.metrics["vehicles"][0];
  const auto& v1 = r.metrics["vehicles"][1];
  EXPECT_FALSE(v0["lost"].get<bool>());
  EXPECT_LE(v0["arrival_error_m"].get<double>(), 0.005) << v0.dump();
  EXPECT_TRUE(v1["lost"].get<bool>()) << v1.dump();
  EXPECT_NEAR(v1["lost_at_s"].get<double>(), 2.0, 1.1) << v1.dump();
  EXPECT_FALSE(v1["lost_reason"].get<std::string>().empty());
  EXPECT_NE(r.metrics["failure"].get<std::string>().find("vehicle 1"), std::string::npos);
  EXPECT_EQ(processes_on_domain(domain), 0);
}

// The Status writer's liveliness is manual (the agent asserts it every
// 100 ms): a SIGKILLed agent must be named dead by liveliness, not merely
// timed out, whichever vendor each side runs.
void sigkilled_agent_is_named_dead(const std::string& name, const std::string& sim_vendor,
                                   const std::string& agent_vendor, int domain) {
  const RunResult r = kairos_run(name, {"--fault", "1:kill-at-step:2000", "--dds-sim", sim_vendor, "--dds-planner",
                                           sim_vendor, "--dds-agents", agent_vendor, "--domain", std::to_string(domain)});
  EXPECT_EQ(r.proc.exit_code, 1) << r.proc.output;
  ASSERT_TRUE(r.metrics.is_object()) << r.proc.output;
  const auto& v1 = r.metrics["vehicles"][1];
  EXPECT_TRUE(v1["lost"].get<bool>()) << v1.dump();
  EXPECT_EQ(v1["lost_reason"], "agent process died (liveliness lost)") << v1.dump();
  EXPECT_NEAR(v1["lost_at_s"].get<double>(), 2.0, 1.1) << v1.dump();
  EXPECT_FALSE(r.metrics["vehicles"][0]["lost"].get<bool>());
  EXPECT_EQ(processes_on_domain(domain), 0);
}

TEST(Launcher, SigkilledCycloneAgentIsNamedDeadByAFastDdsSim) {
  sigkilled_agent_is_named_dead("kill-fd-cy", "fastdds", "cyclone", kDomainBase + 10);
}

TEST(Launcher, SigkilledFastDdsAgentIsNamedDeadByACycloneSim) {
  sigkilled_agent_is_named_dead("kill-cy-fd", "cyclone", "fastdds", kDomainBase + 11);
}

TEST(Launcher, CtrlCStopsEveryChildWithinTwoSecondsAndKeepsTheData) {
  const int domain = kDomainBase + 9;
  const std::string dir = fresh_dir("ctrlc");
  const std::set<std::string> shm_before = dev_shm();
  const pid_t pid = fork();
  if (pid == 0) {
    execl(kBin.c_str(), kBin.c_str(), "run", kCatch.c_str(), "--mode", "realtime", "--domain",
          std::to_string(domain).c_str(), "--out", dir.c_str(), "--no-plot", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Let it get into the flight (real time: 12 s of sim = 12 s of wall).
  std::this_thread::sleep_for(std::chrono::seconds(6));
  ASSERT_GT(processes_on_domain(domain), 0);
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (waitpid(pid, &status, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  EXPECT_LE(stop_s, 2.0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << status;
  EXPECT_EQ(processes_on_domain(domain), 0);
  EXPECT_TRUE(dev_shm() == shm_before) << "a process left a segment in /dev/shm";
  const auto m = read_json(dir + "/metrics.json");
  EXPECT_TRUE(m.is_object());
  if (m.is_object()) {
    EXPECT_EQ(m["exit_reason"], "interrupted");
  }
  EXPECT_GT(read_file(dir + "/trajectory.csv").size(), 1000u);
}

TEST(Launcher, UnknownVendorIsOneLineListingTheAvailableOnes) {
  const auto r = run_process({kBin, "run", kCatch, "--dds", "opensplice"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("unknown DDS vendor 'opensplice': available: cyclone"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(Launcher, StartTimeoutReachesEveryProcessAndNamesTheFlagThatRaisesIt) {
  // A share of a run whose other processes never come: with
  // --start-timeout-s 2 each process gives up after 2 s, not after its own
  // 60 s. The sim alone (no agent), then the planner and an agent (no sim).
  const auto share = [](const std::string& name, const std::string& only, int domain) {
    const std::string dir = fresh_dir(name);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_process({kBin, "run", kCatch, "--only", only, "--domain", std::to_string(domain),
                                "--start-timeout-s", "2", "--out", dir, "--no-plot"},
                               std::chrono::seconds(120));
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_LT(took_s, 30.0) << r.output;
    return dir;
  };
  const std::string sim = read_file(share("start-timeout-sim", "sim", kDomainBase + 8) + "/logs/sim.log");
  EXPECT_NE(sim.find("start timeout after 2 s"), std::string::npos) << sim;
  EXPECT_NE(sim.find("--start-timeout-s raises the bound"), std::string::npos) << sim;
  const std::string dir = share("start-timeout-agent", "planner,agents=0", kDomainBase + 8);
  const std::string planner = read_file(dir + "/logs/planner.log");
  EXPECT_NE(planner.find("no initial swarm state from kairos-sim within 2 s"), std::string::npos) << planner;
  const std::string agent = read_file(dir + "/logs/agent-0.log");
  EXPECT_NE(agent.find("no plan within 2 s"), std::string::npos) << agent;
}
