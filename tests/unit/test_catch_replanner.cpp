// The running catch's planner (issue #16): when it re-plans, what each
// revision holds (same absolute t_b, re-spaced ring, min-sum-of-squares
// assignment from the current positions, a higher plan_id), and team changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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
// Vehicles 0-2 near their slots of the four-slot ring (0.06-0.16 m away) and
// vehicle 3 about 3 m east of its slot.
std::vector<Eigen::Vector3d> team_at_its_slots_and_vehicle3_far() {
  return {{0.74, 1, 1}, {1.13, 1.22, 1}, {1.13, 0.78, 1}, {4.3, 1, 1}};
}
// Four vehicles, vehicle 3 joining later and just added: the next revision is its join.
CatchReplanner vehicle3_just_added() {
  CatchReplanner p(config(), 4, {3});
  p.add(3);
  return p;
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
  c.mission.circle_after = false;  // the meeting is on the ring (with the circle: see below)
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
  // The next feasible meeting: the shortest window for its distance, rounded
  // up to the next control step.
  const double d = (joiner.contact_w - Eigen::Vector3d(-9, 1, 1)).norm();
  EXPECT_NEAR(joiner.phases.front().t_tbg_end_s, std::ceil((3.0 + min_tbg_window_s(d, 2.0)) * 1e3) * 1e-3, 1e-12);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(r.plans[i].phases.front().t_tbg_end_s, 5.0);
}

TEST(CatchReplanner, NoVehicleLeftIsAnError) {
  CatchReplanner p(config(), 1);
  p.remove(0);
  EXPECT_THROW(p.replan(10, {{0, 0, 0}}), std::invalid_argument);
}

// ---- Late joiners (issue #16): out of the team until add(), then a
// revision that re-spaces the ring for everyone present; a joiner out of
// reach of its slot by t_b within accel_max_mps2 is told (late_ids) and meets
// at the earliest time its envelope allows.

TEST(CatchReplanner, AVehicleJoiningLaterIsOutOfTheTeamUntilItJoins) {
  CatchReplanner p(config(), 4, {3});
  EXPECT_FALSE(p.present(3));
  EXPECT_TRUE(p.present(2));
  EXPECT_FALSE(p.due(1));  // being out from the start is no team change
  p.add(3);
  EXPECT_TRUE(p.present(3));
  EXPECT_TRUE(p.due(1000));
  const Revision r = p.replan(1000, four_starts());
  ASSERT_EQ(r.plans.size(), 4u);
  EXPECT_EQ(r.plans[3].vehicle_id, 3u);
  // Four slots 90 degrees apart on the ring grown for 1.5 x 0.3 m chords.
  const double radius = 0.45 / (2.0 * std::sin(3.14159265358979 / 4.0));
  for (const VehiclePlan& vp : r.plans) EXPECT_NEAR((vp.contact_w - Eigen::Vector3d(1, 1, 1)).norm(), radius, 1e-12);
  EXPECT_TRUE(r.late_ids.empty());  // 2 m or less to go in 4 s
  for (const VehiclePlan& vp : r.plans) EXPECT_DOUBLE_EQ(vp.phases.front().t_tbg_end_s, 5.0);
  EXPECT_THROW(CatchReplanner(config(), 4, {4}), std::invalid_argument);
}

TEST(CatchReplanner, AJoinerIsLateExactlyWhenItsEnvelopeCannotMakeTbAndItsMeetingFallsOnAStep) {
  // Team of three near their slots, the joiner 3 m out: it needs
  // min_tbg_window_s(~3 m, 4) ~ 2.1 s, so joins after ~2.9 s are late; the
  // team's 0.16-0.06 m to its re-spaced slots takes < 0.5 s (joins to 4.4 s).
  const std::vector<Eigen::Vector3d> at = team_at_its_slots_and_vehicle3_far();
  bool was_late = false;
  for (std::uint64_t k = 100; k <= 4400; k += 100) {
    CatchReplanner p = vehicle3_just_added();
    const Revision r = p.replan(k, at);
    const double t = static_cast<double>(k) * 1e-3;
    const VehiclePlan& joiner = r.plans[3];
    // Its ring slot (east, at the four-slot radius) and the earliest it can be there.
    const Eigen::Vector3d slot(1.0 + 0.45 / std::sqrt(2.0), 1, 1);
    const double earliest = t + min_tbg_window_s((slot - at[3]).norm(), 4.0);
    const bool late = std::find(r.late_ids.begin(), r.late_ids.end(), 3u) != r.late_ids.end();
    EXPECT_EQ(late, earliest > 5.0) << "t_join " << t;
    EXPECT_EQ(p.late(3), late);
    EXPECT_TRUE(r.deferred_ids.empty());
    const double meet = joiner.phases.front().t_tbg_end_s;
    if (late) {
      EXPECT_GE(meet, earliest);  // never earlier than the envelope allows
      EXPECT_NEAR(meet * 1000.0, std::round(meet * 1000.0), 1e-6);  // on a control step
      // It meets the formation on its circle slot (radius 0.5) at that time.
      EXPECT_NEAR((joiner.contact_w - Eigen::Vector3d(1, 1, 1)).norm(), 0.5, 1e-12);
      EXPECT_EQ(joiner.contact_w, sample(joiner.phases.front().orbit, meet).p_w);
    } else {
      EXPECT_NEAR((joiner.contact_w - slot).norm(), 0.0, 1e-12);
      EXPECT_DOUBLE_EQ(meet, 5.0);
    }
    EXPECT_FALSE(was_late && !late) << "joining later made it on time at t_join " << t;
    was_late = was_late || late;
    // The team is near its slots: on time whatever the joiner does.
    for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(r.plans[i].phases.front().t_tbg_end_s, 5.0);
  }
  EXPECT_TRUE(was_late);
}

