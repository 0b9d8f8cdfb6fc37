// runtime::StatusBoard: heartbeats from a thread of its own, runtime::Silent
// and Gone (how a process that died without a goodbye, or whose host is cut
// off, is told from one that only waits), the identity every process
// announces (run id, scenario hash, version) and what it refuses.
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "runtime/lifecycle.h"
#include "runtime/process.h"
#include "tests/dds/dds_test_util.h"

namespace swarm {
namespace runtime {
namespace {

using dds::test::LoopbackConfig;
using dds::test::WaitUntil;
using std::chrono::milliseconds;

Identity Id(const std::string& run, const std::string& hash = "00112233445566ff", const std::string& version = "1.0") {
  return Identity{run, hash, "paper.pbtxt", version, "0123456789abcdef", "1-5", {}};
}

// Agent `id`'s status board and the plant's, on two participants; the plant
// has heard the agent.
struct StatusBoardTest : ::testing::Test {
  void Start(uint32_t id, Identity agent_id = Id("run-a"), Identity plant_id = Id("run-a")) {
    agent.emplace(agent_side, id, Role::kAgent, agent_id);
    plant.emplace(plant_side, kPlantStatusId, Role::kPlant, plant_id);
    agent->Publish(RunState::kReady);
  }
  void StartHeard(uint32_t id) {
    Start(id);
    ASSERT_TRUE(WaitUntil([&] { return plant->Seen(id, RunState::kReady); }, milliseconds(10000)));
  }
  dds::Participant agent_side{LoopbackConfig("agent")};
  dds::Participant plant_side{LoopbackConfig("plant")};
  std::optional<StatusBoard> agent, plant;
};

TEST_F(StatusBoardTest, HeartbeatsArriveEveryPeriodWithoutBeingAskedFor) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(7));
  // GIVEN a process that publishes nothing more, WHEN two periods pass,
  // THEN its last status has been heard anew at least once, still "ready".
  const Clock::time_point first = *plant->LastHeard(7);
  ASSERT_TRUE(WaitUntil([&] { return *plant->LastHeard(7) > first; }, kBeatPeriod * 3));
  EXPECT_TRUE(plant->Seen(7, RunState::kReady));
  EXPECT_FALSE(plant->Seen(7, RunState::kRunning));
  EXPECT_EQ(plant->OtherFailure(), "");
  EXPECT_EQ(plant->Trouble(), "");
}

TEST_F(StatusBoardTest, SilentCountsFromTheLatestOfSampleAndHeartbeat) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(3));
  const Clock::time_point heard = *plant->LastHeard(3);
  const Clock::time_point long_ago = heard - std::chrono::seconds(60);

  // A heartbeat keeps a process whose last sample is old alive...
  EXPECT_FALSE(Silent(*plant, 3, long_ago, heard + kSilentLimit - milliseconds(100)));
  // ...until it, too, is older than the limit.
  EXPECT_TRUE(Silent(*plant, 3, long_ago, heard + plant->DeafSince(heard) + kSilentLimit + milliseconds(100)));
  // A recent sample counts as much as a heartbeat.
  EXPECT_FALSE(Silent(*plant, 3, heard + std::chrono::seconds(10), heard + std::chrono::seconds(12)));
  // Never heard on the status topic: only the sample counts.
  EXPECT_FALSE(Silent(*plant, 4, heard, heard + kSilentLimit - milliseconds(100)));
  EXPECT_TRUE(Silent(*plant, 4, heard, heard + plant->DeafSince(heard) + kSilentLimit + milliseconds(100)));
}

TEST_F(StatusBoardTest, AWatchedProcessThatStopsBeatingIsGoneAfterTheLimit) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(5));
  plant->Watch({5, kLeaderStatusId});
  // Alive and beating: not gone; the leader was never heard: not gone either
  // (start-up waits have their own timeout).
  EXPECT_EQ(plant->Gone(Clock::now()), "");
  EXPECT_EQ(plant->Gone(Clock::now() + kSilentLimit - milliseconds(500)), "");
  // WHEN it dies without a goodbye (its board destroyed: no more beats),
  // THEN it is named once it has been silent for the limit.
  agent.reset();
  const Clock::time_point last = *plant->LastHeard(5);
  // (plus any time the plant itself was deaf since: a loaded host, StatusBoard::DeafSince)
  EXPECT_EQ(plant->Gone(last + kSilentLimit - milliseconds(100)), "");
  EXPECT_EQ(plant->Gone(last + plant->DeafSince(last) + kSilentLimit + milliseconds(100)), "agent 5");
  ASSERT_TRUE(WaitUntil([&] { return !plant->Trouble().empty(); }, kSilentLimit + std::chrono::seconds(2)));
  EXPECT_NE(plant->Trouble().find("agent 5 is gone"), std::string::npos) << plant->Trouble();
  // AND a process of several controllers is named as they are, in the plural
  SetAgentGroupNames({{5, "agents 5-9"}});
  EXPECT_NE(plant->Trouble().find("agents 5-9 are gone"), std::string::npos) << plant->Trouble();
  SetAgentGroupNames({});
}

