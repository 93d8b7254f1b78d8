#include <gtest/gtest.h>

#include <cmath>

#include "kairos/plan/mission.hpp"

using namespace kairos::plan;

TEST(Mission, TwoVehicleCatchPutsContactsOnOppositeSidesOfTheBalloon) {
  CatchMission m;  // target (1,1,1), ring 0.25 m, slot 0 at 180 deg
  const auto r = plan_catch(m, {{-0.6, -0.3, 0.4}, {2.7, 2.2, 0.6}});
  ASSERT_EQ(r.vehicles.size(), 2u);
  EXPECT_LT((r.vehicles[0].contact_w - Eigen::Vector3d(0.75, 1, 1)).norm(), 1e-12);
  EXPECT_LT((r.vehicles[1].contact_w - Eigen::Vector3d(1.25, 1, 1)).norm(), 1e-12);
  // Phase 1 ends at t_b, phase 2 is the circle onto which the second TBG brings them.
  ASSERT_EQ(r.vehicles[0].phases.size(), 2u);
  EXPECT_DOUBLE_EQ(r.vehicles[0].phases[0].t_tbg_end_s, 5.0);
  EXPECT_DOUBLE_EQ(r.vehicles[0].phases[1].t_start_s, 5.0);
  EXPECT_DOUBLE_EQ(r.vehicles[0].last_tbg_end_s(), 8.0);
  // On the circle the two stay in opposite phase: 2 R apart at all times.
  for (double t : {5.0, 6.0, 9.0, 20.0}) {
    const auto a = sample(r.vehicles[0].phases[1].orbit, t), b = sample(r.vehicles[1].phases[1].orbit, t);
    EXPECT_NEAR((a.p_w - b.p_w).norm(), 2 * r.circle_radius_m, 1e-9);
  }
}

TEST(Mission, RingGrowsSoThatNeighboursKeepTheSpacing) {
  CatchMission m;
  std::vector<Eigen::Vector3d> starts;
  for (int i = 0; i < 8; ++i) starts.push_back({3 * std::cos(i * 0.785), 3 * std::sin(i * 0.785), 1});
  const auto r = plan_catch(m, starts);
  double min_d = 1e9;
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = i + 1; j < 8; ++j) min_d = std::min(min_d, (r.vehicles[i].contact_w - r.vehicles[j].contact_w).norm());
  EXPECT_GE(min_d, m.spacing_margin * m.safety_distance_m - 1e-12);
  EXPECT_GE(r.planned_min_separation_m, m.safety_distance_m);
}

TEST(Mission, SingleVehicleMeetsAtTheTargetItself) {
  const auto r = plan_catch(CatchMission{}, {{0, 0, 0}});
  EXPECT_LT((r.vehicles[0].contact_w - Eigen::Vector3d(1, 1, 1)).norm(), 1e-12);
}

TEST(Mission, TrackMissionShiftsEachVehicleByTheFormationOffset) {
  TrackMission m;
  m.orbit.radius_m = 1;
  m.orbit.rate_radps = 1;
  m.formation_offset_w = {2, 0, 0};
  const auto r = plan_track(m, 3);
  EXPECT_LT((sample(r.vehicles[2].phases[0].orbit, 1.0).p_w - sample(r.vehicles[0].phases[0].orbit, 1.0).p_w -
             Eigen::Vector3d(4, 0, 0)).norm(), 1e-12);
}
