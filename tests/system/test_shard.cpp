// The sharded sim (kairos run --sims M, kairos-sim --shard S/M): M sims in
// lockstep, each integrating the vehicles i = S (mod M), give the same run as
// one sim: trajectory.csv byte for byte, metrics.json equal in every figure
// that is not a wall-clock time. And a bad shard spec is one line, exit 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <thread>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
struct Run {
  ProcessResult proc;
  nlohmann::json metrics;
  std::string dir, csv;
};

Run lockstep(const std::string& name, const std::string& vendor, int sims, int domain) {
  Run r;
  r.dir = fresh_dir(name);
  r.proc = run_process({kBin, "run", kCatch, "--agents", "4", "--sims", std::to_string(sims), "--dds", vendor, "--domain",
                        std::to_string(domain), "--no-plot", "--out", r.dir},
                       std::chrono::seconds(300));
  r.metrics = read_json(r.dir + "/metrics.json");
  r.csv = read_file(r.dir + "/trajectory.csv");
  return r;
}

// metrics.json without what differs between any two runs: wall-clock figures
// and the launcher's process list.
nlohmann::json deterministic(nlohmann::json m) {
  for (const char* k : {"wall_s", "realtime_factor", "time_to_start_s", "command_rtt_p50_us", "command_rtt_p99_us",
                        "command_rtt_max_us", "processes", "domain"})
    m.erase(k);
  return m;
}

// The vehicle ids of a trajectory.csv's rows (the third field).
std::set<int> ids_in(const std::string& csv) {
  std::set<int> ids;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto c2 = line.find(',', line.find(',') + 1);  // step,t_s,id,...
    ids.insert(std::stoi(line.substr(c2 + 1)));
  }
  return ids;
}

