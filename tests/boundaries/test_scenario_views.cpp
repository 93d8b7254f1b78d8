// The per-process views of a scenario file (scenario/include/kairos/scenario/core.hpp):
// each view reads the core sections and its own, accepts the other views'
// sections unread, and agrees with the whole-file parse on what it reads.
#include <gtest/gtest.h>

#include <string>

#include "kairos/scenario/agent.hpp"
#include "kairos/scenario/scenario.hpp"
#include "kairos/scenario/sim.hpp"

namespace sc = kairos::scenario;

namespace {
template <class F> std::string error_of(F&& parse) {
  try {
    parse();
  } catch (const sc::ScenarioError& e) {
    return e.what();
  }
  return "";
}
const std::string kBadController = "controller:\n  position:\n    kd: [1, -1, 1]\n";
const std::string kBadAirframe = "airframe:\n  mass_kg: -1\n";
}  // namespace

TEST(ScenarioViews, TheSimDoesNotReadTheControllerSection) {
  EXPECT_EQ(error_of([] { sc::parse_sim(kBadController, "f.yaml"); }), "");
  EXPECT_EQ(error_of([] { sc::parse_core(kBadController, "f.yaml"); }), "");
  EXPECT_NE(error_of([] { sc::parse_agent(kBadController, "f.yaml"); }).find("controller.position.kd"), std::string::npos);
  EXPECT_NE(error_of([] { sc::parse(kBadController, "f.yaml"); }).find("controller.position.kd"), std::string::npos);
}

TEST(ScenarioViews, TheAgentDoesNotReadThePlantSections) {
  EXPECT_EQ(error_of([] { sc::parse_agent(kBadAirframe, "f.yaml"); }), "");
  EXPECT_EQ(error_of([] { sc::parse_core(kBadAirframe, "f.yaml"); }), "");
  EXPECT_NE(error_of([] { sc::parse_sim(kBadAirframe, "f.yaml"); }).find("airframe.mass_kg"), std::string::npos);
  EXPECT_NE(error_of([] { sc::parse(kBadAirframe, "f.yaml"); }).find("airframe.mass_kg"), std::string::npos);
}

TEST(ScenarioViews, EveryViewRejectsAnUnknownSectionAndABadCoreSection) {
  for (const std::string yaml : {"controler:\n  preset: catch\n", "sim:\n  dt_s: 5\n", "success:\n  min_flips: 1\n"}) {
    EXPECT_NE(error_of([&] { sc::parse_core(yaml, "f.yaml"); }), "") << yaml;
    EXPECT_NE(error_of([&] { sc::parse_sim(yaml, "f.yaml"); }), "") << yaml;
    EXPECT_NE(error_of([&] { sc::parse_agent(yaml, "f.yaml"); }), "") << yaml;
    EXPECT_NE(error_of([&] { sc::parse(yaml, "f.yaml"); }), "") << yaml;
  }
  EXPECT_NE(error_of([] { sc::parse_agent("controler: {}\n", "f.yaml"); }).find("did you mean 'controller'"),
            std::string::npos);
}

TEST(ScenarioViews, EachViewReadsWhatTheWholeFileSays) {
  for (const char* name : {"catch", "helix", "loops-yz", "loops-xz"}) {
    const std::string path = std::string(KAIROS_SCENARIO_DIR) + "/" + name + ".yaml";
    const sc::Scenario all = sc::load(path);
    const sc::SimScenario sim = sc::load_sim(path);
    const sc::AgentScenario agent = sc::load_agent(path);
    const sc::Core core = sc::load_core(path);
    for (const sc::Core* v : {static_cast<const sc::Core*>(&sim), static_cast<const sc::Core*>(&agent), &core}) {
      EXPECT_EQ(v->name, all.name);
      EXPECT_EQ(v->dt_s, all.dt_s);
      EXPECT_EQ(sc::last_step(*v), sc::last_step(all));
      EXPECT_EQ(v->seed, all.seed);
      EXPECT_EQ(v->t_b_s(), all.t_b_s());
      EXPECT_EQ(v->success.rms_after_tb_max_m, all.success.rms_after_tb_max_m);
      const auto a = sc::initial_states(*v, 5, 9), b = sc::initial_states(all, 5, 9);
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].p_w, b[i].p_w);
    }
    EXPECT_EQ(sim.airframe.inertia_kgm2, all.airframe.inertia_kgm2);
    EXPECT_EQ(sim.noise.position_m, all.noise.position_m);
    EXPECT_EQ(sim.disturbance.force_w_n, all.disturbance.force_w_n);
    EXPECT_EQ(agent.controller.smc.position.kd, all.controller.smc.position.kd);
    EXPECT_EQ(agent.controller.smc.attitude.tbg_s, all.controller.smc.attitude.tbg_s);
    EXPECT_EQ(agent.controller.smc.desired.thrust_full_n, all.controller.smc.desired.thrust_full_n);
    EXPECT_EQ(agent.controller.type, all.controller.type);
    EXPECT_EQ(agent.controller.lee.mass_kg, all.controller.lee.mass_kg);
  }
}
