#include <gtest/gtest.h>

#include <string>

#include "kairos/scenario/scenario.hpp"

using kairos::scenario::parse;
using kairos::scenario::ScenarioError;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse(yaml, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, EveryShippedScenarioLoads) {
  for (const char* name : {"catch", "helix", "loops-yz", "loops-xz"}) {
    const auto s = kairos::scenario::load(std::string(KAIROS_SCENARIO_DIR) + "/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
  }
}

TEST(Scenario, CatchFileSaysWhatThePaperSays) {
  const auto s = kairos::scenario::load(std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml");
  EXPECT_EQ(s.default_agents, 2u);
  EXPECT_EQ(s.catch_mission.target_w, Eigen::Vector3d(1, 1, 1));
  EXPECT_DOUBLE_EQ(s.catch_mission.t_b_s, 5.0);
  EXPECT_DOUBLE_EQ(s.disturbance.start_s, 5.0);
  EXPECT_GT(s.noise.position_m, 0.0);
  EXPECT_DOUBLE_EQ(s.airframe.mass_kg, 0.5);
  EXPECT_NE(s.airframe.inertia_kgm2(0, 1), 0.0);  // non-diagonal J
}

TEST(Scenario, UnknownKeyIsNamedWithTheClosestValidOne) {
  const std::string e = error_of("sim:\n  dtt_s: 0.001\n");
  EXPECT_NE(e.find("bad.yaml: sim.dtt_s: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'dt_s'"), std::string::npos) << e;
}

TEST(Scenario, WrongTypeIsNamedWithWhatWasExpected) {
  const std::string e = error_of("sim:\n  duration_s: ten\n");
  EXPECT_NE(e.find("sim.duration_s: expected a number, got 'ten'"), std::string::npos) << e;
}

TEST(Scenario, OutOfRangeAndInconsistentValuesAreRejected) {
  EXPECT_NE(error_of("sim:\n  dt_s: 5\n").find("sim.dt_s: value 5 out of range"), std::string::npos);
  EXPECT_NE(error_of("mission:\n  t0_s: 6\n  t_b_s: 5\n").find("mission.t_b_s: must be after t0_s"), std::string::npos);
  EXPECT_NE(error_of("airframe:\n  inertia_kgm2: [[1,0,0],[0,-1,0],[0,0,1]]\n").find("positive definite"),
            std::string::npos);
  EXPECT_NE(error_of("mission:\n  type: rodeo\n").find("'rodeo' is not one of: catch, track"), std::string::npos);
  EXPECT_NE(error_of("vehicles:\n  - position_w_m: [1, 2]\n").find("vehicles[0].position_w_m: expected [x, y, z]"),
            std::string::npos);
  EXPECT_NE(error_of("controller:\n  position:\n    kd: [1, -1, 1]\n").find("controller.position.kd"), std::string::npos);
}

TEST(Scenario, BrokenYamlNamesTheLine) {
  const std::string e = error_of("sim:\n  dt_s: [0.001\n");
  EXPECT_NE(e.find("bad.yaml: not valid YAML (line"), std::string::npos) << e;
}

TEST(Scenario, SpawnedStartsAreSeededAndApart) {
  const auto s = kairos::scenario::load(std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml");
  const auto a = kairos::scenario::initial_states(s, 8, 42), b = kairos::scenario::initial_states(s, 8, 42),
             c = kairos::scenario::initial_states(s, 8, 43);
  double min_d = 1e9;
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(a[i].p_w, b[i].p_w);
    for (std::size_t j = i + 1; j < 8; ++j) min_d = std::min(min_d, (a[i].p_w - a[j].p_w).norm());
  }
  EXPECT_NE(a[0].p_w, c[0].p_w);
  EXPECT_GE(min_d, s.catch_mission.spacing_margin * s.catch_mission.safety_distance_m);
  // The listed initial conditions are used when they suffice.
  EXPECT_EQ(kairos::scenario::initial_states(s, 2, 42)[0].p_w, s.vehicles[0].position_w_m);
}
