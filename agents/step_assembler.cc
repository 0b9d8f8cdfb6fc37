#include "agents/step_assembler.h"

#include "core/types.h"

namespace swarm::agents {

StepAssembler::StepAssembler(size_t neighbours, Limits limits) : neighbours_(neighbours), limits_(limits) {}

StepAssembler::Verdict StepAssembler::Check(uint64_t step, bool finite, uint64_t ahead) const {
  if (finished_) return Verdict::kFinished;
  if (!finite) return Verdict::kNotFinite;
  if (step < current_) return Verdict::kStale;
  if (step > limits_.last_step) return Verdict::kBeyondHorizon;
  if (!limits_.realtime && step > current_ + ahead) return Verdict::kTooFarAhead;
  return Verdict::kAccepted;
}

StepAssembler::Pending& StepAssembler::At(uint64_t step) {
  Pending& p = pending_[step];
  if (p.neighbours.size() != neighbours_) p.neighbours.resize(neighbours_);
  return p;
}

const StepAssembler::Pending* StepAssembler::Current() const {
  const auto it = pending_.find(current_);
  return it == pending_.end() ? nullptr : &it->second;
}

StepAssembler::Verdict StepAssembler::OfferState(uint64_t step, bool finite, const core::Measurement& m) {
  const Verdict v = Check(step, finite, limits_.state_ahead);
  if (v != Verdict::kAccepted) return v;
  if (const auto it = pending_.find(step); it != pending_.end() && it->second.state) return Verdict::kDuplicate;
  if (limits_.realtime && step > current_) {
    // The plant moved on without this agent's steps before `step`: drop them.
    pending_.erase(pending_.begin(), pending_.lower_bound(step));
    current_ = step;
  }
  At(step).state = m;
  return Verdict::kAccepted;
}

StepAssembler::Verdict StepAssembler::OfferLeader(uint64_t step, bool finite, const core::LeaderBroadcast& l) {
  const Verdict v = Check(step, finite, limits_.leader_ahead);
  if (v != Verdict::kAccepted) return v;
  if (const auto it = pending_.find(step); it != pending_.end() && it->second.leader) return Verdict::kDuplicate;
  At(step).leader = l;
  return Verdict::kAccepted;
}

StepAssembler::Verdict StepAssembler::OfferNeighbour(size_t slot, uint64_t step, bool finite,
                                                     const core::ErrorTriple& e) {
  SWARM_ASSERT(slot < neighbours_);
  const Verdict v = Check(step, finite, limits_.state_ahead);
  if (v != Verdict::kAccepted) return v;
  if (const auto it = pending_.find(step); it != pending_.end() && it->second.neighbours[slot]) {
    return Verdict::kDuplicate;
  }
  At(step).neighbours[slot] = e;
  return Verdict::kAccepted;
}

bool StepAssembler::HasState() const {
  const Pending* p = Current();
  return p != nullptr && p->state.has_value();
}

bool StepAssembler::HasLeader() const {
  const Pending* p = Current();
  return p != nullptr && p->leader.has_value();
}

const core::Measurement* StepAssembler::state() const {
  const Pending* p = Current();
  return p != nullptr && p->state && p->leader ? &*p->state : nullptr;
}

const core::LeaderBroadcast* StepAssembler::leader() const {
  const Pending* p = Current();
  return p != nullptr && p->state && p->leader ? &*p->leader : nullptr;
}

void StepAssembler::SetTrack(const core::TrackResult& track) {
  SWARM_ASSERT(state() != nullptr);
  At(current_).track = track;
}

const core::TrackResult* StepAssembler::track() const {
  const Pending* p = Current();
  return p != nullptr && p->track ? &*p->track : nullptr;
}

bool StepAssembler::HasNeighbour(size_t slot) const {
  const Pending* p = Current();
  return p != nullptr && slot < p->neighbours.size() && p->neighbours[slot].has_value();
}

bool StepAssembler::HasAllNeighbours() const {
  for (size_t k = 0; k < neighbours_; ++k) {
    if (!HasNeighbour(k)) return false;
  }
  return true;
}

std::vector<core::ErrorTriple> StepAssembler::Neighbours() const {
  SWARM_ASSERT(HasAllNeighbours());
  const Pending* p = Current();
  std::vector<core::ErrorTriple> out;
  out.reserve(neighbours_);
  for (const auto& e : p->neighbours) out.push_back(*e);
  return out;
}

void StepAssembler::Complete() {
  SWARM_ASSERT(track() != nullptr && HasAllNeighbours());
  pending_.erase(current_);
  if (current_ >= limits_.last_step) {
    finished_ = true;
    pending_.clear();
    return;
  }
  ++current_;
}

}  // namespace swarm::agents
