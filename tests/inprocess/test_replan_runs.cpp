// The running catch (issue #16) flown in process through `kairos run
// --inprocess`: a drifting balloon re-planned at 5 Hz (N = 2 and 8) and a
// four-vehicle catch losing vehicle 3 at t = 2 s; judged on metrics.json.
#include <gtest/gtest.h>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
RunResult run(const std::string& name, const std::string& scenario, std::vector<std::string> extra = {}) {
  RunResult r;
  r.dir = fresh_dir(name);
  std::vector<std::string> argv{kBin, "run", kScenarios + "/" + scenario, "--inprocess", "--no-plot", "--out", r.dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.proc = run_process(argv, std::chrono::seconds(240));
  r.metrics = read_json(r.dir + "/metrics.json");
  return r;
}

// Every vehicle within 5 mm of the balloon's TRUE contact point at t_b (the
// plan's contact point moved by the estimator's error), the separation kept,
// and the plan really revised (the drift is 1 m over the 5 s).
void expect_drift_caught(const RunResult& r, std::size_t n) {
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  const auto& m = r.metrics;
  EXPECT_TRUE(m["success"].get<bool>()) << m["failure"];
  ASSERT_EQ(m["vehicles"].size(), n);
  EXPECT_GE(m["plan_revisions"].get<int>(), 20);  // 5 Hz from 0.2 s to 4.6 s, plus the first
  EXPECT_LE(m["target_estimate_error_m"].get<double>(), 0.005);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_true_m"].get<double>(), 0.005) << v.dump();
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["plan_revisions"], m["plan_revisions"]) << v.dump();
    EXPECT_FALSE(v["diverged"].get<bool>());
  }
  EXPECT_GE(m["min_separation_m"].get<double>(), m["safety_distance_m"].get<double>());
}
}  // namespace

TEST(InProcessReplan, DriftingBalloonIsCaughtByTwoWithin5mmOfItsTruePosition) {
  expect_drift_caught(run("drift2", "catch-drift.yaml"), 2);
}

TEST(InProcessReplan, DriftingBalloonIsCaughtByEightWithin5mmOfItsTruePosition) {
  expect_drift_caught(run("drift8", "catch-drift.yaml", {"--agents", "8"}), 8);
}

TEST(InProcessReplan, LossOfVehicle3ReSpacesTheThreeSurvivors) {
  const RunResult r = run("loss", "catch-loss.yaml");
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  const auto& m = r.metrics;
  EXPECT_TRUE(m["success"].get<bool>()) << m["failure"];
  ASSERT_EQ(m["vehicles"].size(), 4u);
  EXPECT_EQ(m["plan_revisions"], 2);  // the first plan and the loss's
  for (const auto& v : m["vehicles"]) {
    if (v["id"] == 3) {
      EXPECT_TRUE(v["removed"].get<bool>());
      continue;
    }
    EXPECT_FALSE(v["removed"].get<bool>());
    EXPECT_EQ(v["plan_revisions"], 2) << v.dump();
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
  }
  EXPECT_GE(m["min_separation_m"].get<double>(), m["safety_distance_m"].get<double>());
  // Three contact points 120 degrees apart on the ring: revision 2 in revisions.csv.
  const std::string rev = read_file(r.dir + "/revisions.csv");
  std::size_t rows2 = 0;
  for (std::size_t p = rev.find("\n2000,2,2,"); p != std::string::npos; p = rev.find("\n2000,2,2,", p + 1)) ++rows2;
  EXPECT_EQ(rows2, 3u);
}

TEST(InProcessReplan, ReplanningRunsAreByteDeterministic) {
  const RunResult a = run("drift-det-a", "catch-drift.yaml");
  const RunResult b = run("drift-det-b", "catch-drift.yaml");
  ASSERT_EQ(a.proc.exit_code, 0) << a.proc.output;
  const std::string ta = read_file(a.dir + "/trajectory.csv");
  EXPECT_GT(ta.size(), 1000000u);
  EXPECT_TRUE(ta == read_file(b.dir + "/trajectory.csv"));
  EXPECT_TRUE(read_file(a.dir + "/revisions.csv") == read_file(b.dir + "/revisions.csv"));
  EXPECT_TRUE(read_file(a.dir + "/target.csv") == read_file(b.dir + "/target.csv"));
}
