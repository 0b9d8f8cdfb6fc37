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
  EXPECT_EQ(ErrorTopic(7), "swarm/error/7");
  EXPECT_EQ(CommandTopic(42), "swarm/command/42");
  EXPECT_EQ(TelemetryTopic(4294967295u), "swarm/telemetry/4294967295");
  EXPECT_EQ(FleetTopic(), "swarm/fleet");
}

// Batches fit the IDL's sequence bounds (64 leader states, 64 telemetry
// records, 256 fleet states), and a fleet sample holds whole steps.
TEST(TopicsTest, BatchesFitTheirSequenceBounds) {
  // The leader's rule (leader_app.cc PublishDue): on clock c, blocks until
  // step c + kLeaderMinLeadSteps is out. The agents' lockstep window must
  // cover its farthest state, and the leader must stay ahead of the plant.
  uint64_t published = kLeaderBlockSteps;  // the first block, before the plant starts
  uint64_t farthest = 0;
  for (uint64_t clock = 0; clock < 1000; ++clock) {
    while (published <= clock + kLeaderMinLeadSteps) published += kLeaderBlockSteps;
    EXPECT_GE(published - 1, clock + kLeaderMinLeadSteps) << clock;
    farthest = std::max<uint64_t>(farthest, published - 1 - clock);
  }
  EXPECT_EQ(farthest, kLeaderLeadSteps);
  EXPECT_GE(kLeaderMinLeadSteps, 2u);  // leader k+1 is out before the plant reaches step k+1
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
