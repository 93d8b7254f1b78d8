// The sim's rule for whether a command sample answers a step (command_slot.hpp):
// only the vehicle's own agent, only its id, only commands inside the
// airframe's envelope, only the newest.
#include <gtest/gtest.h>

#include <limits>

#include "command_slot.hpp"

namespace {

using kairos::dds::SampleInfo;
using kairos::sim_node::CommandEnvelope;
using kairos::sim_node::CommandSlot;
using kairos::sim_node::Offer;

kairos::dds::msg::Command command(std::uint32_t id, std::uint64_t step, double thrust) {
  kairos::dds::msg::Command c{};
  c.id = id;
  c.step = step;
  c.thrust_n = thrust;
  return c;
}

// A writer GUID: participant prefix `participant`, entity `entity`.
SampleInfo writer(std::uint8_t participant, std::uint8_t entity = 1) {
  SampleInfo w;
  for (int i = 0; i < 12; ++i) w.writer_guid[i] = participant;
  w.writer_guid[15] = entity;
  return w;
}

const CommandEnvelope kEnvelope{50.0, 2.0};
const SampleInfo kAgent = writer(7, 3);   // the agent's command writer
const SampleInfo kStatus = writer(7, 9);  // the agent's status writer: same participant, the one pinned

CommandSlot pinned() {
  CommandSlot s;
  s.agent = kStatus;
  return s;
}

Offer offer(CommandSlot& s, std::uint32_t id, const kairos::dds::msg::Command& c, std::int64_t recv_ns,
            const SampleInfo& from = kAgent) {
  return kairos::sim_node::offer(s, id, c, from, kEnvelope, recv_ns);
}

TEST(CommandSlot, FirstAnswerFillsTheSlot) {
  CommandSlot s = pinned();
  EXPECT_EQ(offer(s, 3, command(3, 7, 1.5), 100), Offer::kAnswer);
  EXPECT_TRUE(s.has);
  EXPECT_EQ(s.cmd.step, 7u);
  EXPECT_EQ(s.cmd.thrust_n, 1.5);
  EXPECT_EQ(s.recv_ns, 100);
}

TEST(CommandSlot, AnotherVehiclesSampleNeverAnswers) {
  CommandSlot s = pinned();
  EXPECT_EQ(offer(s, 3, command(4, 7, 1.5), 100), Offer::kOtherId);
  EXPECT_FALSE(s.has);
  ASSERT_EQ(offer(s, 3, command(3, 7, 1.5), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 3, command(2, 8, 9.0), 200), Offer::kOtherId);
  EXPECT_EQ(s.cmd.step, 7u);
  EXPECT_EQ(s.cmd.thrust_n, 1.5);
}

TEST(CommandSlot, AnOvertakenSampleDoesNotReplaceTheNewest) {
  CommandSlot s = pinned();
  ASSERT_EQ(offer(s, 0, command(0, 9, 2.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 0, command(0, 8, 3.0), 200), Offer::kOlder);
  EXPECT_EQ(s.cmd.step, 9u);
  EXPECT_EQ(s.cmd.thrust_n, 2.0);
  EXPECT_EQ(s.recv_ns, 100);
}

TEST(CommandSlot, ARepeatOfTheStepAndANewerStepReplaceIt) {
  CommandSlot s = pinned();
  ASSERT_EQ(offer(s, 0, command(0, 9, 2.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 0, command(0, 9, 2.0), 150), Offer::kAnswer);  // the agent repeating its answer to a re-send
  EXPECT_EQ(s.recv_ns, 150);
  EXPECT_EQ(offer(s, 0, command(0, 10, 4.0), 200), Offer::kAnswer);
  EXPECT_EQ(s.cmd.step, 10u);
  EXPECT_EQ(s.cmd.thrust_n, 4.0);
}

// The bug of issue 13: a rejected command held the step's stale command.
// Now it answers nothing: the slot keeps the previous step, so the lockstep
// wait goes on for step 10 until a valid answer comes.
TEST(CommandSlot, AnInvalidCommandAnswersNothingAndIsCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CommandSlot s = pinned();
  ASSERT_EQ(offer(s, 0, command(0, 9, 2.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 0, command(0, 10, nan), 200), Offer::kRejected);
  EXPECT_EQ(offer(s, 0, command(0, 10, inf), 210), Offer::kRejected);
  EXPECT_EQ(offer(s, 0, command(0, 10, 1e4), 220), Offer::kRejected);   // the 10^4 N
  EXPECT_EQ(offer(s, 0, command(0, 10, -1e4), 230), Offer::kRejected);
  auto c = command(0, 10, 2.0);
  c.torque_b = {0.0, 2.5, 0.0};  // one axis beyond the torque bound
  EXPECT_EQ(offer(s, 0, c, 240), Offer::kRejected);
  c.torque_b = {0.0, 0.0, nan};
  EXPECT_EQ(offer(s, 0, c, 250), Offer::kRejected);
  EXPECT_EQ(s.rejected, 6u);
  EXPECT_TRUE(s.rejected_since_answer);
  EXPECT_EQ(s.cmd.step, 9u);  // step 10 still unanswered
  EXPECT_EQ(s.cmd.thrust_n, 2.0);
  EXPECT_EQ(s.recv_ns, 100);
  // The envelope's edges are inside it.
  c.thrust_n = -50.0;
  c.torque_b = {2.0, -2.0, 2.0};
  EXPECT_EQ(offer(s, 0, c, 300), Offer::kAnswer);
  EXPECT_FALSE(s.rejected_since_answer);
  EXPECT_EQ(s.cmd.step, 10u);
  EXPECT_EQ(s.rejected, 6u);
}

TEST(CommandSlot, OnlyTheAgentsParticipantAnswers) {
  CommandSlot s = pinned();
  // Another participant's writer, valid or not, is ignored and counted, before it answers any step.
  EXPECT_EQ(offer(s, 0, command(0, 5, 0.0), 100, writer(8, 3)), Offer::kForeign);
  EXPECT_EQ(offer(s, 0, command(0, 5, std::numeric_limits<double>::quiet_NaN()), 110, writer(8, 3)), Offer::kForeign);
  EXPECT_FALSE(s.has);
  EXPECT_EQ(s.foreign, 2u);
  EXPECT_EQ(s.rejected, 0u);  // a foreign NaN is the foreigner's, not a rejected command of the agent
  ASSERT_EQ(offer(s, 0, command(0, 5, 4.9), 120), Offer::kAnswer);
  // A foreign answer to a newer step does not overtake the agent's.
  EXPECT_EQ(offer(s, 0, command(0, 6, 0.0), 130, writer(1, 3)), Offer::kForeign);
  EXPECT_EQ(s.cmd.step, 5u);
  EXPECT_EQ(s.cmd.thrust_n, 4.9);
  EXPECT_EQ(s.foreign, 3u);
}

TEST(CommandSlot, NoWriterAnswersBeforeTheAgentIsKnown) {
  CommandSlot s;  // the ready handshake has not named the agent
  EXPECT_EQ(offer(s, 0, command(0, 0, 4.9), 100), Offer::kForeign);
  EXPECT_EQ(offer(s, 0, command(0, 0, 4.9), 100, SampleInfo{}), Offer::kForeign);  // unknown writer
  EXPECT_FALSE(s.has);
  // An unknown writer never matches even an unknown pin.
  EXPECT_FALSE(SampleInfo{}.same_participant(SampleInfo{}));
}

TEST(CommandEnvelope, PhysicalBoundWidenedByDeclaredLimits) {
  kairos::dynamics::AirframeParams a;  // 0.5 kg, limits off
  const CommandEnvelope d = kairos::sim_node::envelope_for(a);
  // 4 (headroom) x 4 (thrust-to-weight) x m g; torque: that thrust at 0.5 m.
  EXPECT_DOUBLE_EQ(d.thrust_bound_n, 16.0 * 0.5 * kairos::core::kGravity);
  EXPECT_DOUBLE_EQ(d.torque_bound_nm, 0.5 * d.thrust_bound_n);
  // The controller's measured peaks on this airframe (helix.yaml: 9.0 N, 10.6 N m) are commands.
  auto peak = command(0, 18, 9.01);
  peak.torque_b = {10.59, -10.59, 10.59};
  EXPECT_TRUE(kairos::sim_node::within(d, peak));
  EXPECT_FALSE(kairos::sim_node::within(d, command(0, 0, 1e4)));
  // Small declared limits do not narrow it (the actuator model clamps a saturating command) ...
  a.limits_enabled = true;
  a.thrust_max_n = 12.0;
  a.torque_max_nm = 0.1;
  CommandEnvelope e = kairos::sim_node::envelope_for(a);
  EXPECT_DOUBLE_EQ(e.thrust_bound_n, d.thrust_bound_n);
  EXPECT_DOUBLE_EQ(e.torque_bound_nm, d.torque_bound_nm);
  EXPECT_TRUE(kairos::sim_node::within(e, command(0, 0, 13.0)));
  // ... large ones widen it to 4x their maxima.
  a.thrust_max_n = 100.0;
  a.torque_max_nm = 20.0;
  e = kairos::sim_node::envelope_for(a);
  EXPECT_DOUBLE_EQ(e.thrust_bound_n, 400.0);
  EXPECT_DOUBLE_EQ(e.torque_bound_nm, 80.0);
  EXPECT_FALSE(kairos::sim_node::within(e, command(0, 0, 1e4)));
}

// Playout: every valid command keeps its place by the step it answers, also
// one overtaken by a newer step (the newest still answers); played(s) is the
// newest answer to a state <= s, and a step the ring no longer holds is none.
TEST(CommandSlot, PlayoutRingKeepsEveryValidAnswerByItsStep) {
  CommandSlot s = pinned();
  s.playout.resize(4);
  EXPECT_EQ(offer(s, 3, command(3, 5, 1.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 3, command(3, 7, 3.0), 110), Offer::kAnswer);
  EXPECT_EQ(offer(s, 3, command(3, 6, 2.0), 120), Offer::kOlder);  // reordered on the wire
  EXPECT_EQ(offer(s, 3, command(3, 8, 1e9), 130), Offer::kRejected);  // never played
  EXPECT_EQ(offer(s, 3, command(3, 8, 4.0), 140, writer(9)), Offer::kForeign);  // never played
  EXPECT_EQ(s.cmd.step, 7u);
  ASSERT_NE(s.played(6), nullptr);
  EXPECT_EQ(s.played(6)->thrust_n, 2.0);
  EXPECT_EQ(s.played(5)->thrust_n, 1.0);
  EXPECT_EQ(s.played(9)->thrust_n, 3.0);  // 8 never came: the newest before it
  EXPECT_EQ(s.played(4), nullptr);
  EXPECT_EQ(offer(s, 3, command(3, 9, 5.0), 150), Offer::kAnswer);  // 9 % 4 == 5 % 4: replaces step 5
  EXPECT_EQ(s.played(5), nullptr);
  EXPECT_EQ(s.played(9)->thrust_n, 5.0);
}

}  // namespace