TEST(CatchReplanner, TheJoinersReferenceStaysWithinTheAccelerationBoundItWasPlannedFor) {
  // The transition a pilot flies from rest onto the late meeting (Pilot::replan:
  // transition_onto over [t_join, t_meet]) peaks at accel_max_mps2, not above.
  CatchReplanner p = vehicle3_just_added();
  const std::vector<Eigen::Vector3d> at = team_at_its_slots_and_vehicle3_far();
  const Revision r = p.replan(4000, at);
  ASSERT_EQ(r.late_ids.size(), 1u);
  const Phase& ph = r.plans[3].phases.front();
  RefSample from;
  from.p_w = at[3];
  const Transition tr = transition_onto(ph.orbit, ph.t_start_s, ph.t_tbg_end_s, from);
  double peak = 0.0;
  for (double t = ph.t_start_s; t <= ph.t_tbg_end_s; t += 1e-4) peak = std::max(peak, sample(ph.orbit, tr, t).a_w.norm());
  EXPECT_LE(peak, 4.0 * 1.001);  // the planner samples every 2 ms, this every 0.1 ms
  // and nearly uses it: the search starts at the ring slot's earliest
  // meeting, which here is already within the bound onto the circle (3.76).
  EXPECT_GE(peak, 4.0 * 0.9);
}

TEST(CatchReplanner, ALateJoinerStaysLateThroughALaterTimedRevision) {
  CatchReplanner p = vehicle3_just_added();
  const std::vector<Eigen::Vector3d> at = team_at_its_slots_and_vehicle3_far();
  const Revision join = p.replan(4000, at);
  ASSERT_EQ(join.late_ids.size(), 1u);
  ASSERT_TRUE(p.due(4400));  // timed, before the freeze
  std::vector<Eigen::Vector3d> later = at;
  later[3] = Eigen::Vector3d(3.5, 1, 1);
  const Revision timed = p.replan(4400, later);
  ASSERT_EQ(timed.late_ids.size(), 1u);
  EXPECT_EQ(timed.late_ids[0], 3u);
  EXPECT_GT(timed.plans[3].phases.front().t_tbg_end_s, 5.0);  // not pulled back to t_b
  for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(timed.plans[i].phases.front().t_tbg_end_s, 5.0);
}

TEST(CatchReplanner, ALateJoinersCircleSlotKeepsItsPlaceAmongTheOthers) {
  // Circle slots turn together from t_b, so the late joiner's is 90 degrees
  // from its neighbours' at any time after everyone's second window.
  CatchReplanner p = vehicle3_just_added();
  const std::vector<Eigen::Vector3d> at = team_at_its_slots_and_vehicle3_far();
  const Revision r = p.replan(4000, at);
  ASSERT_EQ(r.late_ids.size(), 1u);
  const double t = 12.0;
  std::vector<Eigen::Vector3d> q;
  for (const VehiclePlan& vp : r.plans) q.push_back(sample(vp.phases.back().orbit, t).p_w);
  ASSERT_EQ(r.plans[3].phases.size(), 1u);  // straight onto its slot
  double closest = 1e9;
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) closest = std::min(closest, (q[i] - q[j]).norm());
  EXPECT_NEAR(closest, 0.5 * std::sqrt(2.0), 1e-9);  // the circle's 90-degree chord
}

