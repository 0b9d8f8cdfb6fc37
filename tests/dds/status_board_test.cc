// runtime::StatusBoard heartbeats and runtime::Silent: how a process that
// died without a goodbye (or whose host is cut off) is told from one that
// only waits.
#include <chrono>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "runtime/process.h"
#include "tests/dds/dds_test_util.h"

namespace swarm {
namespace runtime {
namespace {

using dds::test::LoopbackConfig;
using dds::test::WaitUntil;
using std::chrono::milliseconds;

// Agent `id`'s status board and the plant's, on two participants; the agent
// has said "ready" and the plant has heard it.
struct StatusBoardTest : ::testing::Test {
  void Start(uint32_t id) {
    agent.emplace(agent_side, id, Role::kAgent);
    plant.emplace(plant_side, kPlantStatusId, Role::kPlant);
    agent->Publish(RunState::kReady);
    ASSERT_TRUE(WaitUntil([&] { return plant->LastHeard(id).has_value(); }, milliseconds(10000)));
  }
  dds::Participant agent_side{LoopbackConfig("agent")};
  dds::Participant plant_side{LoopbackConfig("plant")};
  std::optional<StatusBoard> agent, plant;
};

TEST_F(StatusBoardTest, BeatResendsTheLastStatusAtMostOncePerPeriod) {
  ASSERT_NO_FATAL_FAILURE(Start(7));
  const Clock::time_point first = *plant->LastHeard(7);
  const Clock::time_point published = Clock::now();

  // Within the period a beat sends nothing.
  agent->Beat();
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(*plant->LastHeard(7), first);

  // After it, the last status goes out again: heard anew, still "ready".
  std::this_thread::sleep_until(published + kBeatPeriod + milliseconds(50));
  agent->Beat();
  ASSERT_TRUE(WaitUntil([&] { return *plant->LastHeard(7) > first; }, milliseconds(5000)));
  EXPECT_TRUE(plant->Seen(7, RunState::kReady));
  EXPECT_FALSE(plant->Seen(7, RunState::kRunning));
  EXPECT_EQ(plant->OtherFailure(), "");
}

TEST_F(StatusBoardTest, SilentCountsFromTheLatestOfSampleAndHeartbeat) {
  ASSERT_NO_FATAL_FAILURE(Start(3));
  const Clock::time_point heard = *plant->LastHeard(3);
  const Clock::time_point long_ago = heard - std::chrono::seconds(60);

  // A heartbeat keeps a process whose last sample is old alive...
  EXPECT_FALSE(Silent(*plant, 3, long_ago, heard + kSilentLimit - milliseconds(100)));
  // ...until it, too, is older than the limit.
  EXPECT_TRUE(Silent(*plant, 3, long_ago, heard + kSilentLimit + milliseconds(100)));
  // A recent sample counts as much as a heartbeat.
  EXPECT_FALSE(Silent(*plant, 3, heard + std::chrono::seconds(10), heard + std::chrono::seconds(12)));
  // Never heard on the status topic: only the sample counts.
  EXPECT_FALSE(Silent(*plant, 4, heard, heard + kSilentLimit - milliseconds(100)));
  EXPECT_TRUE(Silent(*plant, 4, heard, heard + kSilentLimit + milliseconds(100)));
}

}  // namespace
}  // namespace runtime
}  // namespace swarm