// The same run with one sim and with two, on one vendor (domains domain, domain + 1).
void two_sims_equal_one(const std::string& vendor, int domain) {
  const Run ref = lockstep("shard1-" + vendor, vendor, 1, domain);
  ASSERT_EQ(ref.proc.exit_code, 0) << ref.proc.output;
  const Run r = lockstep("shard2-" + vendor, vendor, 2, domain + 1);
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  // Two sims really flew: shard S's own files hold only its vehicles.
  EXPECT_EQ(ids_in(read_file(r.dir + "/shards/0/trajectory.csv")), (std::set<int>{0, 2}));
  EXPECT_EQ(ids_in(read_file(r.dir + "/shards/1/trajectory.csv")), (std::set<int>{1, 3}));
  ASSERT_GT(r.csv.size(), 1000000u);
  EXPECT_TRUE(r.csv == ref.csv) << "the 2-sim trajectory.csv differs from the 1-sim run's";
  ASSERT_TRUE(r.metrics.is_object()) << r.proc.output;
  EXPECT_EQ(deterministic(r.metrics).dump(2), deterministic(ref.metrics).dump(2));
  ASSERT_EQ(r.metrics["vehicles"].size(), 4u);
  for (const auto& v : r.metrics["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["missing_commands"].get<int>(), 0) << v.dump();
  }
  // The swarm's closest pair is two ring neighbours, one in each shard: a
  // merge that measured only pairs within a shard would report more.
  const double merged = r.metrics["min_separation_m"].get<double>();
  for (int s = 0; s < 2; ++s)
    EXPECT_LT(merged, read_json(r.dir + "/shards/" + std::to_string(s) + "/metrics.json")["min_separation_m"].get<double>());
  EXPECT_FALSE(r.metrics.contains("shard"));
}

void expect_usage_error(const std::vector<std::string>& argv, const std::string& says) {
  const auto r = run_process(argv, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}
}  // namespace

TEST(Shard, TwoCycloneSimsInLockstepGiveTheOneSimRunByteForByte) { two_sims_equal_one("cyclone", kDomainBase + 0); }

#if KAIROS_TEST_FASTDDS
TEST(Shard, TwoFastDdsSimsInLockstepGiveTheOneSimRunByteForByte) { two_sims_equal_one("fastdds", kDomainBase + 2); }
#endif

// docs/distributed.md's multi-host procedure on one machine: each "host" runs
// its shard with --only sim=S, the shards' directories are gathered and
// `kairos merge-shards` writes the in-process run's trajectory.csv.
TEST(Shard, TheMultiHostProcedureMergesIntoTheInProcessRun) {
  const std::string a = fresh_dir("shard-host-a"), b = fresh_dir("shard-host-b"), in = fresh_dir("shard-inprocess"),
                    run = fresh_dir("shard-merged");
  const auto ref = run_process({kBin, "run", kCatch, "--agents", "4", "--inprocess", "--no-plot", "--out", in},
                               std::chrono::seconds(120));
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const std::string domain = std::to_string(kDomainBase + 4);
  ProcessResult host_a;
  std::thread t([&] {
    host_a = run_process({kBin, "run", kCatch, "--agents", "4", "--sims", "2", "--only", "sim=0,planner,agents=0-1",
                          "--domain", domain, "--no-plot", "--out", a},
                         std::chrono::seconds(300));
  });
  const auto host_b = run_process({kBin, "run", kCatch, "--agents", "4", "--sims", "2", "--only", "sim=1,agents=2-3",
                                   "--domain", domain, "--no-plot", "--out", b},
                                  std::chrono::seconds(300));
  t.join();
  ASSERT_EQ(host_a.exit_code, 0) << host_a.output;
  ASSERT_EQ(host_b.exit_code, 0) << host_b.output;
  EXPECT_NE(host_a.output.find("kairos merge-shards"), std::string::npos) << host_a.output;
  const std::string gather = "mkdir -p '" + run + "/shards' && cp -r '" + a + "/shards/0' '" + b + "/shards/1' '" + run + "/shards/'";
  ASSERT_EQ(std::system(gather.c_str()), 0);
  const auto merge = run_process({kBin, "merge-shards", run}, std::chrono::seconds(60));
  ASSERT_EQ(merge.exit_code, 0) << merge.output;
  const std::string csv = read_file(run + "/trajectory.csv");
  ASSERT_GT(csv.size(), 1000000u);
  EXPECT_TRUE(csv == read_file(in + "/trajectory.csv")) << "the merged trajectory.csv differs from the in-process run's";
  EXPECT_EQ(read_json(run + "/metrics.json")["min_separation_m"], read_json(in + "/metrics.json")["min_separation_m"]);
  // A shard missing: one line naming it, exit 3.
  ASSERT_EQ(std::system(("rm -rf '" + run + "/shards/1'").c_str()), 0);
  const auto partial = run_process({kBin, "merge-shards", run}, std::chrono::seconds(60));
  EXPECT_EQ(partial.exit_code, 3) << partial.output;
  EXPECT_NE(partial.output.find("no metrics.json of shard 1"), std::string::npos) << partial.output;
  EXPECT_EQ(std::count(partial.output.begin(), partial.output.end(), '\n'), 1) << partial.output;
}

TEST(Shard, ABadShardSpecIsOneLineAndExit3) {
  const std::string out = fresh_dir("shard-bad");
  auto sim = [&](const std::string& spec) {
    return std::vector<std::string>{kSimBin, "--scenario", kCatch, "--agents", "4", "--out", out, "--shard", spec};
  };
  expect_usage_error(sim("2/2"), "--shard 2/2: shard index 2 out of range");
  expect_usage_error(sim("0/0"), "--shard 0/0: the number of sims M must be at least 1");
  expect_usage_error(sim("x"), "--shard 'x' is not S/M");
  expect_usage_error(sim("0/5"), "5 sims for 4 vehicle(s)");
  expect_usage_error({kBin, "run", kCatch, "--agents", "4", "--sims", "5", "--out", out}, "--sims 5 is more sims than");
  expect_usage_error({kBin, "run", kCatch, "--agents", "4", "--sims", "2", "--only", "sim=2", "--domain", "1", "--out", out},
                     "--only: sim=2 out of range");
}