TEST_F(StatusBoardTest, TheTimeAProcessWasFrozenItselfIsNotCountedAgainstOthers) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(5));
  plant->Watch({5});
  agent.reset();  // agent 5 beats no more
  const Clock::time_point last = *plant->LastHeard(5);
  const Clock::duration base = plant->DeafSince(last);  // zero unless this host stalled the plant meanwhile
  // GIVEN the plant's own beat thread, asleep from 1 s after agent 5's last
  // status and due 1 s later, woke only 4 s after that (the plant was frozen
  // at some moment of that sleep and heard nothing)...
  const Clock::time_point slept = last + std::chrono::seconds(1);
  const Clock::time_point woke = slept + kBeatPeriod + std::chrono::seconds(4);
  plant->Woke(slept, slept + kBeatPeriod, woke);
  // ...THEN its whole sleep (5 s) is given back: when in it the freeze began is unknown.
  const Clock::duration sleep = woke - slept;
  EXPECT_EQ(plant->DeafSince(last), base + sleep);
  EXPECT_EQ(plant->DeafSince(woke - std::chrono::seconds(1)), std::chrono::seconds(1)) << "only the part after `since`";
  EXPECT_EQ(plant->DeafSince(woke), Clock::duration::zero()) << "a stall before `since` does not count";
  // AND agent 5's silence counts those 5 s out: 1 s at `woke` + 1 s...
  EXPECT_EQ(plant->Gone(woke + std::chrono::seconds(1)), "");
  EXPECT_FALSE(Silent(*plant, 5, last, woke + std::chrono::seconds(1)));
  // ...and it is named once it has been silent for the limit of the plant's
  // own awake time: 8 s + 100 ms after its last status.
  const Clock::time_point named = last + base + sleep + kSilentLimit + milliseconds(100);
  EXPECT_EQ(plant->Gone(named), "agent 5");
  EXPECT_TRUE(Silent(*plant, 5, last, named));
  // A wake less than kOwnStallSlack late is no stall.
  plant->Woke(woke, woke + kBeatPeriod, woke + kBeatPeriod + kOwnStallSlack - milliseconds(10));
  EXPECT_EQ(plant->DeafSince(last), base + sleep);
}

TEST_F(StatusBoardTest, AProcessThatSaidDoneMayLeave) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(2));
  plant->Watch({2});
  agent->Publish(RunState::kDone);
  ASSERT_TRUE(WaitUntil([&] { return plant->Seen(2, RunState::kDone); }, milliseconds(5000)));
  agent.reset();
  EXPECT_EQ(plant->Gone(Clock::now() + std::chrono::seconds(60)), "");
}

// GIVEN a process done with its own work whose status board has never heard
// the monitor (its reader never matched the monitor's writer: seen across
// hosts under DDS-Security) WHEN it waits for the monitor's "done" THEN it
// fails once the limit has passed, saying so, instead of waiting for ever.
TEST_F(StatusBoardTest, AwaitMonitorFailsWhenTheMonitorWasNeverHeard) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(4));
  plant->Watch({kMonitorStatusId});
  const Clock::time_point start = Clock::now();
  try {
    AwaitMonitor(*plant, milliseconds(600));
    FAIL() << "AwaitMonitor returned without a monitor";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("plant: never heard from the monitor in 600 ms"), std::string::npos)
        << e.what();
  }
  EXPECT_GE(Clock::now() - start, milliseconds(600));
  EXPECT_LT(Clock::now() - start, milliseconds(5000));
}

TEST_F(StatusBoardTest, AwaitMonitorReturnsWhenTheMonitorIsDone) {
  dds::Participant monitor_side{LoopbackConfig("monitor")};
  StatusBoard monitor(monitor_side, kMonitorStatusId, Role::kMonitor, Id("run-a"));
  StatusBoard leader(plant_side, kLeaderStatusId, Role::kLeader, Id("run-a"));
  leader.Watch({kMonitorStatusId});
  monitor.Publish(RunState::kDone);
  EXPECT_NO_THROW(AwaitMonitor(leader, milliseconds(10000)));
}

// GIVEN a process that counts what it rejects WHEN its count grows THEN its
// next heartbeat carries it, and another process reads it with RejectedBy
// (the monitor puts the leader's into summary.json).
TEST_F(StatusBoardTest, TheRejectedCountTravelsWithTheHeartbeat) {
  std::atomic<uint64_t> rejected{0};
  ASSERT_NO_FATAL_FAILURE(StartHeard(6));
  agent->SetRejectedCount([&] { return rejected.load(); });
  EXPECT_EQ(plant->RejectedBy(6), 0u);
  EXPECT_EQ(plant->RejectedBy(9), 0u);  // never heard
  rejected = 42;
  EXPECT_TRUE(WaitUntil([&] { return plant->RejectedBy(6) == 42; }, kBeatPeriod * 3)) << plant->RejectedBy(6);
}

