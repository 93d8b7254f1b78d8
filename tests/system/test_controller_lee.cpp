// `kairos run --controller lee` over DDS in lockstep: the launcher passes
// --controller to every kairos-agent, and the run equals the in-process Lee
// run byte for byte (the wire is unchanged; both call the same Pilot).
#include <gtest/gtest.h>

#include "process.hpp"

using kairos::test::fresh_dir;
using kairos::test::read_file;
using kairos::test::read_json;
using kairos::test::run_process;

namespace {
const std::string kBin = KAIROS_BIN;
const std::string kScenario = std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml";
constexpr int kDomain = KAIROS_TEST_DOMAIN_BASE;  // one id, reserved by tests/system/CMakeLists.txt
}  // namespace

TEST(LauncherLee, LockstepCatchWithLeeSucceedsAndEqualsTheInProcessLeeRunByteForByte) {
  const std::string in = fresh_dir("lee-inprocess"), ls = fresh_dir("lee-lockstep");
  const auto a = run_process({kBin, "run", kScenario, "--inprocess", "--controller", "lee", "--no-plot", "--out", in},
                             std::chrono::seconds(120));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run_process({kBin, "run", kScenario, "--controller", "lee", "--no-plot", "--out", ls, "--domain",
                              std::to_string(kDomain)},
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
