// `kairos sweep` through the real command line: small sweeps end to end
// (sweep.json and sweep.png written and readable, the same bytes for any
// --jobs), its exit codes, and its case runner flying exactly what
// `kairos run --inprocess` flies.
#include <gtest/gtest.h>

#include <fstream>

#include "kairos/sweep/sweep.hpp"
#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
ProcessResult sweep(const std::vector<std::string>& args) {
  std::vector<std::string> argv{kBin, "sweep"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, std::chrono::seconds(240));
}
}  // namespace

TEST(Sweep, SixCatchCasesWriteSweepJsonAndPngAndTheJsonIsTheSameForOneAndTwoJobs) {
  const std::string d1 = fresh_dir("sweep-j1"), d2 = fresh_dir("sweep-j2");
  const auto r1 = sweep({kCatch, "--cases", "6", "--seed", "4", "--jobs", "1", "--out", d1});
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  const auto r2 = sweep({kCatch, "--cases", "6", "--seed", "4", "--jobs", "2", "--out", d2, "--no-plot"});
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const std::string text = read_file(d1 + "/sweep.json");
  EXPECT_EQ(text, read_file(d2 + "/sweep.json"));
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["scenario"], "catch");
  EXPECT_EQ(j["controller"], "smc_tbg");
  EXPECT_EQ(j["options"]["seed"], 4);
  ASSERT_EQ(j["cases"].size(), 6u);
  EXPECT_EQ(j["cases"][0]["kind"], "corner: mass low x inertia high");
  EXPECT_EQ(j["cases"][0]["mass_scale"], 0.7);
  for (const auto& c : j["cases"]) {
    EXPECT_FALSE(c["diverged"].get<bool>()) << c.dump();
    EXPECT_TRUE(c["criteria_met"].get<bool>()) << c.dump();
    EXPECT_LE(c["e_tb_m"].get<double>(), 0.005) << c.dump();  // catch.yaml's success.arrival_error_max_m
    EXPECT_GT(c["peak_thrust_n"].get<double>(), 0.0);
  }
  EXPECT_EQ(j["summary"]["cases"], 6);
  EXPECT_EQ(j["summary"]["diverged"], 0);
  EXPECT_TRUE(j["summary"]["passed"].get<bool>());
  EXPECT_NE(r1.output.find("0 diverged"), std::string::npos) << r1.output;
  const std::string png = read_file(d1 + "/sweep.png");
  ASSERT_GT(png.size(), 1000u) << r1.output;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_FALSE(std::ifstream(d2 + "/sweep.png").good());  // --no-plot
}

// A case that fails the scenario's criteria (here: a 1 micrometre arrival
// bound no flight meets) makes the sweep exit 1 and names the case.
TEST(Sweep, ACaseFailingTheScenarioCriteriaExits1) {
  const std::string dir = fresh_dir("sweep-strict");
  std::string yaml = read_file(kCatch);
  const std::string key = "arrival_error_max_m: 0.005";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "arrival_error_max_m: 1.0e-6");
  const std::string path = dir + "/strict.yaml";
  std::ofstream(path) << yaml;
  const auto r = sweep({path, "--cases", "4", "--out", dir, "--no-plot"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json j = read_json(dir + "/sweep.json");
  EXPECT_EQ(j["summary"]["criteria_failed"], 4);
  EXPECT_EQ(j["summary"]["diverged"], 0);
  EXPECT_NE(r.output.find("case 0 (corner: mass low x inertia high)"), std::string::npos) << r.output;
}

TEST(Sweep, BadUsageExits3WithOneLineNamingTheFix) {
  const std::string dir = fresh_dir("sweep-usage");
  struct Bad {
    std::vector<std::string> args;
    std::string says;
  };
  const Bad bad[] = {{{kCatch, "--controller", "pid", "--out", dir}, "use smc_tbg or lee"},
                     {{kCatch, "--cases", "3", "--out", dir}, "--cases"},
                     {{kCatch, "--mass-spread", "1.5", "--out", dir}, "--mass-spread"},
                     {{dir + "/missing.yaml", "--out", dir}, "missing.yaml"}};
  for (const Bad& b : bad) {
    const auto r = sweep(b.args);
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find(b.says), std::string::npos) << r.output;
  }
}

// The sweep's case runner is the in-process runner's flight: the scenario's
// first vehicle on the nominal plant with the scenario's seed gives exactly
// the e(t_b) and RMS of `kairos run --inprocess --agents 1`.
TEST(Sweep, TheCaseRunnerFliesWhatKairosRunInprocessFlies) {
  const std::string dir = fresh_dir("sweep-vs-run");
  const auto r = run_process({kBin, "run", kCatch, "--inprocess", "--agents", "1", "--no-plot", "--out", dir},
                             std::chrono::seconds(240));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = read_json(dir + "/metrics.json");
  const kairos::scenario::Scenario s = kairos::scenario::load(kCatch);
  kairos::sweep::Case c;
  c.ic = s.vehicles.front();
  c.noise_seed = s.seed;
  const kairos::sweep::CaseResult cr = kairos::sweep::run_case(s, c, kairos::sweep::Options{});
  EXPECT_EQ(cr.e_tb_m, m["vehicles"][0]["arrival_error_m"].get<double>());
  EXPECT_EQ(cr.rms_after_tb_m, m["vehicles"][0]["rms_error_after_tb_m"].get<double>());
  EXPECT_EQ(cr.peak_thrust_n, m["vehicles"][0]["thrust_max_n"].get<double>());
}

// --delay-steps on `kairos run --inprocess`: 0 is the run without the flag,
// byte for byte; a delay changes the flight.
TEST(Sweep, RunDelayStepsZeroIsTodaysRunAndADelayChangesIt) {
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    const std::string dir = fresh_dir(name);
    std::vector<std::string> argv{kBin, "run", kCatch, "--inprocess", "--no-plot", "--out", dir};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_process(argv, std::chrono::seconds(240));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_file(dir + "/trajectory.csv");
  };
  const std::string plain = run("delay-none", {});
  EXPECT_EQ(plain, run("delay-0", {"--delay-steps", "0"}));
  EXPECT_NE(plain, run("delay-2", {"--delay-steps", "2"}));
}