TEST(CatchReplanner, AJoinTheTeamCannotReSpaceForByTbIsDeferredAndTheTeamKeepsItsMeeting) {
  // 0.2 s before t_b the team's 0.16-0.06 m to the four-slot ring take up to 0.48 s.
  CatchReplanner p = vehicle3_just_added();
  const std::vector<Eigen::Vector3d> at = team_at_its_slots_and_vehicle3_far();
  const Revision r = p.replan(4800, at);
  ASSERT_EQ(r.deferred_ids, std::vector<std::uint32_t>{3});
  EXPECT_FALSE(p.present(3));  // out of the team again
  EXPECT_TRUE(r.late_ids.empty());
  ASSERT_EQ(r.plans.size(), 3u);
  for (const VehiclePlan& vp : r.plans) {
    EXPECT_DOUBLE_EQ(vp.phases.front().t_tbg_end_s, 5.0);
    EXPECT_LT((vp.contact_w - at[vp.vehicle_id]).norm(), 0.02);  // its three-slot point, where it is
  }
  EXPECT_FALSE(p.due(4801));
}

TEST(CatchPlan, VehiclesJoiningLaterHoverAtTheirStartOutsideTheTeamsRing) {
  CatchMission m;
  m.target_w = Eigen::Vector3d(1, 1, 1);
  const PlanResult r = plan_catch(m, four_starts(), {1});
  ASSERT_EQ(r.vehicles.size(), 4u);
  // A three-slot ring for vehicles 0, 2, 3.
  EXPECT_NEAR(r.ring_radius_m, 0.45 / (2.0 * std::sin(3.14159265358979 / 3.0)), 1e-12);
  for (std::uint32_t id : {0u, 2u, 3u}) {
    EXPECT_EQ(r.vehicles[id].vehicle_id, id);
    EXPECT_NEAR((r.vehicles[id].contact_w - m.target_w).norm(), r.ring_radius_m, 1e-12);
  }
  const VehiclePlan& standby = r.vehicles[1];
  EXPECT_EQ(standby.vehicle_id, 1u);
  ASSERT_EQ(standby.phases.size(), 1u);
  EXPECT_EQ(sample(standby.phases[0].orbit, 3.0).p_w, four_starts()[1]);  // holds its start
  EXPECT_EQ(sample(standby.phases[0].orbit, 3.0).v_w, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(standby.phases[0].t_start_s, m.t0_s);  // the mission's TBG window
  EXPECT_DOUBLE_EQ(standby.phases[0].t_tbg_end_s, m.t_b_s);
  EXPECT_THROW(plan_catch(m, four_starts(), {0, 1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(plan_catch(m, four_starts(), {4}), std::invalid_argument);
}

// The revision calendar alone (plan::RevisionSchedule): a lockstep kairos-sim
// gates its steps on it, so it must name the same steps and plan_ids as the
// CatchReplanner that kairos-planner runs.
TEST(RevisionSchedule, ATeamChangeIsDueAtTheNextStepEvenInsideTheFreeze) {
  RevisionSchedule s = schedule_of(config());
  EXPECT_FALSE(s.due(4700));
  s.team_changed();
  EXPECT_TRUE(s.due(4700));
  EXPECT_EQ(s.made(), 2u);
  EXPECT_FALSE(s.due(4701));
  EXPECT_EQ(s.plan_id(), 2u);
}

TEST(RevisionSchedule, NamesTheStepsAndPlanIdsOfThePlannerThroughTimedRevisionsAndLosses) {
  const ReplannerConfig c = config();
  CatchReplanner planner(c, 4);
  RevisionSchedule schedule = schedule_of(c);
  std::vector<char> in_team(4, 1);
  const std::vector<Eigen::Vector3d> positions = {{-1, 1, 1}, {1, -1, 1}, {3, 1, 1}, {1, 3, 1}};
  // Two losses on one step, a second loss of the same vehicle (the sim calls
  // team_changed only for a vehicle still in the team, as
  // CatchReplanner::remove ignores it), one on a timed step and the last
  // vehicle inside the freeze (nobody left: no revision).
  const std::vector<std::pair<std::uint64_t, std::uint32_t>> losses = {
      {1234, 0}, {1234, 2}, {2000, 2}, {2400, 1}, {4800, 3}};
  int revisions = 0;
  for (std::uint64_t k = 0; k <= 6000; ++k) {
    for (const auto& [at, id] : losses)
      if (at == k) {
        planner.remove(id);
        if (in_team[id]) schedule.team_changed();
        in_team[id] = 0;
      }
    ASSERT_EQ(planner.due(k), schedule.due(k)) << "step " << k;
    if (!schedule.due(k)) continue;
    bool anyone = false;
    for (char t : in_team) anyone = anyone || t;
    if (!anyone) {
      EXPECT_THROW(planner.replan(k, positions), std::invalid_argument) << "step " << k;
      continue;
    }
    ASSERT_EQ(planner.replan(k, positions).plan_id, schedule.made()) << "step " << k;
    ++revisions;
  }
  EXPECT_EQ(revisions, 22 + 1);  // timed at 0.2 .. 4.4 s (the loss at 2.4 s is one of them) + the losses at 1.234 s
  EXPECT_EQ(schedule.plan_id(), planner.plan_id());
}
