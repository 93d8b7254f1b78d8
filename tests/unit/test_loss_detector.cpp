// The sim's loss detector on synthetic event sequences: the same policy for
// the lockstep clock (one request per step, waits for every answer) and the
// real-time clock (a request every period, answers held).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "kairos/loss/loss_detector.hpp"

namespace {

using kairos::loss::Cause;
using kairos::loss::Loss;
using kairos::loss::LossDetector;
using kairos::loss::LossPolicy;

constexpr std::int64_t kMs = 1'000'000;

LossPolicy policy() {
  LossPolicy p;
  p.grace_ns = 300 * kMs;
  p.step_timeout_ns = 2000 * kMs;
  return p;
}

// Lockstep: request k at t, every vehicle in `answering` answers 1 ms later.
void lockstep_step(LossDetector& d, std::uint64_t k, std::int64_t t, const std::vector<std::size_t>& answering) {
  d.request(k, t);
  for (std::size_t i : answering) d.answer(i, k, t + kMs);
}

TEST(LossDetector, EveryVehicleAnsweringIsNeverLost) {
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  for (std::uint64_t k = 0; k < 100; ++k) {
    lockstep_step(d, k, static_cast<std::int64_t>(k) * 10 * kMs, {0, 1, 2});
    EXPECT_TRUE(d.evaluate(static_cast<std::int64_t>(k) * 10 * kMs + 5 * kMs).empty());
  }
  // Long after the last answer: nobody owes one, nobody is hung.
  EXPECT_TRUE(d.evaluate(1'000'000 * kMs).empty());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(d.live(i));
}

TEST(LossDetector, LockstepDeadAgentNamedAfterGraceOfLossAndSilence) {
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1, 2});
  const std::int64_t t_pub = 10 * kMs;
  lockstep_step(d, 1, t_pub, {0, 2});  // vehicle 1 died before answering step 1
  EXPECT_TRUE(d.owes(1));
  EXPECT_FALSE(d.owes(0));
  const std::int64_t t_loss = 400 * kMs;  // its lease lapses
  d.liveliness(2, t_loss);
  EXPECT_TRUE(d.evaluate(t_loss).empty());
  EXPECT_TRUE(d.evaluate(t_loss + 300 * kMs - 1).empty());  // loss reported < grace ago
  const auto lost = d.evaluate(t_loss + 300 * kMs);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].vehicle, 1u);
  EXPECT_EQ(lost[0].cause, Cause::kDied);
  EXPECT_FALSE(d.live(1));
  EXPECT_FALSE(d.owes(1));
  EXPECT_TRUE(d.evaluate(t_loss + 400 * kMs).empty());  // named once
  // The run goes on without it: the dead vehicle is no longer expected alive.
  lockstep_step(d, 2, t_loss + 401 * kMs, {0, 2});
  EXPECT_TRUE(d.evaluate(t_loss + 5000 * kMs).empty());
}

TEST(LossDetector, SilenceShorterThanGraceIsNotBlamed) {
  LossDetector d(2, policy());
  d.liveliness(2, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1});
  d.liveliness(1, 5 * kMs);  // a loss reported long before the silence
  const std::int64_t t_pub = 1000 * kMs;
  d.request(1, t_pub);
  d.answer(0, 1, t_pub + kMs);
  EXPECT_TRUE(d.evaluate(t_pub + 299 * kMs).empty());  // vehicle 1 silent < grace
  const auto lost = d.evaluate(t_pub + 300 * kMs);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].vehicle, 1u);
}

