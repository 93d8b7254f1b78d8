// The revision calendar (plan::RevisionSchedule): a lockstep kairos-sim gates
// its steps on it alone, so it must name the same steps and plan_ids as the
// CatchReplanner that kairos-planner runs.
#include <gtest/gtest.h>

#include <vector>

#include "kairos/plan/catch_replanner.hpp"
#include "kairos/plan/revision_schedule.hpp"

using namespace kairos::plan;

namespace {
ReplannerConfig config() {
  ReplannerConfig c;
  c.mission.target_w = Eigen::Vector3d(1, 1, 1);
  c.mission.t_b_s = 5.0;
  c.dt_s = 1e-3;
  c.every_steps = 200;
  c.freeze_s = 0.5;
  return c;
}
}  // namespace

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
