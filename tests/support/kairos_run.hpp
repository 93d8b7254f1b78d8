// What kairos_process_test() (tests/CMakeLists.txt) compiles into a test
// binary, named once for every test that includes this header: the paths of
// the kairos executables it runs, the scenario directory, the first of its
// reserved DDS domain ids and the DDS vendors built; the result of one
// `kairos run`; and the in-process catch.yaml trajectory that DDS runs are
// held to. A test file says `using namespace kairos::test;` to use these and
// the helpers of process.hpp.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.hpp"

namespace kairos::test {

#ifdef KAIROS_BIN
inline const std::string kBin = KAIROS_BIN;
#endif
#ifdef KAIROS_SIM_BIN
inline const std::string kSimBin = KAIROS_SIM_BIN;
#endif
#ifdef KAIROS_PROBE_BIN
inline const std::string kProbe = KAIROS_PROBE_BIN;
#endif
inline const std::string kScenarios = KAIROS_SCENARIO_DIR;
inline const std::string kCatch = kScenarios + "/catch.yaml";
#ifdef KAIROS_TEST_DOMAIN_BASE
/// The first of the DOMAINS ids kairos_reserve_domains gave this binary; a
/// test uses kDomainBase + k for k below that count.
inline constexpr int kDomainBase = KAIROS_TEST_DOMAIN_BASE;
#endif

/// The DDS vendors this build has, in a fixed order (cyclone, fastdds).
inline std::vector<std::string> vendors() {
  std::vector<std::string> v;
#ifdef KAIROS_TEST_CYCLONE
  v.push_back("cyclone");
#endif
#ifdef KAIROS_TEST_FASTDDS
  v.push_back("fastdds");
#endif
  return v;
}

/// One `kairos run`: its process result, the metrics.json it wrote (null if
/// none) and its --out directory.
struct RunResult {
  ProcessResult proc;
  nlohmann::json metrics;
  std::string dir;
};

#ifdef KAIROS_BIN
/// trajectory.csv of `kairos run catch.yaml --inprocess` (the reference a DDS
/// run of catch.yaml must equal byte for byte), flown once per test process;
/// a failed run is a test failure.
inline const std::string& inprocess_catch_csv() {
  static const std::string csv = [] {
    const std::string dir = fresh_dir("inprocess-reference");
    const ProcessResult p =
        run_process({kBin, "run", kCatch, "--inprocess", "--no-plot", "--out", dir}, std::chrono::seconds(120));
    EXPECT_EQ(p.exit_code, 0) << p.output;
    return read_file(dir + "/trajectory.csv");
  }();
  return csv;
}
#endif

}  // namespace kairos::test
