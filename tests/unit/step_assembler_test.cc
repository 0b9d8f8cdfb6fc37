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
core::ErrorTriple Error(double e) {
  core::ErrorTriple t;
  t.e = core::Vec3::Constant(e);
  return t;
}
StepAssembler::Limits Lockstep(uint64_t last = 10) { return {last, 2, 24, false}; }

TEST(StepAssemblerTest, AStepIsReadyInTwoPhasesWhateverTheOrder) {
  // GIVEN an agent with two neighbours at step 0
  StepAssembler a(2, Lockstep());
  // WHEN a neighbour's error comes first, THEN nothing is ready
  EXPECT_EQ(a.OfferNeighbour(1, 0, true, Error(2)), V::kAccepted);
  EXPECT_EQ(a.state(), nullptr);
  // WHEN the leader and then the state come, THEN phase 1 is ready
  EXPECT_EQ(a.OfferLeader(0, true, Leader(0.0)), V::kAccepted);
  EXPECT_EQ(a.state(), nullptr);
  EXPECT_TRUE(a.HasLeader());
  EXPECT_FALSE(a.HasState());
  EXPECT_EQ(a.OfferState(0, true, State(7)), V::kAccepted);
  ASSERT_NE(a.state(), nullptr);
  EXPECT_EQ(a.state()->p_m.x(), 7);
  EXPECT_EQ(a.leader()->t_s, 0.0);
  // AND phase 2 waits for the other neighbour
  a.SetTrack(core::TrackResult{});
  EXPECT_FALSE(a.HasAllNeighbours());
  EXPECT_TRUE(a.HasNeighbour(1));
  EXPECT_FALSE(a.HasNeighbour(0));
  EXPECT_EQ(a.OfferNeighbour(0, 0, true, Error(1)), V::kAccepted);
  ASSERT_TRUE(a.HasAllNeighbours());
  const std::vector<core::ErrorTriple> nb = a.Neighbours();
  EXPECT_EQ(nb[0].e.x(), 1);  // slot order, not arrival order
  EXPECT_EQ(nb[1].e.x(), 2);
  a.Complete();
  EXPECT_EQ(a.current(), 1u);
  EXPECT_EQ(a.state(), nullptr);
}

TEST(StepAssemblerTest, SamplesForLaterStepsWaitForTheirTurn) {
  StepAssembler a(0, Lockstep());
  EXPECT_EQ(a.OfferState(1, true, State(1)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(1, true, Leader(0.01)), V::kAccepted);
  EXPECT_EQ(a.state(), nullptr);  // step 0 is current
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(0, true, Leader(0.0)), V::kAccepted);
  ASSERT_NE(a.state(), nullptr);
  EXPECT_EQ(a.state()->p_m.x(), 0);
  a.SetTrack(core::TrackResult{});
  a.Complete();
  ASSERT_NE(a.state(), nullptr);  // step 1 had everything already
  EXPECT_EQ(a.state()->p_m.x(), 1);
}

TEST(StepAssemblerTest, DuplicateLateFutureForeignStepsAndNonFiniteAreRefused) {
  StepAssembler a(1, Lockstep());
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  // Duplicate: the first one stays.
  EXPECT_EQ(a.OfferState(0, true, State(99)), V::kDuplicate);
  ASSERT_EQ(a.OfferLeader(0, true, Leader(0)), V::kAccepted);
  EXPECT_EQ(a.OfferLeader(0, true, Leader(5)), V::kDuplicate);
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
  a.Complete();
  // Late: a step already completed.
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kStale);
  EXPECT_EQ(a.OfferNeighbour(0, 0, true, Error(0)), V::kStale);
}

TEST(StepAssemblerTest, NothingIsTakenAfterTheLastStep) {
  StepAssembler a(0, Lockstep(/*last=*/1));
  for (uint64_t k = 0; k <= 1; ++k) {
    ASSERT_EQ(a.OfferState(k, true, State(k)), V::kAccepted);
    ASSERT_EQ(a.OfferLeader(k, true, Leader(k)), V::kAccepted);
    a.SetTrack(core::TrackResult{});
    a.Complete();
  }
  EXPECT_TRUE(a.finished());
  EXPECT_EQ(a.OfferState(1, true, State(1)), V::kFinished);
  EXPECT_EQ(a.state(), nullptr);
}

TEST(StepAssemblerTest, InRealTimeALaterStateMovesTheAgentOnAndDropsOlderSteps) {
  StepAssembler a(1, {100, 2, 24, /*realtime=*/true});
  ASSERT_EQ(a.OfferState(0, true, State(0)), V::kAccepted);
  ASSERT_EQ(a.OfferNeighbour(0, 0, true, Error(0)), V::kAccepted);
  // Far ahead is fine in real time (the agent may lag): no window.
  EXPECT_EQ(a.OfferLeader(50, true, Leader(0.5)), V::kAccepted);
  EXPECT_EQ(a.OfferNeighbour(0, 40, true, Error(4)), V::kAccepted);
  // The plant moved on to step 40 without this agent's steps 0..39.
  EXPECT_EQ(a.OfferState(40, true, State(40)), V::kAccepted);
  EXPECT_EQ(a.current(), 40u);
  EXPECT_EQ(a.OfferState(0, true, State(0)), V::kStale);
  EXPECT_TRUE(a.HasNeighbour(0));  // step 40's error was kept
  EXPECT_FALSE(a.HasLeader());
}

TEST(StepAssemblerDeathTest, MisuseIsAnInvariantViolation) {
  StepAssembler a(1, Lockstep());
  EXPECT_DEATH(a.Complete(), "");                             // nothing tracked yet
  EXPECT_DEATH(a.OfferNeighbour(1, 0, true, Error(0)), "");   // no such slot
  EXPECT_DEATH(a.SetTrack(core::TrackResult{}), "");          // phase 1 not ready
}

}  // namespace
}  // namespace swarm::agents
