// kairos-planner's queue of target fixes (planner/node/src/fix_queue.hpp): it
// takes only what can be the sim's fix and keeps step order, so no sample
// from the wire can poison the estimate or hold up the fixes behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fix_queue.hpp"

using kairos::planner_node::FixQueue;
namespace msg = kairos::dds::msg;

namespace {
msg::TargetFix fix(std::uint64_t step, double x) {
  msg::TargetFix m{};
  m.step = step;
  m.t_s = 1e-3 * static_cast<double>(step);
  m.p_w = {x, 2.0, 3.0};
  return m;
}
}  // namespace

TEST(FixQueue, FixesComeOutInStepOrderWhateverTheOrderTheyArrive) {
  FixQueue q(100, 10000);
  EXPECT_EQ(q.offer(fix(200, 2)), "");
  EXPECT_EQ(q.offer(fix(0, 0)), "");
  EXPECT_EQ(q.offer(fix(100, 1)), "");
  EXPECT_EQ(q.pop_through(150)->step, 0u);
  EXPECT_EQ(q.pop_through(150)->step, 100u);
  EXPECT_FALSE(q.pop_through(150));
  EXPECT_EQ(q.popped_through(), 100);
  const auto last = q.pop_through(200);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->p_w.x(), 2.0);
  EXPECT_EQ(q.refused(), 0u);
}

TEST(FixQueue, NonFiniteFixesAreRefusedAndCounted) {
  FixQueue q(100, 10000);
  EXPECT_NE(q.offer(fix(100, std::numeric_limits<double>::quiet_NaN())), "");
  EXPECT_NE(q.offer(fix(200, std::numeric_limits<double>::infinity())), "");
  EXPECT_EQ(q.refused(), 2u);
  EXPECT_FALSE(q.pop_through(10000));
}

TEST(FixQueue, AFixDatedBeyondTheRunOrOffTheScheduleCannotHoldUpTheRealOnes) {
  FixQueue q(100, 10000);
  EXPECT_NE(q.offer(fix(std::numeric_limits<std::uint64_t>::max(), 1)), "");  // far ahead
  EXPECT_NE(q.offer(fix(10100, 1)), "");                                       // after the last step
  EXPECT_NE(q.offer(fix(150, 1)), "");                                         // not a fix step
  EXPECT_EQ(q.offer(fix(100, 1)), "");
  EXPECT_EQ(q.pop_through(100)->step, 100u);
  EXPECT_EQ(q.refused(), 3u);
}

TEST(FixQueue, ASecondFixOfAStepAndOneOfAnotherTargetAreRefused) {
  FixQueue q(100, 10000);
  EXPECT_EQ(q.offer(fix(100, 1)), "");
  EXPECT_NE(q.offer(fix(100, 5)), "");  // queued already
  ASSERT_TRUE(q.pop_through(100));
  EXPECT_NE(q.offer(fix(100, 5)), "");  // folded already
  EXPECT_NE(q.offer(fix(0, 5)), "");    // older than what was folded
  msg::TargetFix other = fix(200, 1);
  other.target = 1;
  EXPECT_NE(q.offer(other), "");
  EXPECT_EQ(q.refused(), 4u);
  EXPECT_FALSE(q.pop_through(10000));
}
