// monitor::RowAssembler: the rows of timeseries.csv from per-vehicle
// telemetry arriving in batches: complete rows in step order; duplicate,
// stale, foreign, non-finite and beyond-horizon records refused; a row that
// can no longer complete (real time skipped a step) is final and counted.
#include "monitor/row_assembler.h"

#include <gtest/gtest.h>

namespace swarm::monitor {
namespace {

using V = RowAssembler::Verdict;
const core::NetworkSpec kPerfect;

engine::VehicleSample Sample(double e) {
  engine::VehicleSample v{};
  v.e_m = core::Vec3::Constant(e);
  return v;
}

TEST(RowAssemblerTest, CompleteRowsComeOutInStepOrderWhateverTheArrival) {
  RowAssembler rows(2, /*last_step=*/3, kPerfect, 0.01);
  // Vehicle 2's batch of steps 0-2 comes first: nothing is complete.
  for (uint64_t k = 0; k <= 2; ++k) ASSERT_EQ(rows.Offer(1, 2, k, true, 0.01 * k, Sample(20 + k)), V::kAccepted);
  EXPECT_TRUE(rows.TakeFinal().empty());
  // Vehicle 1's steps 0-1: rows 0 and 1 are.
  for (uint64_t k = 0; k <= 1; ++k) ASSERT_EQ(rows.Offer(0, 1, k, true, 0.01 * k, Sample(10 + k)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].step, 0);
  EXPECT_EQ(out[1].step, 1);
  EXPECT_EQ(out[1].t_s, 0.01);
  EXPECT_EQ(out[1].vehicles[0].e_m.x(), 11);
  EXPECT_EQ(out[1].vehicles[1].e_m.x(), 21);
  EXPECT_EQ(rows.next(), 2u);
  EXPECT_FALSE(rows.done());
  EXPECT_EQ(rows.incomplete(), 0u);
}

TEST(RowAssemblerTest, RefusedRecordsAndWhy) {
  RowAssembler rows(2, 3, kPerfect, 0.01);
  EXPECT_EQ(rows.Offer(0, 2, 0, true, 0, Sample(0)), V::kUnknownId);  // vehicle 2's id on vehicle 1's topic
  EXPECT_EQ(rows.Offer(0, 1, 0, false, 0, Sample(0)), V::kNotFinite);
  EXPECT_EQ(rows.Offer(0, 1, 4, true, 0, Sample(0)), V::kBeyondHorizon);
  ASSERT_EQ(rows.Offer(0, 1, 0, true, 0, Sample(1)), V::kAccepted);
  EXPECT_EQ(rows.Offer(0, 1, 0, true, 0, Sample(2)), V::kDuplicate);
  ASSERT_EQ(rows.Offer(1, 2, 0, true, 0, Sample(3)), V::kAccepted);
  ASSERT_EQ(rows.TakeFinal().size(), 1u);
  EXPECT_EQ(rows.Offer(1, 2, 0, true, 0, Sample(3)), V::kStale);  // row 0 is done
  EXPECT_EQ(rows.received(0), 1u);
  EXPECT_STREQ(RowAssembler::Why(V::kDuplicate), "duplicate");
  EXPECT_STREQ(RowAssembler::Why(V::kStale), "stale");
  EXPECT_EQ(RowAssembler::Why(V::kAccepted), nullptr);
}

TEST(RowAssemblerTest, ARowThatCanNoLongerCompleteIsFinalAndCounted) {
  // Real time: vehicle 1 skipped step 1 (its next record is step 2), and
  // nobody sent step 3 at all.
  RowAssembler rows(2, 4, kPerfect, 0.01);
  for (uint64_t k : {0, 1, 2, 4}) ASSERT_EQ(rows.Offer(1, 2, k, true, k, Sample(k)), V::kAccepted);
  for (uint64_t k : {0, 2, 4}) ASSERT_EQ(rows.Offer(0, 1, k, true, k, Sample(k)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 3u);  // steps 0, 2, 4
  EXPECT_EQ(out[1].step, 2);
  EXPECT_EQ(out[2].step, 4);
  EXPECT_EQ(rows.incomplete(), 2u);  // step 1 (half there) and step 3 (nothing)
  EXPECT_EQ(rows.missing(0), 2u);    // vehicle 1 lacks steps 1 and 3
  EXPECT_EQ(rows.missing(1), 1u);    // vehicle 2 lacks step 3
  EXPECT_TRUE(rows.done());
}

TEST(RowAssemblerTest, ARowLackingAVehicleThatMaySendItLaterWaits) {
  RowAssembler rows(2, 4, kPerfect, 0.01);
  ASSERT_EQ(rows.Offer(1, 2, 0, true, 0, Sample(0)), V::kAccepted);
  ASSERT_EQ(rows.Offer(1, 2, 1, true, 1, Sample(1)), V::kAccepted);
  // Vehicle 1 has sent nothing yet: row 0 may still complete.
  EXPECT_TRUE(rows.TakeFinal().empty());
  EXPECT_EQ(rows.incomplete(), 0u);
  EXPECT_EQ(rows.next(), 0u);
}

TEST(RowAssemblerTest, ARowWaitsOnlyForTheVehiclesThatControlAndMarksTheOthersInactive) {
  // GIVEN vehicle 2 failing at step 1 and rejoining at step 3
  core::NetworkSpec net;
  net.faults.push_back({core::Fault::Kind::kFail, 1, -1, 1, -1});
  net.faults.push_back({core::Fault::Kind::kRejoin, 1, -1, 3, -1});
  RowAssembler rows(2, 3, net, 0.01);
  ASSERT_EQ(rows.Offer(1, 2, 0, true, 0.0, Sample(20)), V::kAccepted);
  // WHEN it sends for a step it does not control at, THEN that is refused
  EXPECT_EQ(rows.Offer(1, 2, 1, true, 0.01, Sample(21)), V::kNotControlling);
  EXPECT_STREQ(RowAssembler::Why(V::kNotControlling), "not controlling at that step");
  // WHEN vehicle 1 sends steps 0-2, THEN rows 0-2 are complete, 1 and 2 with vehicle 2 inactive
  for (uint64_t k = 0; k <= 2; ++k) ASSERT_EQ(rows.Offer(0, 1, k, true, 0.01 * k, Sample(10 + k)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_FALSE(engine::IsInactive(out[0].vehicles[1]));
  EXPECT_TRUE(engine::IsInactive(out[1].vehicles[1]));
  EXPECT_TRUE(engine::IsInactive(out[2].vehicles[1]));
  EXPECT_EQ(out[2].links[1].mode, static_cast<uint8_t>(core::VehicleMode::kFailed));
  EXPECT_EQ(out[2].links[0].mode, 0);
  // AND row 3 waits for it again
  ASSERT_EQ(rows.Offer(0, 1, 3, true, 0.03, Sample(13)), V::kAccepted);
  EXPECT_TRUE(rows.TakeFinal().empty());
  ASSERT_EQ(rows.Offer(1, 2, 3, true, 0.03, Sample(23)), V::kAccepted);
  EXPECT_EQ(rows.TakeFinal().size(), 1u);
  EXPECT_TRUE(rows.done());
  EXPECT_EQ(rows.incomplete(), 0u);
}

TEST(RowAssemblerTest, AStepAtWhichNobodyControlsIsARowOfInactiveSamples) {
  core::NetworkSpec net;
  net.faults.push_back({core::Fault::Kind::kFreeze, 0, -1, 1, 3});
  RowAssembler rows(1, 3, net, 0.01);
  ASSERT_EQ(rows.Offer(0, 1, 0, true, 0.0, Sample(1)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 3u);  // steps 0, 1, 2: 1 and 2 frozen
  EXPECT_EQ(out[2].t_s, 0.02);
  EXPECT_EQ(out[2].links[0].mode, static_cast<uint8_t>(core::VehicleMode::kFrozen));
}

// Vehicle 1 sends every step through `last`; vehicle 2 only step 0 (its
// agent then dies, freezes or restarts).
void SilentAfterStep0(RowAssembler& rows, uint64_t last) {
  for (uint64_t k = 0; k <= last; ++k) ASSERT_EQ(rows.Offer(0, 1, k, true, 0.01 * k, Sample(k)), V::kAccepted);
  ASSERT_EQ(rows.Offer(1, 2, 0, true, 0.0, Sample(20)), V::kAccepted);
}

TEST(RowAssemblerTest, ALossSeenInTheStatesMarksTheRowsFromTheLastTelemetryAndEndsWhenTheyAreBack) {
  // Real time: vehicle 2's agent sent step 0 and died; the plant's states
  // say it lost at step 3 and back at step 5.
  RowAssembler rows(2, 6, kPerfect, 0.01);
  ASSERT_NO_FATAL_FAILURE(SilentAfterStep0(rows, 6));
  for (uint64_t k = 0; k <= 4; ++k) rows.PlantSays(1, k, /*lost=*/k >= 3, /*losses=*/k >= 3 ? 1 : 0);
  rows.PlantSays(1, 5, false, 1);
  for (uint64_t k = 5; k <= 6; ++k) ASSERT_EQ(rows.Offer(1, 2, k, true, 0.01 * k, Sample(20 + k)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 7u);
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(out[k].links[1].mode, static_cast<uint8_t>(core::VehicleMode::kLost)) << k;
  EXPECT_EQ(out[5].vehicles[1].e_m.x(), 25);
  EXPECT_EQ(rows.incomplete(), 0u);
  ASSERT_EQ(rows.losses().size(), 1u);
  EXPECT_EQ(rows.losses()[0].from, 1u);
  EXPECT_EQ(rows.losses()[0].back, 5);
}

TEST(RowAssemblerTest, ALossThatBeganAndEndedBetweenTwoStatesIsSeenInTheirCount) {
  // The plant counted vehicle 2 lost and had it back before its next state
  // (a restart within one step of its loss limit): the states never say
  // lost, only the count does. The rows since its last telemetry are its
  // loss, not incomplete, and the loss is reported.
  RowAssembler rows(2, 6, kPerfect, 0.01);
  ASSERT_NO_FATAL_FAILURE(SilentAfterStep0(rows, 6));
  for (uint64_t k = 0; k <= 3; ++k) rows.PlantSays(1, k, false, 0);
  rows.PlantSays(1, 4, false, 1);
  for (uint64_t k = 4; k <= 6; ++k) ASSERT_EQ(rows.Offer(1, 2, k, true, 0.01 * k, Sample(20 + k)), V::kAccepted);
  const std::vector<engine::StepRecord> out = rows.TakeFinal();
  ASSERT_EQ(out.size(), 7u);
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(out[k].links[1].mode, static_cast<uint8_t>(core::VehicleMode::kLost)) << k;
  EXPECT_EQ(out[4].vehicles[1].e_m.x(), 24);
  EXPECT_EQ(rows.incomplete(), 0u);
  ASSERT_EQ(rows.losses().size(), 1u);
  EXPECT_EQ(rows.losses()[0].from, 1u);
  EXPECT_EQ(rows.losses()[0].back, 4);
  // Two more between the same two states (back, lost again, back): two losses.
  rows.PlantSays(1, 5, false, 3);
  EXPECT_EQ(rows.losses().size(), 3u);
  // One that ended while another began: the open one is the second.
  RowAssembler again(1, 6, kPerfect, 0.01);
  again.PlantSays(0, 0, true, 1);
  again.PlantSays(0, 1, true, 2);
  ASSERT_EQ(again.losses().size(), 2u);
  EXPECT_EQ(again.losses()[0].back, 1);
  EXPECT_EQ(again.losses()[1].back, -1);
  EXPECT_FALSE(again.Expected(2, 0));
}

TEST(RowAssemblerTest, ALossLearntAfterItsRowsWereFinalLeavesThemIncompleteAndIsStillNamed) {
  // The restarted agent's telemetry came before the plant's states that
  // count the loss: rows 1-3 were final without vehicle 2 (incomplete); the
  // loss is named from the plant's step, and no later row is marked lost.
  RowAssembler rows(2, 8, kPerfect, 0.01);
  ASSERT_NO_FATAL_FAILURE(SilentAfterStep0(rows, 8));
  for (uint64_t k = 4; k <= 6; ++k) ASSERT_EQ(rows.Offer(1, 2, k, true, 0.01 * k, Sample(20 + k)), V::kAccepted);
  EXPECT_EQ(rows.TakeFinal().size(), 4u);  // 0, 4, 5, 6
  EXPECT_EQ(rows.incomplete(), 3u);
  rows.PlantSays(1, 4, false, 1);
  ASSERT_EQ(rows.losses().size(), 1u);
  EXPECT_EQ(rows.losses()[0].from, 4u);
  EXPECT_EQ(rows.losses()[0].back, 4);
  EXPECT_TRUE(rows.Expected(7, 1));
  for (uint64_t k = 7; k <= 8; ++k) ASSERT_EQ(rows.Offer(1, 2, k, true, 0.01 * k, Sample(20 + k)), V::kAccepted);
  EXPECT_EQ(rows.TakeFinal().size(), 2u);
  EXPECT_TRUE(rows.done());
}

}  // namespace
}  // namespace swarm::monitor
