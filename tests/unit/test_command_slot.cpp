// The sim's rule for whether a command sample answers a step (command_slot.hpp).
#include <gtest/gtest.h>

#include "command_slot.hpp"

namespace {

using kairos::sim_node::CommandSlot;
using kairos::sim_node::Offer;
using kairos::sim_node::offer;

kairos::dds::msg::Command command(std::uint32_t id, std::uint64_t step, double thrust) {
  kairos::dds::msg::Command c{};
  c.id = id;
  c.step = step;
  c.thrust_n = thrust;
  return c;
}

TEST(CommandSlot, FirstAnswerFillsTheSlot) {
  CommandSlot s;
  EXPECT_EQ(offer(s, 3, command(3, 7, 1.5), 100), Offer::kAnswer);
  EXPECT_TRUE(s.has);
  EXPECT_EQ(s.cmd.step, 7u);
  EXPECT_EQ(s.cmd.thrust_n, 1.5);
  EXPECT_EQ(s.recv_ns, 100);
}

TEST(CommandSlot, AnotherVehiclesSampleNeverAnswers) {
  CommandSlot s;
  EXPECT_EQ(offer(s, 3, command(4, 7, 1.5), 100), Offer::kForeign);
  EXPECT_FALSE(s.has);
  ASSERT_EQ(offer(s, 3, command(3, 7, 1.5), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 3, command(2, 8, 9.0), 200), Offer::kForeign);
  EXPECT_EQ(s.cmd.step, 7u);
  EXPECT_EQ(s.cmd.thrust_n, 1.5);
}

TEST(CommandSlot, AnOvertakenSampleDoesNotReplaceTheNewest) {
  CommandSlot s;
  ASSERT_EQ(offer(s, 0, command(0, 9, 2.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 0, command(0, 8, 3.0), 200), Offer::kOlder);
  EXPECT_EQ(s.cmd.step, 9u);
  EXPECT_EQ(s.cmd.thrust_n, 2.0);
  EXPECT_EQ(s.recv_ns, 100);
}

TEST(CommandSlot, ARepeatOfTheStepAndANewerStepReplaceIt) {
  CommandSlot s;
  ASSERT_EQ(offer(s, 0, command(0, 9, 2.0), 100), Offer::kAnswer);
  EXPECT_EQ(offer(s, 0, command(0, 9, 2.0), 150), Offer::kAnswer);  // the agent repeating its answer to a re-send
  EXPECT_EQ(s.recv_ns, 150);
  EXPECT_EQ(offer(s, 0, command(0, 10, 4.0), 200), Offer::kAnswer);
  EXPECT_EQ(s.cmd.step, 10u);
  EXPECT_EQ(s.cmd.thrust_n, 4.0);
}

}  // namespace
