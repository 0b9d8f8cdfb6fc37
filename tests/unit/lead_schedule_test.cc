// leader::LeadSchedule: the leader's blocks against the plant's clock: a
// virtual leader stays at least kLeaderMinLeadSteps and at most
// kLeaderLeadSteps (the agents' window) ahead; a following leader one step,
// in lockstep only after the real vehicle's sample; never past the horizon.
#include "leader/lead_schedule.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "dds/topics.h"

namespace swarm::leader {
namespace {

using dds::kLeaderBlockSteps;
using dds::kLeaderLeadSteps;
using dds::kLeaderMinLeadSteps;

// Publishes what is due on clock c, as LeaderApp::PublishDue does.
void OnClock(LeadSchedule& s, long c, bool have_real = true) {
  for (uint64_t n; (n = s.NextBlock(c, have_real)) != 0;) s.Published(n);
}

TEST(LeadScheduleTest, AVirtualLeaderStaysWithinTheAgentsWindowAheadOfTheClock) {
  // GIVEN the paper's 10001 steps; the first block goes out before the plant starts
  LeadSchedule s(10000, /*following=*/false, /*realtime=*/false);
  EXPECT_EQ(s.NextBlock(-1, true), 0u);  // no clock yet: nothing more
  s.Published(s.FirstBlock());
  EXPECT_EQ(s.published(), kLeaderBlockSteps);
  uint64_t farthest = 0, nearest = 1u << 30;
  for (long c = 0; c <= 10000; ++c) {
    OnClock(s, c);
    const uint64_t ahead = s.published() - 1 - static_cast<uint64_t>(c);  // the last state out, beyond the clock
    if (s.published() <= 10000) {  // before the horizon caps it
      farthest = std::max(farthest, ahead);
      nearest = std::min(nearest, ahead);
    }
  }
  // THEN it is always at least kLeaderMinLeadSteps ahead, at most kLeaderLeadSteps
  EXPECT_EQ(nearest, kLeaderMinLeadSteps);
  EXPECT_EQ(farthest, kLeaderLeadSteps);
  EXPECT_GE(kLeaderMinLeadSteps, 2u);  // leader k+1 is out before the plant reaches step k+1
  // AND it never goes past the horizon: exactly 10001 states in all
  EXPECT_EQ(s.published(), 10001u);
  EXPECT_EQ(s.NextBlock(10000, true), 0u);
}

TEST(LeadScheduleTest, BlocksAreCutAtTheHorizon) {
  LeadSchedule s(20, false, false);  // 21 steps: 16 + 5
  EXPECT_EQ(s.FirstBlock(), 16u);
  s.Published(s.FirstBlock());
  EXPECT_EQ(s.NextBlock(10, true), 5u);
  s.Published(5);
  EXPECT_EQ(s.NextBlock(20, true), 0u);
  LeadSchedule tiny(2, false, false);
  EXPECT_EQ(tiny.FirstBlock(), 3u);
}

TEST(LeadScheduleTest, AFollowingLeaderInLockstepWaitsForTheRealVehicle) {
  LeadSchedule s(100, /*following=*/true, /*realtime=*/false);
  EXPECT_EQ(s.FirstBlock(), 1u);
  s.Published(1);
  // Clock 0: step 1 is due, but only once the real vehicle's step-0 sample is there.
  EXPECT_EQ(s.NextBlock(0, /*have_previous_real=*/false), 0u);
  EXPECT_EQ(s.NextBlock(0, true), 1u);
  s.Published(1);
  // One step ahead of the clock, no more.
  EXPECT_EQ(s.NextBlock(0, true), 0u);
  EXPECT_EQ(s.NextBlock(1, true), 1u);
}

TEST(LeadScheduleTest, AFollowingLeaderInRealTimeDoesNotWait) {
  LeadSchedule s(100, true, /*realtime=*/true);
  s.Published(s.FirstBlock());
  EXPECT_EQ(s.NextBlock(0, /*have_previous_real=*/false), 1u);
}

}  // namespace
}  // namespace swarm::leader
