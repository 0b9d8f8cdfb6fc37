// Which command of a step the plant flies, from samples that arrive in any
// order: per vehicle at most one command per step, for the current step
// only, finite and with a load factor >= 0; everything else is refused and
// counted (rejected: wrong id, future step, duplicate, NaN/Inf, negative
// load factor; late: an earlier step, in real time a command that came
// after the plant moved on). A refused command of the current step still
// counts as that vehicle's command for it: the previous inputs stay held
// (a NaN command is answered, not waited for). Pure logic (core types only;
// no DDS, no clock, no lock): PlantApp feeds it under its own lock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/nldi.h"

namespace swarm::plant {

class CommandGate {
 public:
  enum class Verdict { kFlown, kHeld, kLate, kRejected };

  // `vehicles` vehicles, each starting with `initial` inputs (trim).
  explicit CommandGate(const std::vector<core::AircraftInputs>& initial);

  // Gates are closed before Open() and after Close(): every sample then
  // counts as rejected (or late, for an earlier step).
  void Open() { open_ = true; }
  void Close() { open_ = false; }

  // A command sample on vehicle `index`'s topic: its id (1-based vehicle
  // id), its step, whether every field is finite, the inputs it carries and
  // whether it says the vehicle does not control at the step (holds: its
  // inputs stay). A vehicle that controls must send inputs, one that does
  // not must hold (Expect()): anything else (and NaN/Inf, a negative load
  // factor) is rejected and counted, and does not answer the step yet: a
  // valid command that follows is flown (the invalid one may be anyone's on
  // the domain), and SettleInvalid() makes it the answer, inputs held, when
  // none does (its agent is broken).
  Verdict Offer(size_t index, uint32_t id, uint64_t step, bool finite, const core::AircraftInputs& inputs,
                bool holds = false);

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
  // Whether an invalid command of the open step waits for settling.
  bool invalid_pending() const { return invalid_pending_ > 0; }
  // Every vehicle whose only commands of the open step were invalid now
  // answers it with its previous inputs held. True if any did.
  bool SettleInvalid();
  // On to step `next` (> step()): every vehicle unanswered again; the held
  // inputs stay. In real time, the vehicles that did not answer step() are
  // counted as missed by the caller (answered()). Call Expect() after it.
  void Advance(uint64_t next);

  const core::AircraftInputs& inputs(size_t index) const { return inputs_[index]; }
  uint64_t rejected(size_t index) const { return rejected_[index]; }
  uint64_t late(size_t index) const { return late_[index]; }

 private:
  bool open_ = false;
  uint64_t step_ = 0;
  size_t answered_ = 0;
  std::vector<core::AircraftInputs> inputs_;
  std::vector<char> have_;
  std::vector<char> invalid_;  // an invalid command of the open step came, no answer yet
  size_t invalid_pending_ = 0;
  std::vector<char> expected_;
  std::vector<uint64_t> rejected_, late_;
};

}  // namespace swarm::plant
