// agents::StepAssembler: what one agent's control step has, from samples
// arriving in any order: duplicate, late (stale), future (too far ahead),
// beyond the horizon, not finite, after the end; the two phases of a step;
// real time skipping steps. Pure logic: inputs set directly, no DDS.
#include "agents/step_assembler.h"

#include <gtest/gtest.h>

namespace swarm::agents {
namespace {

using V = StepAssembler::Verdict;

core::Measurement State(double x) {
  core::Measurement m;
  m.p_m = core::Vec3(x, 0, -100);
  return m;
}
core::LeaderBroadcast Leader(double t) {
  core::LeaderBroadcast l;
  l.t_s = t;
  return l;
}
core::NeighbourMessage Error(double e) {
  core::NeighbourMessage m;
  m.error.e = core::Vec3::Constant(e);
  return m;
}
StepAssembler::Limits Lockstep(uint64_t last = 10) { return {last, 2, 24, false}; }

const core::NetworkSpec kPerfect;
constexpr double kT = 0.01;
std::vector<int> Slots(size_t n) {
  std::vector<int> v;
  for (size_t k = 0; k < n; ++k) v.push_back(static_cast<int>(k + 1));  // vehicle 0's neighbours 1..n
  return v;
}
StepAssembler Make(size_t neighbours, StepAssembler::Limits l, const core::NetworkSpec& net = kPerfect) {
  return StepAssembler(net, 0, Slots(neighbours), kT, l);
}

TEST(StepAssemblerTest, AStepIsReadyInTwoPhasesWhateverTheOrder) {
  // GIVEN an agent with two neighbours at step 0
  StepAssembler a = Make(2, Lockstep());
  // WHEN a neighbour's error comes first, THEN nothing is ready
  EXPECT_EQ(a.OfferNeighbour(1, 0, true, Error(2)), V::kAccepted);
  EXPECT_FALSE(a.Begin());
  EXPECT_EQ(a.state(), nullptr);
  // WHEN the leader and then the state come, THEN phase 1 is ready
  EXPECT_EQ(a.OfferLeader(0, true, Leader(0.0)), V::kAccepted);
  EXPECT_FALSE(a.Begin());
  EXPECT_TRUE(a.HasLeader());
  EXPECT_FALSE(a.HasState());
  EXPECT_EQ(a.OfferState(0, true, State(7)), V::kAccepted);
  ASSERT_TRUE(a.Begin());
  EXPECT_EQ(a.mode(), core::VehicleMode::kRunning);
  ASSERT_NE(a.state(), nullptr);
  EXPECT_EQ(a.state()->p_m.x(), 7);
  EXPECT_EQ(a.leader()->t_s, 0.0);
  EXPECT_EQ(a.leader_age_steps(), 0);
  // AND phase 2 waits for the other neighbour
  a.SetTrack(core::TrackResult{});
  EXPECT_FALSE(a.NeighboursReady());
  EXPECT_FALSE(a.HasNeighbour(0));
  EXPECT_EQ(a.OfferNeighbour(0, 0, true, Error(1)), V::kAccepted);
  ASSERT_TRUE(a.NeighboursReady());
  const std::vector<const core::ErrorTriple*> nb = a.Live();
  ASSERT_NE(nb[0], nullptr);
  ASSERT_NE(nb[1], nullptr);
  EXPECT_EQ(nb[0]->e.x(), 1);  // slot order, not arrival order
  EXPECT_EQ(nb[1]->e.x(), 2);
  a.Complete();
  EXPECT_EQ(a.current(), 1u);
  EXPECT_FALSE(a.Begin());
  EXPECT_EQ(a.state(), nullptr);
}

TEST(StepAssemblerTest, SamplesForLaterStepsWaitForTheirTurn) {
  StepAssembler a = Make(0, Lockstep());
  EXPECT_EQ(a.OfferState(1, true, State(1)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(1, true, Leader(0.01)), V::kAccepted);
  EXPECT_FALSE(a.Begin());  // step 0 is current
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(0, true, Leader(0.0)), V::kAccepted);
  ASSERT_TRUE(a.Begin());
  EXPECT_EQ(a.state()->p_m.x(), 0);
  a.SetTrack(core::TrackResult{});
  ASSERT_TRUE(a.NeighboursReady());
  a.Live();
  a.Complete();
  ASSERT_TRUE(a.Begin());  // step 1 had everything already
  EXPECT_EQ(a.state()->p_m.x(), 1);
}

TEST(StepAssemblerTest, DuplicateLateFutureForeignStepsAndNonFiniteAreRefused) {
  StepAssembler a = Make(1, Lockstep());
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  // Duplicate: the first one stays.
  EXPECT_EQ(a.OfferState(0, true, State(99)), V::kDuplicate);
  ASSERT_EQ(a.OfferLeader(0, true, Leader(0)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(0, true, Leader(5)), V::kDuplicate);
  ASSERT_TRUE(a.Begin());
  EXPECT_EQ(a.state()->p_m.x(), 0);
  EXPECT_EQ(a.leader()->t_s, 0);
  ASSERT_EQ(a.OfferNeighbour(0, 0, true, Error(1)), V::kAccepted);
  EXPECT_EQ(a.OfferNeighbour(0, 0, true, Error(9)), V::kDuplicate);
  // Not finite, whatever the step.
  EXPECT_EQ(a.OfferState(1, false, State(1)), V::kNotFinite);
  // Future: in lockstep a state or an error at most 2 steps ahead, a leader 24.
  EXPECT_EQ(a.OfferState(3, true, State(3)), V::kTooFarAhead);
  EXPECT_EQ(a.OfferNeighbour(0, 3, true, Error(3)), V::kTooFarAhead);
  EXPECT_EQ(a.OfferLeader(9, true, Leader(9)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(11, true, Leader(11)), V::kBeyondHorizon);  // last step 10
  a.SetTrack(core::TrackResult{});
  ASSERT_TRUE(a.NeighboursReady());
  a.Live();
  a.Complete();
  // Late: a step already completed.
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kStale);
  EXPECT_EQ(a.OfferNeighbour(0, 0, true, Error(0)), V::kStale);
}

TEST(StepAssemblerTest, NothingIsTakenAfterTheLastStep) {
  StepAssembler a = Make(0, Lockstep(/*last=*/1));
  for (uint64_t k = 0; k <= 1; ++k) {
    ASSERT_EQ(a.OfferState(k, true, State(k)), V::kAccepted);
    ASSERT_EQ(a.OfferLeader(k, true, Leader(k)), V::kAccepted);
    ASSERT_TRUE(a.Begin());
    a.SetTrack(core::TrackResult{});
    ASSERT_TRUE(a.NeighboursReady());
    a.Live();
    a.Complete();
  }
  EXPECT_TRUE(a.finished());
  EXPECT_EQ(a.OfferState(1, true, State(1)), V::kFinished);
  EXPECT_FALSE(a.Begin());
}

TEST(StepAssemblerTest, InRealTimeALaterStateMovesTheAgentOnAndDropsOlderSteps) {
  StepAssembler a = Make(1, {100, 2, 24, /*realtime=*/true});
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  ASSERT_EQ(a.OfferNeighbour(0, 0, true, Error(0)), V::kAccepted);
  // Far ahead is fine in real time (the agent may lag): no window.
  EXPECT_EQ(a.OfferLeader(50, true, Leader(0.5)), V::kAccepted);
  EXPECT_EQ(a.OfferNeighbour(0, 40, true, Error(4)), V::kAccepted);
  // The plant moved on to step 40 without this agent's steps 0..39.
  EXPECT_EQ(a.OfferState(40, true, State(40)), V::kAccepted);
  EXPECT_EQ(a.current(), 40u);
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kStale);
  EXPECT_FALSE(a.HasLeader());
  EXPECT_FALSE(a.Begin());
  EXPECT_EQ(a.OfferLeader(40, true, Leader(0.4)), V::kAccepted);
  ASSERT_TRUE(a.Begin());
  a.SetTrack(core::TrackResult{});
  ASSERT_TRUE(a.NeighboursReady());  // step 40's error was kept
  const auto live = a.Live();
  ASSERT_NE(live[0], nullptr);
  EXPECT_EQ(live[0]->e.x(), 4);
}

// Network: what a step waits for follows the links and the faults.
TEST(StepAssemblerTest, WithLatencyAStepUsesTheErrorSentThatManyStepsBefore) {
  // GIVEN a 30 ms link from the neighbour: its error of step s arrives at s + 3
  core::NetworkSpec net;
  net.link.latency_s = 0.03;
  StepAssembler a = Make(1, Lockstep(), net);
  for (uint64_t k = 0; k <= 5; ++k) {
    ASSERT_EQ(a.OfferState(k, true, State(k)), V::kAccepted);
    ASSERT_EQ(a.OfferLeader(k, true, Leader(k * kT)), V::kAccepted);
    ASSERT_TRUE(a.Begin());
    a.SetTrack(core::TrackResult{});
    // WHEN the neighbour's error of this step has not come, THEN the step
    // still goes on: nothing sent at k can arrive before k + 3
    EXPECT_TRUE(a.NeighboursReady()) << k;
    ASSERT_EQ(a.OfferNeighbour(0, k, true, Error(static_cast<double>(k))), V::kAccepted);
    const auto live = a.Live();
    if (k < 3) {
      EXPECT_EQ(live[0], nullptr) << k;  // nothing heard yet: the edge is out
    } else {
      ASSERT_NE(live[0], nullptr) << k;
      EXPECT_EQ(live[0]->e.x(), static_cast<double>(k - 3));
    }
    a.Complete();
  }
  EXPECT_EQ(a.delivered(), 6u + 3u);  // by step 5: 6 leader states, the errors sent at steps 0-2
}

TEST(StepAssemblerTest, AFailedNeighbourIsNotWaitedForAndItsEdgeDropsAfterTheAgeLimit) {
  core::NetworkSpec net;
  net.max_age_steps = 2;
  net.faults.push_back({core::Fault::Kind::kFail, /*a=*/1, -1, /*from=*/2, -1});  // neighbour (vehicle 1) fails at step 2
  StepAssembler a = Make(1, Lockstep(), net);
  for (uint64_t k = 0; k <= 6; ++k) {
    ASSERT_EQ(a.OfferState(k, true, State(k)), V::kAccepted);
    ASSERT_EQ(a.OfferLeader(k, true, Leader(k * kT)), V::kAccepted);
    ASSERT_TRUE(a.Begin());
    a.SetTrack(core::TrackResult{});
    if (k < 2) {
      EXPECT_FALSE(a.NeighboursReady());
      ASSERT_EQ(a.OfferNeighbour(0, k, true, Error(1)), V::kAccepted);
    }
    ASSERT_TRUE(a.NeighboursReady()) << k;  // from step 2 on it sends nothing, and nothing is awaited
    const auto live = a.Live();
    // Its step-1 error is used up to step 1 + 2, then the edge is dropped.
    EXPECT_EQ(live[0] != nullptr, k <= 3) << k;
    a.Complete();
  }
}

TEST(StepAssemblerTest, ARejoiningVehicleStartsAfreshAndAFrozenOneKeepsWhatItHeard) {
  core::NetworkSpec net;
  net.faults.push_back({core::Fault::Kind::kFail, 0, -1, 1, -1});
  net.faults.push_back({core::Fault::Kind::kRejoin, 0, -1, 3, -1});
  StepAssembler a = Make(0, Lockstep(), net);
  std::vector<core::VehicleMode> modes;
  std::vector<bool> restarts;
  for (uint64_t k = 0; k <= 4; ++k) {
    ASSERT_EQ(a.OfferState(k, true, State(k)), V::kAccepted);
    ASSERT_EQ(a.OfferLeader(k, true, Leader(k * kT)), V::kAccepted);
    ASSERT_TRUE(a.Begin());
    modes.push_back(a.mode());
    restarts.push_back(a.restarted());
    EXPECT_EQ(a.leader() != nullptr, a.mode() == core::VehicleMode::kRunning);
    ASSERT_TRUE(a.NeighboursReady());
    a.Live();
    a.Complete();
  }
  using M = core::VehicleMode;
  EXPECT_EQ(modes, (std::vector<M>{M::kRunning, M::kFailed, M::kFailed, M::kRunning, M::kRunning}));
  EXPECT_EQ(restarts, (std::vector<bool>{false, false, false, true, false}));
}

TEST(StepAssemblerTest, InRealTimeARejoinInSkippedStepsStillStartsANewController) {
  core::NetworkSpec net;
  net.faults.push_back({core::Fault::Kind::kFail, 0, -1, 1, -1});
  net.faults.push_back({core::Fault::Kind::kRejoin, 0, -1, 3, -1});
  StepAssembler a = Make(0, {100, 2, 24, /*realtime=*/true}, net);
  for (uint64_t k = 0; k <= 6; ++k) ASSERT_EQ(a.OfferLeader(k, true, Leader(k * kT)), V::kAccepted);
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  ASSERT_TRUE(a.Begin());
  EXPECT_FALSE(a.TakeRestart());
  ASSERT_TRUE(a.NeighboursReady());
  a.Live();
  a.Complete();
  // The plant moves on to step 5: steps 1-4, the rejoin at 3 among them, are skipped.
  ASSERT_EQ(a.OfferState(5, true, State(5)), V::kAccepted);
  ASSERT_TRUE(a.Begin());
  EXPECT_EQ(a.current(), 5u);
  EXPECT_EQ(a.mode(), core::VehicleMode::kRunning);
  EXPECT_TRUE(a.TakeRestart());   // once
  EXPECT_FALSE(a.TakeRestart());
}

TEST(StepAssemblerTest, AnErrorFromANeighbourThatDoesNotControlIsDroppedAndCounted) {
  core::NetworkSpec net;
  net.faults.push_back({core::Fault::Kind::kFreeze, 1, -1, 0, 2});  // the neighbour is frozen at steps 0, 1
  StepAssembler a = Make(1, Lockstep(), net);
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  ASSERT_EQ(a.OfferLeader(0, true, Leader(0)), V::kAccepted);
  ASSERT_EQ(a.OfferNeighbour(0, 0, true, Error(5)), V::kAccepted);  // kept until its step comes up
  ASSERT_TRUE(a.Begin());
  a.SetTrack(core::TrackResult{});
  ASSERT_TRUE(a.NeighboursReady());
  EXPECT_EQ(a.refused_later(), 1u);
  EXPECT_EQ(a.Live()[0], nullptr);
}

TEST(StepAssemblerDeathTest, MisuseIsAnInvariantViolation) {
  StepAssembler a = Make(1, Lockstep());
  EXPECT_DEATH(a.Complete(), "");                             // not begun
  EXPECT_DEATH(a.OfferNeighbour(1, 0, true, Error(0)), "");   // no such slot
  EXPECT_DEATH(a.SetTrack(core::TrackResult{}), "");          // phase 1 not ready
}

}  // namespace
}  // namespace swarm::agents
