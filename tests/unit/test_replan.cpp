// Re-planning a running catch (issue #16): the estimator of a drifting
// target, and re-plans that keep the absolute meeting time t_b.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kairos/plan/mission.hpp"
#include "kairos/plan/target_estimator.hpp"

using namespace kairos::plan;

namespace {
// 50 Hz fixes of a target drifting at v from p0, with white noise sigma.
TargetEstimator track(const Eigen::Vector3d& p0, const Eigen::Vector3d& v, double sigma, double until_s,
                      unsigned seed = 7) {
  TargetEstimatorParams prm;
  prm.fix_stddev_m = sigma;
  prm.accel_psd_m2ps3 = 1e-4;  // a steady drift: the velocity wanders 1 cm/s in 1 s
  TargetEstimator est(prm);
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (double t = 0.0; t <= until_s + 1e-9; t += 0.02) est.update(t, p0 + t * v + Eigen::Vector3d(n(gen), n(gen), n(gen)));
  return est;
}
}  // namespace

TEST(TargetEstimator, FirstFixSetsThePositionAndZeroVelocity) {
  TargetEstimator est;
  EXPECT_FALSE(est.initialised());
  EXPECT_TRUE(est.update(1.0, {1, 2, 3}));
  EXPECT_TRUE(est.initialised());
  EXPECT_EQ(est.position_at(1.0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(est.velocity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(est.update(0.5, {9, 9, 9}));  // older than the last fix: ignored
  EXPECT_EQ(est.position_at(1.0), Eigen::Vector3d(1, 2, 3));
}

TEST(TargetEstimator, NoiselessDriftIsPredictedExactlyAfterTwoFixes) {
  TargetEstimatorParams prm;
  prm.fix_stddev_m = 1e-9;     // fixes trusted fully and
  prm.accel_psd_m2ps3 = 1e-12;  // no process noise: two fixes determine p and v
  TargetEstimator est(prm);
  const Eigen::Vector3d p0(1, 1, 1), v(0.2, -0.1, 0.0);
  est.update(0.0, p0);
  est.update(0.5, p0 + 0.5 * v);
  EXPECT_LT((est.velocity() - v).norm(), 1e-6);
  EXPECT_LT((est.position_at(5.0) - (p0 + 5.0 * v)).norm(), 1e-5);
}

TEST(TargetEstimator, NoisyDriftPredictedToTbWithinThreeSigmaOfItsOwnBound) {
  // 1 cm fixes at 50 Hz for 2 s, predicted 3 s ahead: the estimate's own
  // standard deviation bounds the error (3.5 sigma per axis: 60 axis samples
  // stay inside it with probability 0.97 for a consistent filter; the seeds
  // are fixed, so the test is deterministic).
  const Eigen::Vector3d p0(1, 1, 1), v(0.2, 0.05, 0.0);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const TargetEstimator est = track(p0, v, 0.01, 2.0, seed);
    const double sd = est.position_stddev_at(5.0);
    EXPECT_GT(sd, 0.0);
    EXPECT_LT(sd, 0.05);  // 100 fixes of 1 cm give a velocity to a few mm/s
    const Eigen::Vector3d err = est.position_at(5.0) - (p0 + 5.0 * v);
    EXPECT_LT(err.cwiseAbs().maxCoeff(), 3.5 * sd) << "seed " << seed;
  }
}

TEST(TargetEstimator, PredictionUncertaintyGrowsWithTheHorizon) {
  const TargetEstimator est = track({0, 0, 0}, {0.1, 0, 0}, 0.01, 1.0);
  EXPECT_LT(est.position_stddev_at(1.0), est.position_stddev_at(2.0));
  EXPECT_LT(est.position_stddev_at(2.0), est.position_stddev_at(5.0));
}

TEST(Replan, TheInitialPlanIsTheReplanAtT0FromTheInitialPositions) {
  CatchMission m;
  const std::vector<Eigen::Vector3d> starts{{-0.6, -0.3, 0.4}, {2.7, 2.2, 0.6}};
  CatchReplan at;
  at.t_now_s = m.t0_s;
  at.target_w = m.target_w;
  at.ids = {0, 1};
  at.positions_w = starts;
  const CatchReplanResult r = replan_catch(m, at);
  const PlanResult p = plan_catch(m, starts);
  ASSERT_EQ(r.plans.vehicles.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r.plans.vehicles[i].contact_w, p.vehicles[i].contact_w);
    EXPECT_EQ(r.plans.vehicles[i].phases.size(), p.vehicles[i].phases.size());
    EXPECT_EQ(r.late_meeting[i], 0);
  }
}

TEST(Replan, KeepsTheAbsoluteMeetingTimeAndStartsNow) {
  CatchMission m;  // t_b = 5 s
  CatchReplan at;
  at.t_now_s = 2.0;
  at.target_w = {1.4, 1.2, 1.0};  // the balloon drifted
  at.ids = {0, 1};
  at.positions_w = {{0.3, 0.5, 0.8}, {1.9, 1.6, 0.9}};
  const CatchReplanResult r = replan_catch(m, at);
  for (const VehiclePlan& vp : r.plans.vehicles) {
    EXPECT_DOUBLE_EQ(vp.phases[0].t_start_s, 2.0);
    EXPECT_DOUBLE_EQ(vp.phases[0].t_tbg_end_s, 5.0);
    // The contact points sit on the ring around the new target.
    EXPECT_NEAR((vp.contact_w - at.target_w).norm(), r.plans.ring_radius_m, 1e-12);
    EXPECT_DOUBLE_EQ(vp.phases[1].orbit.center_w.x(), 1.4);
  }
}

TEST(Replan, ThreeSurvivorsAreReSpacedAndAssignedFromWhereTheyAre) {
  CatchMission m;
  CatchReplan at;
  at.t_now_s = 2.0;
  at.target_w = m.target_w;
  at.ids = {0, 2, 3};  // vehicle 1 was lost
  at.positions_w = {{0.0, 1.0, 1.0}, {1.0, 2.0, 1.0}, {2.0, 1.0, 1.0}};
  const CatchReplanResult r = replan_catch(m, at);
  ASSERT_EQ(r.plans.vehicles.size(), 3u);
  EXPECT_EQ(r.plans.vehicles[0].vehicle_id, 0u);
  EXPECT_EQ(r.plans.vehicles[1].vehicle_id, 2u);
  EXPECT_EQ(r.plans.vehicles[2].vehicle_id, 3u);
  // 120 degrees apart on the ring: pairwise chords equal, >= the spacing.
  const double chord = std::sqrt(3.0) * r.plans.ring_radius_m;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j)
      EXPECT_NEAR((r.plans.vehicles[i].contact_w - r.plans.vehicles[j].contact_w).norm(), chord, 1e-9);
  EXPECT_GE(chord, m.spacing_margin * m.safety_distance_m - 1e-12);
  EXPECT_GE(r.plans.planned_min_separation_m, m.safety_distance_m);
  // Each goes to the slot nearest it (the west vehicle to the west slot, ...).
  EXPECT_LT(r.plans.vehicles[0].contact_w.x(), 1.0);
  EXPECT_GT(r.plans.vehicles[2].contact_w.x(), 1.0);
}

