// `kairos run --inprocess --controller smc_tbg|lee`: both controllers fly the
// catch to the scenario's success criteria, and the choice is validated.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
// Flies scenarios/catch.yaml with --controller `type`; checks exit 0 and each
// vehicle's e(t_b) and RMS after t_b against the scenario's success section
// (5 mm each: scenarios/catch.yaml).
void expect_catch_succeeds(const std::string& type) {
  const std::string dir = fresh_dir("controller-" + type);
  const auto p = run_process({kBin, "run", kCatch, "--inprocess", "--controller", type, "--out", dir,
                              "--no-plot"},
                             std::chrono::seconds(240));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const auto m = read_json(dir + "/metrics.json");
  EXPECT_TRUE(m["success"].get<bool>());
  ASSERT_EQ(m["vehicles"].size(), 2u);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_LE(v["rms_error_after_tb_m"].get<double>(), 0.005) << v.dump();
    EXPECT_GT(v["initial_error_m"].get<double>(), 1.0);
    EXPECT_FALSE(v["diverged"].get<bool>());
  }
}
}  // namespace

TEST(Controllers, CatchSucceedsWithTheSmc) { expect_catch_succeeds("smc_tbg"); }

TEST(Controllers, CatchSucceedsWithLee) { expect_catch_succeeds("lee"); }

TEST(Controllers, TheTwoControllersFlyDifferently) {
  // --controller really reaches the pilots: the trajectories differ.
  const std::string a = fresh_dir("controller-diff-smc"), b = fresh_dir("controller-diff-lee");
  for (const auto& [dir, type] : {std::pair{a, "smc_tbg"}, std::pair{b, "lee"}}) {
    const auto p = run_process({kBin, "run", kCatch, "--inprocess", "--controller", type, "--out",
                                dir, "--no-plot", "--log-hz", "10"},
                               std::chrono::seconds(240));
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  EXPECT_NE(read_file(a + "/trajectory.csv"), read_file(b + "/trajectory.csv"));
}

TEST(Controllers, AnUnknownControllerIsOneLineWithExitCode3) {
  const std::string dir = fresh_dir("controller-bad");
  auto r = run_process({kBin, "run", kCatch, "--inprocess", "--controller", "pid", "--out", dir},
                       std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("--controller"), std::string::npos) << r.output;

  std::string text = read_file(kCatch);
  const std::string key = "type: smc_tbg";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "type: pid");
  {
    std::ofstream f(dir + "/bad.yaml");
    f << text;
  }
  r = run_process({kBin, "run", dir + "/bad.yaml", "--inprocess", "--out", dir + "/run"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("controller.type: 'pid' is not one of: smc_tbg, lee"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}
