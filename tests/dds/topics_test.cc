#include "dds/topics.h"

#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace dds
}  // namespace swarm