TEST_F(StatusBoardTest, AnotherScenarioIsRefusedNamingBothHashes) {
  ASSERT_NO_FATAL_FAILURE(Start(4, Id("run-a", "aaaaaaaaaaaaaaaa"), Id("run-a", "bbbbbbbbbbbbbbbb")));
  ASSERT_TRUE(WaitUntil([&] { return !plant->Mismatch().empty() && !agent->Mismatch().empty(); }, milliseconds(10000)));
  for (const std::string& m : {plant->Mismatch(), agent->Mismatch()}) {
    EXPECT_NE(m.find("scenario mismatch"), std::string::npos) << m;
    EXPECT_NE(m.find("aaaaaaaaaaaaaaaa"), std::string::npos) << m;
    EXPECT_NE(m.find("bbbbbbbbbbbbbbbb"), std::string::npos) << m;
    EXPECT_NE(m.find("agent 4"), std::string::npos) << m;
    EXPECT_NE(m.find("plant"), std::string::npos) << m;
  }
  EXPECT_NE(plant->Trouble().find("plant: scenario mismatch"), std::string::npos) << plant->Trouble();
  EXPECT_EQ(plant->Agreeing(), std::vector<uint32_t>{kPlantStatusId});
}

TEST_F(StatusBoardTest, AnotherVersionIsRefused) {
  ASSERT_NO_FATAL_FAILURE(Start(4, Id("run-a", "aaaaaaaaaaaaaaaa", "0.1.0"), Id("run-a", "aaaaaaaaaaaaaaaa", "0.2.0")));
  ASSERT_TRUE(WaitUntil([&] { return !plant->Mismatch().empty(); }, milliseconds(10000)));
  EXPECT_NE(plant->Mismatch().find("software version mismatch"), std::string::npos) << plant->Mismatch();
}

TEST_F(StatusBoardTest, TheSameScenarioAgrees) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(1));
  EXPECT_EQ(plant->Mismatch(), "");
  EXPECT_EQ(plant->Agreeing(), (std::vector<uint32_t>{1, kPlantStatusId}));
}

TEST_F(StatusBoardTest, AStatusOfAnotherRunIsRejectedAndCounted) {
  // Same domain, same (default) partition, another run id: the data
  // partition keeps real runs apart; this is the board's own check.
  ASSERT_NO_FATAL_FAILURE(Start(6, Id("run-b"), Id("run-a")));
  ASSERT_TRUE(WaitUntil([&] { return plant->foreign() > 0; }, milliseconds(10000)));
  EXPECT_FALSE(plant->LastHeard(6).has_value());
  EXPECT_EQ(plant->Mismatch(), "");
}

TEST_F(StatusBoardTest, ARelayIsPassedOnAsItsCauseNeverNested) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(3));
  dds::Participant third_side{LoopbackConfig("leader")};
  StatusBoard leader(third_side, kLeaderStatusId, Role::kLeader, Id("run-a"));
  // GIVEN only the leader's relay of agent 3's failure has arrived
  leader.Publish(RunState::kFailed, "stopping: agent 3 failed: agent 3: boom");
  ASSERT_TRUE(WaitUntil([&] { return !plant->OtherFailure().empty(); }, milliseconds(10000)));
  // THEN the cause is passed on, not "leader failed: stopping: ..."
  EXPECT_EQ(plant->OtherFailure(), "agent 3 failed: agent 3: boom");
  EXPECT_EQ(plant->Trouble(), "stopping: agent 3 failed: agent 3: boom");
}

TEST_F(StatusBoardTest, AProcessesOwnFailureIsNamedBeforeOneThatOnlyStops) {
  ASSERT_NO_FATAL_FAILURE(StartHeard(3));
  dds::Participant third_side{LoopbackConfig("leader")};
  StatusBoard leader(third_side, kLeaderStatusId, Role::kLeader, Id("run-a"));
  leader.Publish(RunState::kFailed, "stopping: monitor failed: monitor: first");
  ASSERT_TRUE(WaitUntil([&] { return !plant->OtherFailure().empty(); }, milliseconds(10000)));
  agent->Publish(RunState::kFailed, "agent 3: boom");
  ASSERT_TRUE(WaitUntil([&] { return plant->OtherFailure().rfind("agent 3 failed", 0) == 0; }, milliseconds(10000)))
      << plant->OtherFailure();
  EXPECT_EQ(plant->OtherFailure(), "agent 3 failed: agent 3: boom");
}

}  // namespace
}  // namespace runtime
}  // namespace swarm
