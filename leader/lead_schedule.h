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

  uint64_t published() const { return published_; }  // the next step to publish
  uint64_t lead() const;  // how far beyond the clock the leader keeps published

 private:
  uint64_t Cap(uint64_t steps) const;  // at most the steps left to the horizon
  uint64_t last_step_;
  bool following_, realtime_;
  uint64_t published_ = 0;
};

}  // namespace swarm::leader