TEST(LossDetector, MoreSilentThanDeadWaitsForTheLiveOnes) {
  // One writer lost, two vehicles silent: the count cannot say which, so
  // neither is named until the live one answers.
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1, 2});
  lockstep_step(d, 1, 10 * kMs, {0});
  d.liveliness(2, 20 * kMs);
  EXPECT_TRUE(d.evaluate(1000 * kMs).empty());
  EXPECT_TRUE(d.live(1));
  EXPECT_TRUE(d.live(2));
  d.answer(2, 1, 1100 * kMs);  // vehicle 2 was slow, not dead
  const auto lost = d.evaluate(1101 * kMs);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].vehicle, 1u);
  EXPECT_EQ(lost[0].cause, Cause::kDied);
  EXPECT_TRUE(d.live(2));
}

TEST(LossDetector, LapsedLeaseThatComesBackCostsNoVehicle) {
  LossDetector d(2, policy());
  d.liveliness(2, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1});
  d.request(1, 10 * kMs);
  d.answer(0, 1, 11 * kMs);
  d.liveliness(1, 100 * kMs);  // vehicle 1's agent starved: lease lapsed
  EXPECT_TRUE(d.evaluate(350 * kMs).empty());
  d.liveliness(2, 100 * kMs);  // back before the grace ran out
  d.answer(1, 1, 380 * kMs);
  EXPECT_TRUE(d.evaluate(1000 * kMs).empty());
  EXPECT_TRUE(d.live(1));
}

TEST(LossDetector, HungAgentLostAtTheStepTimeoutExactly) {
  LossDetector d(2, policy());
  d.liveliness(2, LossDetector::kNever);  // alive: liveliness never blames it
  lockstep_step(d, 0, 0, {0, 1});
  const std::int64_t t_pub = 10 * kMs;
  d.request(1, t_pub);
  d.answer(1, 1, t_pub + kMs);
  d.request(1, t_pub + 100 * kMs);  // a re-send of state 1 is not a new request
  EXPECT_TRUE(d.evaluate(t_pub + 2000 * kMs - 1).empty());
  const auto lost = d.evaluate(t_pub + 2000 * kMs);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].vehicle, 0u);
  EXPECT_EQ(lost[0].cause, Cause::kHung);
}

TEST(LossDetector, DoneAgentLeavingIsNotADeath) {
  LossDetector d(2, policy());
  d.liveliness(2, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1});
  d.done(1);
  d.liveliness(1, 50 * kMs);  // the done agent exits
  d.request(1, 60 * kMs);     // both still owe step 1 (vehicle 0 is slow)
  d.answer(1, 1, 61 * kMs);
  EXPECT_TRUE(d.evaluate(1000 * kMs).empty());  // expected alive: 1 (vehicle 0), alive: 1
  EXPECT_TRUE(d.live(0));
}

TEST(LossDetector, HungVehicleThatExitsLaterDoesNotBlameAnother) {
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1, 2});
  d.request(1, 10 * kMs);
  d.answer(1, 1, 11 * kMs);
  d.answer(2, 1, 11 * kMs);
  const auto hung = d.evaluate(2010 * kMs);
  ASSERT_EQ(hung.size(), 1u);
  EXPECT_EQ(hung[0].cause, Cause::kHung);
  // The hung agent's process exits; vehicle 2 is slow on the next step.
  d.liveliness(2, 2100 * kMs);
  d.request(2, 2200 * kMs);
  d.answer(1, 2, 2201 * kMs);
  EXPECT_TRUE(d.evaluate(2900 * kMs).empty());
  EXPECT_TRUE(d.live(2));
}

// Real time: a request every period, answers arrive a period later (held).
TEST(LossDetector, RealtimeLaggingAnswersAreNotLosses) {
  LossDetector d(2, policy());
  d.liveliness(2, LossDetector::kNever);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const std::int64_t t = static_cast<std::int64_t>(k) * kMs;
    d.request(k, t);
    if (k >= 2) {
      d.answer(0, k - 1, t + kMs / 2);  // one step behind
      d.answer(1, k - 2, t + kMs / 2);  // two steps behind
    }
    ASSERT_TRUE(d.evaluate(t + kMs / 2).empty()) << "step " << k;
  }
}

