#include "dds/topics.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarm {
namespace dds {
namespace {

TEST(TopicsTest, NamesAreStable) {
  EXPECT_EQ(ClockTopic(), "swarm/clock");
  EXPECT_EQ(LeaderTopic(), "swarm/leader");
  EXPECT_EQ(StatusTopic(), "swarm/status");
  EXPECT_EQ(StateTopic(0), "swarm/state/0");
  EXPECT_EQ(StatesTopic(51), "swarm/states/51");
  EXPECT_EQ(ErrorsTopic(1, 51), "swarm/errors/1/51");
  EXPECT_EQ(CommandsTopic(42), "swarm/commands/42");
  EXPECT_EQ(TelemetryTopic(4294967295u), "swarm/telemetry/4294967295");
  EXPECT_EQ(FleetTopic(), "swarm/fleet");
}

// Batches fit the IDL's sequence bounds (64 leader states, 64 telemetry
// records, 256 fleet states), and a fleet sample holds whole steps.
TEST(TopicsTest, BatchesFitTheirSequenceBounds) {
  // The leader's schedule is tested on its own (tests/unit/lead_schedule_test.cc).
  EXPECT_EQ(FleetBatchSteps(5), 16u);
  EXPECT_EQ(FleetBatchSteps(20), 12u);
  EXPECT_EQ(FleetBatchSteps(50), 5u);
  EXPECT_EQ(FleetBatchSteps(129), 1u);
  EXPECT_EQ(FleetBatchSteps(256), 1u);
  for (uint32_t n = 1; n <= kFleetStatesMax; ++n) {
    EXPECT_GE(FleetBatchSteps(n), 1u) << n;
    EXPECT_LE(n * FleetBatchSteps(n), kFleetStatesMax) << n;
  }
}

}  // namespace
}  // namespace dds
}  // namespace swarm
