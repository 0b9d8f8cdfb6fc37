#include "leader/lead_schedule.h"

#include <algorithm>

#include "dds/topics.h"

namespace swarm::leader {

LeadSchedule::LeadSchedule(uint64_t last_step, bool following, bool realtime)
    : last_step_(last_step), following_(following), realtime_(realtime) {}

uint64_t LeadSchedule::lead() const { return following_ ? 1 : dds::kLeaderMinLeadSteps; }

uint64_t LeadSchedule::Cap(uint64_t steps) const {
  if (published_ > last_step_) return 0;
  return std::min<uint64_t>(steps, last_step_ + 1 - published_);
}

uint64_t LeadSchedule::FirstBlock() const { return Cap(following_ ? 1 : dds::kLeaderBlockSteps); }

uint64_t LeadSchedule::NextBlock(long clock_step, bool have_previous_real) const {
  if (clock_step < 0 || published_ > static_cast<uint64_t>(clock_step) + lead()) return 0;
  if (!following_) return Cap(dds::kLeaderBlockSteps);
  if (!realtime_ && !have_previous_real) return 0;  // lockstep: wait for the real vehicle's sample
  return Cap(1);
}

void LeadSchedule::Published(uint64_t steps) { published_ += steps; }

bool LeadSchedule::ClockPlausible(uint64_t step, bool final_step, long clock_step, uint64_t elapsed_steps) const {
  if (step > last_step_ || (final_step && step != last_step_)) return false;
  if (!realtime_) return step <= published_;
  const uint64_t newest = clock_step < 0 ? 0 : static_cast<uint64_t>(clock_step);
  return step <= newest || step - newest <= kRealtimeClockJumpSteps + elapsed_steps;
}

}  // namespace swarm::leader
