// `kairos run --controller lee` over DDS in lockstep: the launcher passes
// --controller to every kairos-agent, and the run equals the in-process Lee
// run byte for byte (the wire is unchanged; both call the same Pilot).
#include <gtest/gtest.h>

#include "kairos_run.hpp"

using namespace kairos::test;

TEST(LauncherLee, LockstepCatchWithLeeSucceedsAndEqualsTheInProcessLeeRunByteForByte) {
  const std::string in = fresh_dir("lee-inprocess"), ls = fresh_dir("lee-lockstep");
  const auto a = run_process({kBin, "run", kCatch, "--inprocess", "--controller", "lee", "--no-plot", "--out", in},
                             std::chrono::seconds(120));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run_process({kBin, "run", kCatch, "--controller", "lee", "--no-plot", "--out", ls, "--domain",
                              std::to_string(kDomainBase)},
                             std::chrono::seconds(240));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto m = read_json(ls + "/metrics.json");
  EXPECT_EQ(m["mode"], "lockstep");
  ASSERT_EQ(m["vehicles"].size(), 2u);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["missing_commands"].get<int>(), 0) << v.dump();
  }
  const std::string csv = read_file(ls + "/trajectory.csv");
  ASSERT_GT(csv.size(), 1000000u);
  EXPECT_TRUE(csv == read_file(in + "/trajectory.csv")) << "lockstep Lee trajectory differs from the in-process Lee run";
}
