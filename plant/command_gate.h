// Which command of a step the plant flies, from samples that arrive in any
// order: per vehicle at most one command per step, for the current step
// only, finite and with a load factor >= 0; everything else is refused and
// counted (rejected: wrong id, future step, duplicate, NaN/Inf, negative
// load factor; late: an earlier step, in real time a command that came
// after the plant moved on). An invalid command of the current step answers
// it (previous inputs held) only when it comes from the vehicle's own
// agent's writer (see Offer). Pure logic (core types only; no DDS, no clock,
// no lock): PlantApp feeds it under its own lock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/actuators.h"
#include "core/nldi.h"

namespace swarm::plant {

class CommandGate {
 public:
  enum class Verdict { kFlown, kHeld, kSettled, kLate, kRejected };

  // `vehicles` vehicles, each starting with `initial` inputs (trim). A
  // flown command is flown within the actuator limits (core/actuators.h,
  // from the inputs flown the step before, control period `period_s`): an
  // agent's own command is already, so only an agent without the limits
  // (or a broken one) is cut, and counted (limited()).
  explicit CommandGate(const std::vector<core::AircraftInputs>& initial, const core::ActuatorLimits& limits = {},
                       double period_s = 0.0);

  // Gates are closed before Open() and after Close(): every sample then
  // counts as rejected (or late, for an earlier step).
  void Open() { open_ = true; }
  void Close() { open_ = false; }

  // A command sample on vehicle `index`'s topic: its id (1-based vehicle
  // id), its step, whether every field is finite, the inputs it carries,
  // whether it says the vehicle does not control at the step (holds: its
  // inputs stay), and whether it came from the writer whose command answered
  // this vehicle's last answered step (its own agent, as far as the plant
  // can tell without DDS-Security). A vehicle that controls must send
  // inputs, one that does not must hold (Expect()): anything else (and
  // NaN/Inf, a negative load factor) is rejected and counted. From any
  // other writer it does not answer the step: it may be anyone's on the
  // domain, and a valid command that follows is flown (kRejected). From its
  // own agent's writer it is that agent's answer, and a broken one: the step
  // is answered with the previous inputs held (kSettled). No timing decides
  // which: in lockstep the result never depends on when a sample came.
  Verdict Offer(size_t index, uint32_t id, uint64_t step, bool finite, const core::AircraftInputs& inputs,
                bool holds = false, bool own_writer = false);

  // Which vehicles control at the current step (core::FleetModes); the
  // others' inputs stay held (the failure policy, docs/network.md) and
  // their agents answer with a hold. All by default.
  void Expect(const std::vector<char>& controlling);
  bool expected(size_t index) const { return expected_[index] != 0; }

  // The current step and how many vehicles have answered it.
  uint64_t step() const { return step_; }
  size_t answered() const { return answered_; }
  bool all_answered() const { return answered_ == inputs_.size(); }
  bool answered(size_t index) const { return have_[index] != 0; }
  // Whether vehicle `index` is unanswered at the open step with only
  // invalid commands so far (for the plant's message at the step timeout).
  bool only_invalid(size_t index) const { return invalid_[index] != 0 && !have_[index]; }
  // On to step `next` (> step()): every vehicle unanswered again; the held
  // inputs stay. In real time, the vehicles that did not answer step() are
  // counted as missed by the caller (answered()). Call Expect() after it.
  void Advance(uint64_t next);

  const core::AircraftInputs& inputs(size_t index) const { return inputs_[index]; }
  uint64_t rejected(size_t index) const { return rejected_[index]; }
  uint64_t late(size_t index) const { return late_[index]; }
  uint64_t limited(size_t index) const { return limited_[index]; }  // flown commands the plant had to cut

 private:
  bool open_ = false;
  uint64_t step_ = 0;
  size_t answered_ = 0;
  std::vector<core::AircraftInputs> inputs_;
  std::vector<char> have_;
  std::vector<char> invalid_;  // an invalid command of the open step came
  std::vector<char> expected_;
  std::vector<uint64_t> rejected_, late_, limited_;
  core::ActuatorLimits limits_;
  double period_s_;
};

}  // namespace swarm::plant