TEST(LossDetector, RealtimeDeadAgentNamedWithTheSamePolicy) {
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  std::vector<Loss> lost;
  std::int64_t t_named = 0;
  const std::int64_t t_death = 1000 * kMs, t_loss = t_death + 400 * kMs;  // lease 400 ms
  for (std::uint64_t k = 0; k < 3000 && lost.empty(); ++k) {
    const std::int64_t t = static_cast<std::int64_t>(k) * kMs;
    d.request(k, t);
    for (std::size_t i = 0; i < 3; ++i)
      if (i != 2 || t < t_death) d.answer(i, k, t + kMs / 2);
    if (t >= t_loss) d.liveliness(2, t_loss);
    lost = d.evaluate(t + kMs / 2);
    t_named = t + kMs / 2;
  }
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].vehicle, 2u);
  EXPECT_EQ(lost[0].cause, Cause::kDied);
  EXPECT_GE(t_named, t_loss + 300 * kMs);
  EXPECT_LE(t_named, t_loss + 301 * kMs);
}

TEST(LossDetector, RealtimeGuardHoldsWhenMoreAreSilentThanDead) {
  // The real-time loop once named the stalest vehicles up to the dead count
  // even when more were silent; the shared policy waits instead.
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const std::int64_t t = static_cast<std::int64_t>(k) * kMs;
    d.request(k, t);
    d.answer(0, k, t + kMs / 2);
    if (t < 100 * kMs) d.answer(1, k, t + kMs / 2);  // vehicles 1 and 2 silent from 100 ms
    if (t < 100 * kMs) d.answer(2, k, t + kMs / 2);
    if (t >= 200 * kMs) d.liveliness(2, 200 * kMs);
    ASSERT_TRUE(d.evaluate(t + kMs / 2).empty()) << "step " << k;
  }
}

TEST(LossDetector, RealtimeHungMeasuredFromTheLastAnswer) {
  LossDetector d(1, policy());
  d.liveliness(1, LossDetector::kNever);
  d.request(0, 0);
  d.answer(0, 0, kMs / 2);
  for (std::uint64_t k = 1; k <= 3000; ++k) {
    const std::int64_t t = static_cast<std::int64_t>(k) * kMs;
    d.request(k, t);
    if (k == 10) d.answer(0, 5, t);  // a late answer: it owes again from its receipt
    const auto lost = d.evaluate(t);
    if (t < 10 * kMs + 2000 * kMs) {
      ASSERT_TRUE(lost.empty()) << "step " << k;
    } else {
      ASSERT_EQ(lost.size(), 1u);
      EXPECT_EQ(lost[0].cause, Cause::kHung);
      EXPECT_EQ(t, 10 * kMs + 2000 * kMs);
      return;
    }
  }
  FAIL() << "never lost";
}

}  // namespace

// A vehicle taken out by the scenario's script (faults:) while it owed an
// answer: not live, owes nothing, and neither its silence nor its agent's
// writer going away (liveliness one fewer) is ever reported as a loss.
TEST(LossDetector, RemovedVehicleOwesNothingAndIsNeverLost) {
  LossDetector d(3, policy());
  d.liveliness(3, LossDetector::kNever);
  lockstep_step(d, 0, 0, {0, 1});  // vehicle 2 owes step 0
  d.remove(2);
  EXPECT_FALSE(d.live(2));
  EXPECT_FALSE(d.owes(2));
  d.liveliness(2, 10 * kMs);  // its agent leaves
  for (std::uint64_t k = 1; k < 400; ++k) {
    lockstep_step(d, k, static_cast<std::int64_t>(k) * 10 * kMs, {0, 1});
    EXPECT_FALSE(d.owes(2));
    EXPECT_TRUE(d.evaluate(static_cast<std::int64_t>(k) * 10 * kMs + 5 * kMs).empty()) << "step " << k;
  }
  EXPECT_TRUE(d.live(0) && d.live(1));
}
