// When the leader publishes which steps (pure logic: no DDS, no clock).
// A virtual leader's trajectory is known in advance: on the plant's clock c
// it sends blocks of dds::kLeaderBlockSteps states until step
// c + dds::kLeaderMinLeadSteps is out (so the last block ends at most
// kLeaderLeadSteps beyond c, the agents' lockstep window for leader states).
// A following leader (a real vehicle's state) sends one step at a time, one
// step ahead of the clock, and in lockstep only once the real vehicle's
// sample of the previous step is there. Nothing beyond the horizon.
#pragma once

#include <cstdint>

namespace swarm::leader {

class LeadSchedule {
 public:
  LeadSchedule(uint64_t last_step, bool following, bool realtime);

  // The size of the block to publish now (0: nothing now), given the newest
  // clock step (-1: no clock yet) and, for a following leader, whether the
  // real vehicle's sample of the step before the next one has arrived.
  uint64_t NextBlock(long clock_step, bool have_previous_real) const;
  // The first block, published before the plant starts (step 0 on).
  uint64_t FirstBlock() const;
  // `steps` more steps were published.
  void Published(uint64_t steps);
  // Whether a swarm/clock sample can be the plant's, given the newest clock
  // step accepted so far (-1: none). Only the plant writes the clock, but
  // without DDS-Security anyone on the domain can, and one forged sample at
  // the horizon, or with final_step set, would end the leader early. In
  // lockstep the plant cannot pass what the leader has published (its
  // agents need the leader's state of a step to command it): a step beyond
  // published() is not the plant's. In real time the plant does not wait:
  // a clock may be ahead of the newest accepted one by the steps the plant
  // can have made since (elapsed_steps: the wall time since that clock
  // arrived, at the run's pace) plus kRealtimeClockJumpSteps, so a leader
  // that was stalled is not wedged. final_step only at the last step. A
  // forged sample that passes these (the next step, on time) cannot be told
  // from the plant's: only --secure stops it (docs/security.md).
  bool ClockPlausible(uint64_t step, bool final_step, long clock_step, uint64_t elapsed_steps = 0) const;
  static constexpr uint64_t kRealtimeClockJumpSteps = 100;

  uint64_t published() const { return published_; }  // the next step to publish
  uint64_t lead() const;  // how far beyond the clock the leader keeps published

 private:
  uint64_t Cap(uint64_t steps) const;  // at most the steps left to the horizon
  uint64_t last_step_;
  bool following_, realtime_;
  uint64_t published_ = 0;
};

}  // namespace swarm::leader
