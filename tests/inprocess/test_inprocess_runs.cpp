// The scenarios of the paper, flown in process through `kairos run --inprocess`,
// checked on the metrics.json and files the run writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
RunResult run(const std::string& name, const std::string& scenario, std::vector<std::string> extra = {}, bool plot = false) {
  RunResult r;
  r.dir = fresh_dir(name);
  std::vector<std::string> argv{kBin, "run", scenario, "--inprocess", "--out", r.dir};
  if (!plot) argv.push_back("--no-plot");
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.proc = run_process(argv, std::chrono::seconds(240));
  r.metrics = read_json(r.dir + "/metrics.json");
  return r;
}
}  // namespace

TEST(InProcess, CatchBringsBothVehiclesWithin5mmOfTheirContactPointsAtTb) {
  const RunResult r = run("catch", kCatch, {}, /*plot=*/true);
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  const auto& m = r.metrics;
  EXPECT_EQ(m["agents"], 2);
  EXPECT_EQ(m["mode"], "inprocess");
  EXPECT_TRUE(m["success"].get<bool>());
  ASSERT_EQ(m["vehicles"].size(), 2u);
  for (const auto& v : m["vehicles"]) {
    EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
    EXPECT_LE(v["arrival_ratio"].get<double>(), 2e-3) << v.dump();
    EXPECT_LE(v["rms_error_after_tb_m"].get<double>(), 0.005) << v.dump();
    EXPECT_GT(v["initial_error_m"].get<double>(), 1.0);  // they really came from afar
    EXPECT_FALSE(v["diverged"].get<bool>());
  }
  EXPECT_GE(m["min_separation_m"].get<double>(), m["safety_distance_m"].get<double>());
  // The plot exists and is a PNG.
  const std::string png = read_file(r.dir + "/plot.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(InProcess, EightVehicleCatchKeepsTheSafetyDistanceAndArrivesWithin5mm) {
  const RunResult r = run("catch8", kCatch, {"--agents", "8"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  ASSERT_EQ(r.metrics["vehicles"].size(), 8u);
  for (const auto& v : r.metrics["vehicles"]) EXPECT_LE(v["arrival_error_m"].get<double>(), 0.005) << v.dump();
  EXPECT_GE(r.metrics["min_separation_m"].get<double>(), 0.3);
  EXPECT_GE(r.metrics["planned_min_separation_m"].get<double>(), 0.3);
}

TEST(InProcess, HelixIsTrackedWithin5mmRmsAfterItsTbgWindow) {
  const RunResult r = run("helix", kScenarios + "/helix.yaml");
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  EXPECT_LE(r.metrics["vehicles"][0]["rms_error_after_tb_m"].get<double>(), 0.005);
}

TEST(InProcess, LoopsInBothVerticalPlanesFlipFourTimesWithin1cmRms) {
  for (const char* plane : {"yz", "xz"}) {
    const RunResult r = run(std::string("loops-") + plane, kScenarios + "/loops-" + plane + ".yaml");
    ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
    const auto& v = r.metrics["vehicles"][0];
    EXPECT_EQ(v["full_flips"].get<int>(), 4) << plane;
    EXPECT_FALSE(v["diverged"].get<bool>()) << plane;
    EXPECT_LE(v["rms_error_after_tb_m"].get<double>(), 0.01) << plane;
    EXPECT_GE(v["max_tilt_deg"].get<double>(), 179.0) << plane << ": the thrust axis must pass through inverted";
  }
}

TEST(InProcess, SameSeedWritesTheSameBytesAndAnotherSeedDoesNot) {
  const RunResult a = run("det-a", kCatch, {"--seed", "7"});
  const RunResult b = run("det-b", kCatch, {"--seed", "7"});
  const RunResult c = run("det-c", kCatch, {"--seed", "8"});
  ASSERT_EQ(a.proc.exit_code, 0) << a.proc.output;
  const std::string ta = read_file(a.dir + "/trajectory.csv");
  EXPECT_GT(ta.size(), 1000000u);
  EXPECT_TRUE(ta == read_file(b.dir + "/trajectory.csv"));
  EXPECT_FALSE(ta == read_file(c.dir + "/trajectory.csv"));
  EXPECT_EQ(a.metrics["seed"], 7);
}

TEST(InProcess, BadInputIsOneLineWithExitCode3) {
  const std::string dir = fresh_dir("bad");
  {
    std::ofstream f(dir + "/bad.yaml");
    f << "sim:\n  dt_ss: 0.001\n";
  }
  auto r = run_process({kBin, "run", dir + "/bad.yaml", "--inprocess", "--out", dir + "/run"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("sim.dt_ss: unknown key; did you mean 'dt_s'?"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  r = run_process({kBin, "run", dir + "/missing.yaml", "--inprocess"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("cannot read the scenario file"), std::string::npos) << r.output;

  r = run_process({kBin, "run", kCatch, "--inprocess", "--seed", "x1"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3);
  r = run_process({kBin, "run", kCatch, "--inprocess", "--agents", "0"}, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 3);
}

TEST(InProcess, UnmetCriterionExitsWith1AndKeepsTheData) {
  const std::string dir = fresh_dir("strict");
  std::string text = read_file(kCatch);
  const std::string key = "arrival_error_max_m: 0.005";
  text.replace(text.find(key), key.size(), "arrival_error_max_m: 1.0e-9");
  {
    std::ofstream f(dir + "/strict.yaml");
    f << text;
  }
  const auto r = run_process({kBin, "run", dir + "/strict.yaml", "--inprocess", "--no-plot", "--out", dir + "/run"},
                             std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto m = read_json(dir + "/run/metrics.json");
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_NE(m["failure"].get<std::string>().find("arrival error"), std::string::npos);
  EXPECT_GT(read_file(dir + "/run/trajectory.csv").size(), 1000000u);
}

// catch.yaml flown for 3000 s (the circle for 2992 s, logged at 1 Hz): the
// thrust axis cones 3 deg about e_z and never turns over, so no flips (a
// step-by-step sum of b3's rotation vector would count 1 turn here).
TEST(InProcess, ALongCatchAndCircleHasNoFlips) {
  const std::string dir = fresh_dir("long-circle");
  std::string text = read_file(kCatch);
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"duration_s: 12.0", "duration_s: 3000.0"},
                                   {"log_hz: 1000", "log_hz: 1"}}) {
    ASSERT_NE(text.find(key), std::string::npos) << key;
    text.replace(text.find(key), key.size(), value);
  }
  {
    std::ofstream f(dir + "/long.yaml");
    f << text;
  }
  const RunResult r = run("long-circle-run", dir + "/long.yaml");
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  EXPECT_EQ(r.metrics["sim_s"].get<double>(), 3000.0);
  for (const auto& v : r.metrics["vehicles"]) {
    EXPECT_EQ(v["full_flips"].get<int>(), 0) << v.dump();
    EXPECT_LT(v["max_tilt_deg"].get<double>(), 60.0) << v.dump();  // never left the upright cone
    EXPECT_LE(v["max_error_after_tb_m"].get<double>(), 0.005) << v.dump();
  }
}
