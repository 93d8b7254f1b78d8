// The running catch's planner (issue #16): when it re-plans, what each
// revision holds (same absolute t_b, re-spaced ring, min-sum-of-squares
// assignment from the current positions, a higher plan_id), and team changes.
#include <gtest/gtest.h>

#include <cmath>

#include "kairos/plan/catch_replanner.hpp"

using namespace kairos::plan;

namespace {
ReplannerConfig config() {
  ReplannerConfig c;
  c.mission.target_w = Eigen::Vector3d(1, 1, 1);
  c.mission.t_b_s = 5.0;
  c.dt_s = 1e-3;
  c.every_steps = 200;  // 5 Hz
  c.freeze_s = 0.5;
  return c;
}
std::vector<Eigen::Vector3d> four_starts() {
  return {{-1, 1, 1}, {1, -1, 1}, {3, 1, 1}, {1, 3, 1}};
}
}  // namespace

TEST(CatchReplanner, TimedRevisionsAreDueEveryPeriodUntilTheFreeze) {
  CatchReplanner p(config(), 2);
  EXPECT_FALSE(p.due(0));    // revision 1 is the initial plan
  EXPECT_FALSE(p.due(199));
  EXPECT_TRUE(p.due(200));
  EXPECT_TRUE(p.due(4400));  // t = 4.4 <= 5 - 0.5
  EXPECT_TRUE(p.due(4400));
  EXPECT_FALSE(p.due(4600));  // inside the freeze
  ReplannerConfig c = config();
  c.every_steps = 0;
  EXPECT_FALSE(CatchReplanner(c, 2).due(200));
}

TEST(CatchReplanner, ARevisionKeepsTheAbsoluteTbAndRaisesThePlanId) {
  CatchReplanner p(config(), 4);
  const auto starts = four_starts();
  const Revision r = p.replan(1000, starts);
  EXPECT_EQ(r.plan_id, 2u);
  EXPECT_EQ(p.plan_id(), 2u);
  ASSERT_EQ(r.plans.size(), 4u);
  for (const VehiclePlan& vp : r.plans) {
    EXPECT_EQ(vp.plan_id, 2u);
    EXPECT_DOUBLE_EQ(vp.phases.front().t_start_s, 1.0);
    EXPECT_DOUBLE_EQ(vp.phases.front().t_tbg_end_s, 5.0);  // same absolute t_b
  }
  EXPECT_TRUE(r.late_ids.empty());
  EXPECT_TRUE(r.separation_ok);
  EXPECT_EQ(p.replan(1200, starts).plan_id, 3u);
}

TEST(CatchReplanner, TheRingFollowsThePredictedTarget) {
  CatchReplanner p(config(), 2);
  // A noiseless target drifting at 0.2 m/s along x from (1, 1, 1).
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.02 * i;
    p.on_fix(t, Eigen::Vector3d(1.0 + 0.2 * t, 1.0, 1.0));
  }
  const Eigen::Vector3d at_tb(2.0, 1.0, 1.0);
  EXPECT_LT((p.predicted_target() - at_tb).norm(), 0.02);
  const Revision r = p.replan(1000, {{-1, 1, 1}, {4, 1, 1}});
  EXPECT_EQ(r.target_w, p.predicted_target());
  for (const VehiclePlan& vp : r.plans) {
    const Eigen::Vector3d d = vp.contact_w - r.target_w;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), 0.25, 1e-12);  // on the ring around the prediction
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
  }
}

TEST(CatchReplanner, ALostVehicleTriggersARevisionThatReSpacesTheSurvivors) {
  CatchReplanner p(config(), 4);
  p.remove(3);
  EXPECT_FALSE(p.present(3));
  EXPECT_TRUE(p.due(1234));  // a team change is due at once, off the timer
  const Revision r = p.replan(1234, four_starts());
  EXPECT_FALSE(p.due(1235));
  ASSERT_EQ(r.plans.size(), 3u);
  // Three slots 120 degrees apart on a ring grown for 1.5 x 0.3 m chords.
  const double radius = 0.45 / (2.0 * std::sin(3.14159265358979 / 3.0));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.plans[i].vehicle_id, i);
    EXPECT_NEAR((r.plans[i].contact_w - Eigen::Vector3d(1, 1, 1)).norm(), radius, 1e-12);
    for (std::size_t j = i + 1; j < 3; ++j)
      EXPECT_NEAR((r.plans[i].contact_w - r.plans[j].contact_w).norm(), radius * std::sqrt(3.0), 1e-9);
  }
  // Minimum sum of squares: vehicle 0 (west) takes the slot at 180 degrees.
  EXPECT_NEAR(r.plans[0].contact_w.x(), 1.0 - radius, 1e-12);
  EXPECT_TRUE(r.separation_ok);
}

TEST(CatchReplanner, AJoinerThatCannotMakeTbGetsALaterMeeting) {
  ReplannerConfig c = config();
  c.mission.accel_max_mps2 = 2.0;
  CatchReplanner p(c, 3);
  p.remove(2);
  (void)p.replan(100, {{0.5, 1, 1}, {1.5, 1, 1}, {0, 0, 0}});
  p.add(2);  // joins late and far away, 2 s before t_b
  EXPECT_TRUE(p.due(3000));
  const Revision r = p.replan(3000, {{0.75, 1, 1}, {1.25, 1, 1}, {-9, 1, 1}});
  ASSERT_EQ(r.late_ids.size(), 1u);
  EXPECT_EQ(r.late_ids[0], 2u);
  const VehiclePlan& joiner = r.plans[2];
  EXPECT_GT(joiner.phases.front().t_tbg_end_s, 5.0);
  // The next feasible meeting: exactly the shortest window for its distance.
  const double d = (joiner.contact_w - Eigen::Vector3d(-9, 1, 1)).norm();
  EXPECT_NEAR(joiner.phases.front().t_tbg_end_s, 3.0 + min_tbg_window_s(d, 2.0), 1e-12);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(r.plans[i].phases.front().t_tbg_end_s, 5.0);
}

TEST(CatchReplanner, NoVehicleLeftIsAnError) {
  CatchReplanner p(config(), 1);
  p.remove(0);
  EXPECT_THROW(p.replan(10, {{0, 0, 0}}), std::invalid_argument);
}
