#include "plant/command_gate.h"

#include <algorithm>

#include "core/types.h"

namespace swarm::plant {

CommandGate::CommandGate(const std::vector<core::AircraftInputs>& initial, const core::ActuatorLimits& limits,
                         double period_s)
    : inputs_(initial),
      have_(initial.size(), 0),
      invalid_(initial.size(), 0),
      expected_(initial.size(), 1),
      rejected_(initial.size(), 0),
      late_(initial.size(), 0),
      limited_(initial.size(), 0),
      limits_(limits),
      period_s_(period_s) {
  SWARM_ASSERT(!limits_.enabled || period_s_ > 0.0);
}

void CommandGate::Expect(const std::vector<char>& controlling) {
  SWARM_ASSERT(controlling.size() == expected_.size() && answered_ == 0);
  expected_ = controlling;
}

CommandGate::Verdict CommandGate::Offer(size_t index, uint32_t id, uint64_t step, bool finite,
                                        const core::AircraftInputs& inputs, bool holds, bool own_writer) {
  SWARM_ASSERT(index < inputs_.size());
  if (id != index + 1) {
    ++rejected_[index];  // not this vehicle's command (unknown id on its topic)
    return Verdict::kRejected;
  }
  if (!open_ || step != step_) {
    // Stale (an earlier step; in real time: late) or from the future: never used.
    if (step < step_) {
      ++late_[index];
      return Verdict::kLate;
    }
    ++rejected_[index];
    return Verdict::kRejected;
  }
  if (have_[index]) {
    ++rejected_[index];  // duplicate
    return Verdict::kRejected;
  }
  // A command that cannot be this vehicle's answer (a hold from one that
  // controls, inputs from one that does not, NaN/Inf, a negative load
  // factor) is rejected. Had any such command answered, anyone who sent one
  // first (a participant without DDS-Security on the domain) would have had
  // the real command refused as a duplicate and the vehicle's inputs held:
  // only the vehicle's own agent's one answers (its agent is broken), and
  // from anyone else the plant goes on waiting for a valid one (in lockstep
  // it fails at the step timeout if none comes).
  if (holds != !expected_[index] || (!holds && (!finite || !(inputs.load_factor >= 0.0)))) {
    ++rejected_[index];
    invalid_[index] = 1;
    if (!own_writer) return Verdict::kRejected;
    have_[index] = 1;
    ++answered_;
    return Verdict::kSettled;
  }
  have_[index] = 1;
  ++answered_;
  if (holds) return Verdict::kHeld;  // a vehicle that does not control: its inputs stay
  const core::LimitedInputs l = core::LimitInputs(limits_, inputs, inputs_[index], period_s_);
  if (l.saturated != 0) ++limited_[index];
  inputs_[index] = l.applied;
  return Verdict::kFlown;
}

void CommandGate::Advance(uint64_t next) {
  SWARM_ASSERT(next > step_);
  step_ = next;
  std::fill(have_.begin(), have_.end(), 0);
  std::fill(invalid_.begin(), invalid_.end(), 0);
  answered_ = 0;
}

}  // namespace swarm::plant
