// The running catch (issue #16) over DDS: `kairos run` in lockstep with
// kairos-sim publishing the balloon's fixes on kairos/target, kairos-planner
// re-planning with the same CatchReplanner as the in-process run and the sim
// holding each due step until the revision is in (the states stamped with its
// plan_id, so every agent switches at that step). On each vendor: the
// drifting balloon (N = 2 and N = 8) and the loss of vehicle 3 of 4
// meet the targets, and trajectory.csv equals the in-process run's
// byte for byte.
#include <gtest/gtest.h>

#include <algorithm>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
struct Runs {
  nlohmann::json inprocess, lockstep;
  std::string in_dir, ls_dir;
};

Runs fly(const std::string& name, const std::string& scenario, const std::string& vendor, int domain,
         std::vector<std::string> extra = {}) {
  Runs r;
  r.in_dir = fresh_dir(name + "-inprocess");
  r.ls_dir = fresh_dir(name + "-" + vendor);
  std::vector<std::string> a{kBin, "run", kScenarios + "/" + scenario, "--inprocess", "--no-plot", "--out", r.in_dir};
  a.insert(a.end(), extra.begin(), extra.end());
  const auto pa = run_process(a, std::chrono::seconds(240));
  EXPECT_EQ(pa.exit_code, 0) << pa.output;
  std::vector<std::string> b{kBin, "run", kScenarios + "/" + scenario, "--dds", vendor, "--no-plot", "--out", r.ls_dir,
                             "--domain", std::to_string(domain)};
  b.insert(b.end(), extra.begin(), extra.end());
  const auto pb = run_process(b, std::chrono::seconds(400));
  EXPECT_EQ(pb.exit_code, 0) << pb.output;
  r.inprocess = read_json(r.in_dir + "/metrics.json");
  r.lockstep = read_json(r.ls_dir + "/metrics.json");
  return r;
}

void expect_same_trajectory(const Runs& r) {
  const std::string csv = read_file(r.ls_dir + "/trajectory.csv");
  const std::string ref = read_file(r.in_dir + "/trajectory.csv");
  ASSERT_GT(csv.size(), 1000000u);
  ASSERT_EQ(csv.size(), ref.size()) << "trajectory.csv differs in size from the in-process run";
  for (std::size_t i = 0; i < csv.size(); ++i)
    if (csv[i] != ref[i]) FAIL() << "trajectory.csv differs from the in-process run at byte " << i;
}

// Every vehicle within 5 mm of the balloon's TRUE contact point at t_b, the
// separation kept, every revision flown by every agent.
void expect_drift_caught(const Runs& r, std::size_t n) {
  const auto& m = r.lockstep;
  EXPECT_EQ(m["mode"], "lockstep");
  EXPECT_TRUE(m["success"].get<bool>()) << m["failure"];
  ASSERT_EQ(m["vehicles"].size(), n);
  EXPECT_GE(m["plan_revisions"].get<int>(), 20);  // 5 Hz from 0.2 s to 4.6 s, plus the first
  EXPECT_EQ(m["plan_revisions"], r.inprocess["plan_revisions"]);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_true_m"].get<double>(), 0.005) << v.dump();
    EXPECT_EQ(v["plan_revisions"], m["plan_revisions"]) << v.dump();
    EXPECT_EQ(v["missing_commands"].get<int>(), 0) << v.dump();
    EXPECT_GT(v["replan_latency_max_s"].get<double>(), 0.0) << v.dump();  // measured, from the agents' status
  }
  EXPECT_GE(m["min_separation_m"].get<double>(), m["safety_distance_m"].get<double>());
  expect_same_trajectory(r);
}

void expect_loss_respaced(const Runs& r) {
  const auto& m = r.lockstep;
  EXPECT_TRUE(m["success"].get<bool>()) << m["failure"];
  ASSERT_EQ(m["vehicles"].size(), 4u);
  EXPECT_EQ(m["plan_revisions"], 2);  // the first plan and the loss's
  for (const auto& v : m["vehicles"]) {
    if (v["id"] == 3) {
      EXPECT_TRUE(v["removed"].get<bool>()) << v.dump();
      EXPECT_FALSE(v["lost"].get<bool>()) << v.dump();  // scripted: not a transport loss
      continue;
    }
    EXPECT_EQ(v["plan_revisions"], 2) << v.dump();
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    // The loss (the sim's swarm sample of the fault step) -> this agent flying
    // the re-spaced plan: swarm -> planner -> plan -> sim's gate -> state ->
    // agent, a few ms; the bound, stretched under sanitizers.
    EXPECT_GT(v["replan_latency_max_s"].get<double>(), 0.0) << v.dump();
    EXPECT_LE(v["replan_latency_max_s"].get<double>(), 0.050 * timeout_scale()) << v.dump();
  }
  EXPECT_GE(m["min_separation_m"].get<double>(), m["safety_distance_m"].get<double>());
  expect_same_trajectory(r);
  // The planner's record of the revisions: the three survivors in revision 2.
  const std::string rev = read_file(r.ls_dir + "/revisions.csv");
  std::size_t rows2 = 0;
  for (std::size_t p = rev.find('\n'); p != std::string::npos && p + 1 < rev.size(); p = rev.find('\n', p + 1))
    if (rev.compare(p + 1, 9, "2000,2,2,") == 0) ++rows2;
  EXPECT_EQ(rows2, 3u) << rev;
}
}  // namespace

// Each case on each vendor built: the vendor's three domains are kDomainBase +
// 3 * (its index in vendors()) + 0..2, within the 6 ids tests/system/CMakeLists.txt
// reserves for this binary.
class LockstepReplan : public ::testing::TestWithParam<std::string> {
 protected:
  const std::string& vendor() const { return GetParam(); }
  int domain(int k) const {
    const auto all = vendors();
    return kDomainBase + 3 * static_cast<int>(std::find(all.begin(), all.end(), vendor()) - all.begin()) + k;
  }
};

TEST_P(LockstepReplan, DriftingBalloonTwoVehiclesWithin5mmAndEqualToInProcess) {
  expect_drift_caught(fly("drift2", "catch-drift.yaml", vendor(), domain(0)), 2);
}
TEST_P(LockstepReplan, DriftingBalloonEightVehiclesWithin5mmAndEqualToInProcess) {
  expect_drift_caught(fly("drift8", "catch-drift.yaml", vendor(), domain(1), {"--agents", "8"}), 8);
}
TEST_P(LockstepReplan, LossOfVehicle3ReSpacesTheSurvivorsAndEqualsInProcess) {
  expect_loss_respaced(fly("loss", "catch-loss.yaml", vendor(), domain(2)));
}

// Test names: LockstepReplan.<case>/<vendor> (no instantiation prefix).
INSTANTIATE_TEST_SUITE_P(, LockstepReplan, ::testing::ValuesIn(vendors()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });
