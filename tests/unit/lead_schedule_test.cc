// leader::LeadSchedule: the leader's blocks against the plant's clock: a
// virtual leader stays at least kLeaderMinLeadSteps and at most
// kLeaderLeadSteps (the agents' window) ahead; a following leader one step,
// in lockstep only after the real vehicle's sample; never past the horizon.
#include "leader/lead_schedule.h"

#include <algorithm>
#include <cstdint>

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

// GIVEN a lockstep leader that has published steps 0..15 WHEN clock samples
// arrive THEN the plant's own (up to the first unpublished step, final_step
// only at the horizon) are accepted, and a forged one beyond what the plant
// can have reached, past the horizon, or that ends the run early is refused.
TEST(LeadScheduleTest, AClockBeyondWhatThePlantCanHaveReachedIsRefused) {
  LeadSchedule s(100, false, /*realtime=*/false);
  s.Published(s.FirstBlock());
  ASSERT_EQ(s.published(), kLeaderBlockSteps);
  EXPECT_TRUE(s.ClockPlausible(0, false, -1));
  EXPECT_TRUE(s.ClockPlausible(kLeaderBlockSteps, false, 3));
  EXPECT_FALSE(s.ClockPlausible(kLeaderBlockSteps + 1, false, 3));
  EXPECT_FALSE(s.ClockPlausible(100, true, 3));   // the horizon, long before the plant can be there
  EXPECT_FALSE(s.ClockPlausible(5, true, 3));     // final_step before the last step
  EXPECT_FALSE(s.ClockPlausible(101, false, 3));  // past the horizon
  EXPECT_FALSE(s.ClockPlausible(UINT64_MAX, false, 3));
  // At the end, the plant's last sample is accepted.
  OnClock(s, 99);
  EXPECT_TRUE(s.ClockPlausible(100, true, 99));
}

// GIVEN a real-time leader WHEN the clock jumps THEN up to
// kRealtimeClockJumpSteps ahead of the newest accepted step is accepted (the
// plant does not wait), further is refused.
TEST(LeadScheduleTest, ARealTimeClockMayJumpOnlySoFar) {
  LeadSchedule s(10000, false, /*realtime=*/true);
  s.Published(s.FirstBlock());
  const uint64_t jump = LeadSchedule::kRealtimeClockJumpSteps;
  EXPECT_TRUE(s.ClockPlausible(jump, false, -1));
  EXPECT_FALSE(s.ClockPlausible(jump + 1, false, -1));
  EXPECT_TRUE(s.ClockPlausible(500 + jump, false, 500));
  EXPECT_FALSE(s.ClockPlausible(501 + jump, false, 500));
  EXPECT_FALSE(s.ClockPlausible(600, true, 500));
  // A leader that was stalled: the plant went on at its pace meanwhile, so
  // the steps it can have made since the newest clock are allowed too (no
  // wedge), but no more.
  EXPECT_TRUE(s.ClockPlausible(500 + jump + 400, false, 500, /*elapsed_steps=*/400));
  EXPECT_FALSE(s.ClockPlausible(501 + jump + 400, false, 500, 400));
  EXPECT_TRUE(s.ClockPlausible(450, false, 500));  // older than the newest: harmless, not a jump
}

}  // namespace
}  // namespace swarm::leader
