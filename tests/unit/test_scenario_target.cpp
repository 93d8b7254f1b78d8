// The scenario sections of a running catch (issue #16): target, mission.replan
// and faults; parsed, range-checked, and mapped into the sim's world.
#include <gtest/gtest.h>

#include <cmath>

#include "kairos/scenario/scenario.hpp"

using namespace kairos::scenario;

namespace {
const std::string kScenarios = KAIROS_SCENARIO_DIR;
const std::string kBase =
    "sim: {dt_s: 0.001, duration_s: 8}\nmission: {type: catch, target_w_m: [1, 1, 1], t_b_s: 5}\nagents: 2\n";

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml, "t.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ScenarioTarget, TheDriftScenarioMovesItsBalloonAndReplans) {
  const Scenario s = load(kScenarios + "/catch-drift.yaml");
  EXPECT_EQ(s.target.motion, TargetSpec::Motion::kDrift);
  EXPECT_EQ(s.target.velocity_w_mps, Eigen::Vector3d(0.2, 0, 0));
  EXPECT_TRUE(s.replans());
  EXPECT_EQ(s.fix_every_steps(), 20u);     // 50 Hz at 1 ms
  EXPECT_EQ(s.replan_every_steps(), 200u); // 5 Hz
  const auto w = world_config(s, initial_states(s, 2, s.seed), s.seed);
  EXPECT_TRUE(w.target.enabled);
  EXPECT_EQ(w.target.start_w, s.catch_mission.target_w);
  EXPECT_EQ(w.target.fix_every_steps, 20u);
  const auto rc = replanner_config(s);
  EXPECT_EQ(rc.every_steps, 200u);
  EXPECT_DOUBLE_EQ(rc.estimator.fix_stddev_m, s.target.fix_stddev_m);
  EXPECT_DOUBLE_EQ(rc.estimator.accel_psd_m2ps3, s.target.gust_psd_m2ps3);
}

TEST(ScenarioTarget, TheLossScenarioLosesVehicle3At2s) {
  const Scenario s = load(kScenarios + "/catch-loss.yaml");
  EXPECT_EQ(s.default_agents, 4u);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].vehicle, 3u);
  EXPECT_DOUBLE_EQ(s.faults[0].lost_at_s, 2.0);
  EXPECT_TRUE(s.replans());
  EXPECT_FALSE(world_config(s, initial_states(s, 4, s.seed), s.seed).target.enabled);
  EXPECT_THROW(faults_for(s, 3), ScenarioError);  // vehicle 3 of a 3-vehicle run
  EXPECT_EQ(faults_for(s, 4).size(), 1u);
}

TEST(ScenarioTarget, AStillTargetAndNoFaultsDoNotReplan) {
  const Scenario s = load(kScenarios + "/catch.yaml");
  EXPECT_FALSE(s.replans());
  EXPECT_FALSE(world_config(s, initial_states(s, 2, s.seed), s.seed).target.enabled);
}

TEST(ScenarioTarget, APathNeedsIncreasingWaypoints) {
  const Scenario s = parse(kBase + "target:\n  motion: path\n  path:\n    - {t_s: 0, position_w_m: [1, 1, 1]}\n"
                                   "    - {t_s: 4, position_w_m: [2, 1, 1]}\n",
                           "p.yaml");
  ASSERT_EQ(s.target.path.size(), 2u);
  EXPECT_NE(error_of(kBase + "target:\n  motion: path\n  path:\n    - {t_s: 2, position_w_m: [1, 1, 1]}\n"
                             "    - {t_s: 1, position_w_m: [2, 1, 1]}\n")
                .find("t_s"),
            std::string::npos);
  EXPECT_NE(error_of(kBase + "target:\n  motion: path\n").find("path"), std::string::npos);
}

TEST(ScenarioTarget, BadValuesAreOneLineErrorsNamingTheKey) {
  EXPECT_NE(error_of(kBase + "target: {motion: drift, gust_psd_m2ps3: -1}\n").find("gust_psd_m2ps3"), std::string::npos);
  EXPECT_NE(error_of(kBase + "target: {motion: fly}\n").find("motion"), std::string::npos);
  EXPECT_NE(error_of(kBase + "target: {motion: still, velocity_w_mps: [1, 0, 0]}\n").find("velocity_w_mps"),
            std::string::npos);
  EXPECT_NE(error_of(kBase + "target: {motion: drift, measurement: {rate_hz: 0}}\n").find("rate_hz"), std::string::npos);
  EXPECT_NE(error_of(kBase + "faults:\n  - {vehicle: 1, lost_at_s: 99}\n").find("lost_at_s"), std::string::npos);
  EXPECT_NE(error_of(kBase + "faults:\n  - {vehicle: 1, lost_at: 1}\n").find("lost_at"), std::string::npos);
  EXPECT_NE(error_of("sim: {duration_s: 8}\nmission: {type: catch, t_b_s: 5, replan: {rate_hz: -1}}\n").find("rate_hz"),
            std::string::npos);
  EXPECT_NE(error_of("sim: {duration_s: 8}\nmission: {type: catch, t_b_s: 5, replan: {freeze_s: 6}}\n").find("freeze_s"),
            std::string::npos);
}