TEST(Replan, AJoinerThatCannotMakeTbGetsTheEarliestFeasibleMeeting) {
  CatchMission m;  // t_b = 5 s, accel_max 4 m/s^2
  m.circle_after = false;  // the later meeting on the ring (with the circle: test_catch_replanner)
  CatchReplan at;
  at.t_now_s = 4.5;  // 0.5 s before t_b
  at.target_w = m.target_w;
  at.ids = {0, 1};
  at.positions_w = {{0.74, 1.0, 1.0}, {4.0, 1.0, 1.0}};  // 0 is there already; 1 is 2.75 m away
  const CatchReplanResult r = replan_catch(m, at);
  EXPECT_EQ(r.late_meeting[0], 0);
  EXPECT_DOUBLE_EQ(r.plans.vehicles[0].phases[0].t_tbg_end_s, 5.0);
  EXPECT_EQ(r.late_meeting[1], 1);
  const double d = (r.plans.vehicles[1].contact_w - at.positions_w[1]).norm();
  EXPECT_NEAR(r.plans.vehicles[1].phases[0].t_tbg_end_s, 4.5 + min_tbg_window_s(d, m.accel_max_mps2), 1e-12);
  EXPECT_GT(r.plans.vehicles[1].phases[0].t_tbg_end_s, 5.0);
  EXPECT_EQ(r.plans.vehicles[1].phases.size(), 1u);
}

TEST(Replan, MinimumWindowMatchesThePeakAccelerationOfTheQuinticProfile) {
  // x(t) = d chi(t / T): sample the peak |x''| numerically at the window the
  // formula gives; it must equal a_max.
  const double d = 2.0, a_max = 4.0, T = min_tbg_window_s(d, a_max);
  double peak = 0.0;
  for (int i = 0; i <= 10000; ++i) {
    const double s = i / 10000.0;
    peak = std::max(peak, std::abs(d * (60 * s - 180 * s * s + 120 * s * s * s) / (T * T)));
  }
  EXPECT_NEAR(peak, a_max, 1e-3);
  EXPECT_EQ(min_tbg_window_s(0.0, a_max), 0.0);
}