TEST(ScenarioTarget, TheJoinScenarioHasVehicle3Join1sLateAndReplans) {
  const Scenario s = load(kScenarios + "/catch-join.yaml");
  EXPECT_EQ(s.default_agents, 4u);
  ASSERT_EQ(s.joins.size(), 1u);
  EXPECT_EQ(s.joins[0].vehicle, 3u);
  EXPECT_DOUBLE_EQ(s.joins[0].at_s, 1.0);
  EXPECT_TRUE(s.replans());
  EXPECT_EQ(joining_ids(s, 4), std::vector<std::uint32_t>{3});
  EXPECT_THROW(joins_for(s, 3), ScenarioError);  // vehicle 3 of a 3-vehicle run
  // The joiner's first plan holds its start; the others fly a three-slot ring.
  const auto initial = initial_states(s, 4, s.seed);
  const auto plans = make_plans(s, initial);
  ASSERT_EQ(plans.vehicles.size(), 4u);
  EXPECT_EQ(plans.vehicles[3].contact_w, initial[3].p_w);
  EXPECT_NEAR(plans.ring_radius_m, 0.45 / (2.0 * std::sin(3.14159265358979 / 3.0)), 1e-12);
}

TEST(ScenarioTarget, JoinsOutOfRangeOrContradictoryAreOneLineErrorsNamingTheKey) {
  const auto err = [](const std::string& joins) { return error_of(kBase + "joins:\n" + joins); };
  EXPECT_NE(err("  - {vehicle: 1, at_s: 0}\n").find("joins[0].at_s: a vehicle joining at t0"), std::string::npos)
      << err("  - {vehicle: 1, at_s: 0}\n");
  EXPECT_NE(err("  - {vehicle: 1, at_s: 5}\n").find("at_s: the catch is over at t_b"), std::string::npos);
  EXPECT_NE(err("  - {vehicle: 1, at_s: 7}\n").find("at_s"), std::string::npos);
  EXPECT_NE(err("  - {vehicle: 1, at_s: -1}\n").find("at_s"), std::string::npos);
  EXPECT_NE(err("  - {vehicle: 1, at_s: 1, at: 1}\n").find("joins[0].at: unknown key"), std::string::npos);
  EXPECT_NE(err("  - {vehicle: 1, at_s: 1}\n  - {vehicle: 1, at_s: 2}\n").find("joins twice"), std::string::npos);
  EXPECT_NE(error_of(kBase + "faults:\n  - {vehicle: 1, lost_at_s: 2}\njoins:\n  - {vehicle: 1, at_s: 1}\n")
                .find("also lost"),
            std::string::npos);
  EXPECT_NE(error_of("sim: {duration_s: 8}\nmission: {type: track, t_b_s: 3}\njoins:\n  - {vehicle: 0, at_s: 1}\n")
                .find("catch missions only"),
            std::string::npos);
  for (const std::string& e : {err("  - {vehicle: 1, at_s: 0}\n"), err("  - {vehicle: 1, at_s: 1}\n  - {vehicle: 1, at_s: 2}\n")})
    EXPECT_EQ(e.find('\n'), std::string::npos);
  // Every vehicle of the run joining late leaves nobody for t0.
  const Scenario all = parse(kBase + "joins:\n  - {vehicle: 0, at_s: 1}\n  - {vehicle: 1, at_s: 2}\n", "all.yaml");
  EXPECT_THROW(joins_for(all, 2), ScenarioError);
  EXPECT_EQ(joins_for(all, 3).size(), 2u);
}

TEST(ScenarioTarget, AReplanAccelerationBeyondTheThrustEnvelopeIsRefused) {
  // 0.5 kg: m (g + 4) = 6.9 N; with 6 N of thrust the largest is 2.19 m/s^2.
  const std::string limited = "airframe: {mass_kg: 0.5, limits: {enabled: true, thrust_max_n: 6.0}}\n";
  const std::string join = "joins:\n  - {vehicle: 1, at_s: 1}\n";
  const std::string e = error_of(kBase + limited + join);
  EXPECT_NE(e.find("mission.replan.accel_max_mps2"), std::string::npos) << e;
  EXPECT_NE(e.find("airframe.limits.thrust_max_n"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 2.19"), std::string::npos) << e;
  const std::string ok = "sim: {dt_s: 0.001, duration_s: 8}\nmission: {type: catch, target_w_m: [1, 1, 1], t_b_s: 5, "
                         "replan: {accel_max_mps2: 2.0}}\nagents: 2\n";
  EXPECT_EQ(error_of(ok + limited + join), "");
  EXPECT_EQ(error_of(kBase + limited), "");  // no re-planning: the bound is not used
  // The controller's envelope caps it as well.
  const std::string e2 = error_of(kBase + join + "controller: {position: {u_max_n: 6.0}}\n");
  EXPECT_NE(e2.find("controller.position.u_max_n"), std::string::npos) << e2;
}
