#include "agents/step_assembler.h"

#include <algorithm>

#include "core/types.h"

namespace swarm::agents {

namespace {

// The entry of a step that must be there.
template <class T>
const T& At(const StepMap<T>& m, uint64_t step) {
  const T* v = m.find(step);
  SWARM_ASSERT(v != nullptr);
  return *v;
}

}  // namespace

StepAssembler::StepAssembler(const core::NetworkSpec& net, int index, const std::vector<int>& neighbours,
                             double period_s, Limits limits)
    : net_(net),
      period_(period_s),
      neighbours_(neighbours),
      limits_(limits),
      feed_(net, index, period_s),
      links_(net, index, neighbours, period_s),
      mode_step_(neighbours.size(), -1),
      mode_cache_(neighbours.size(), core::VehicleMode::kRunning),
      errors_(neighbours.size()),
      waived_(neighbours.size(), 0) {
  for (int j : neighbours_) neighbour_modes_.emplace_back(net, j, period_s);
}

StepAssembler::Verdict StepAssembler::Check(uint64_t step, bool finite, uint64_t ahead) const {
  if (finished_) return Verdict::kFinished;
  if (!finite) return Verdict::kNotFinite;
  if (step > limits_.last_step) return Verdict::kBeyondHorizon;
  if (!limits_.realtime && step > current_ + ahead) return Verdict::kTooFarAhead;
  return Verdict::kAccepted;
}

StepAssembler::Verdict StepAssembler::OfferState(uint64_t step, bool finite, const core::Measurement& m) {
  const Verdict v = Check(step, finite, limits_.state_ahead);
  if (v != Verdict::kAccepted) return v;
  if (step < current_ || (step == current_ && begun_)) return Verdict::kStale;
  if (!states_.emplace(step, m)) return Verdict::kDuplicate;
  if (limits_.realtime && step > current_) SkipTo(step);  // the plant moved on without this agent's steps
  return Verdict::kAccepted;
}

StepAssembler::Verdict StepAssembler::OfferLeader(uint64_t step, bool finite, const core::LeaderBroadcast& l) {
  const Verdict v = Check(step, finite, limits_.leader_ahead);
  if (v != Verdict::kAccepted) return v;
  if (static_cast<long>(step) < feed_.next_offer() || !leaders_.emplace(step, l)) return Verdict::kDuplicate;
  OfferLeaders();
  return Verdict::kAccepted;
}

StepAssembler::Verdict StepAssembler::OfferNeighbour(size_t slot, uint64_t step, bool finite,
                                                     const core::NeighbourMessage& m) {
  SWARM_ASSERT(slot < neighbours_.size());
  const Verdict v = Check(step, finite, limits_.state_ahead);
  if (v != Verdict::kAccepted) return v;
  if (static_cast<long>(step) < links_.next_offer(slot)) return Verdict::kStale;
  if (!errors_[slot].emplace(step, m)) return Verdict::kDuplicate;
  return Verdict::kAccepted;
}

void StepAssembler::OfferLeaders() {
  // In step order: each state's fate is drawn at its step (core::LeaderFeed).
  for (auto* e = leaders_.front(); e != nullptr && static_cast<long>(e->first) == feed_.next_offer();
       e = leaders_.front()) {
    const uint64_t s = e->first;
    feed_.Offer(static_cast<long>(s), &e->second);
    leaders_.erase(s);
  }
}

bool StepAssembler::Begin() {
  if (begun_) return true;
  if (finished_ || !states_.contains(current_)) return false;
  const long k = static_cast<long>(current_);
  if (feed_.next_offer() <= k - feed_.min_delay_steps()) return false;  // a leader state it may deliver is not here
  mode_ = feed_.StepOffered(k);
  restarted_ = feed_.restarted();
  restart_pending_ = restart_pending_ || restarted_;
  if (restarted_) links_.Restart(k);
  own_p_.set(current_, At(states_, current_).p_m);
  leader_.reset();
  if (mode_ == core::VehicleMode::kRunning) {
    leader_ = core::ExtrapolateLeader(feed_.newest()->value, k - feed_.newest()->sent, period_);
  }
  begun_ = true;
  return true;
}

const core::Measurement* StepAssembler::state() const {
  if (!begun_) return nullptr;
  return &At(states_, current_);
}

const core::LeaderBroadcast* StepAssembler::leader() const { return begun_ && leader_ ? &*leader_ : nullptr; }

int64_t StepAssembler::leader_age_steps() const {
  return begun_ && feed_.newest() != nullptr ? static_cast<int64_t>(current_) - feed_.newest()->sent : -1;
}

void StepAssembler::SetTrack(const core::TrackResult& track) {
  SWARM_ASSERT(begun_ && mode_ == core::VehicleMode::kRunning);
  track_ = track;
}

bool StepAssembler::OfferNeighbours(size_t slot) {
  const long k = static_cast<long>(current_);
  while (links_.next_offer(slot) <= k) {
    const long s = links_.next_offer(slot);
    if (mode_step_[slot] != s) {
      mode_cache_[slot] = neighbour_modes_[slot].Step(s, nullptr);  // in step order, once per step
      mode_step_[slot] = s;
    }
    const uint64_t us = static_cast<uint64_t>(s);
    const core::NeighbourMessage* m = errors_[slot].find(us);
    if (mode_cache_[slot] == core::VehicleMode::kRunning) {
      if (m == nullptr) {
        if (!(limits_.realtime && waived_[slot])) break;  // not here yet
        links_.Offer(slot, s, nullptr, At(own_p_, us));  // a silent neighbour: not waited for
        continue;
      }
      links_.Offer(slot, s, m, At(own_p_, us));
      errors_[slot].erase(us);
    } else {
      if (m != nullptr) {
        ++refused_later_;  // an error for a step its sender did not control at
        errors_[slot].erase(us);
      }
      links_.Offer(slot, s, nullptr, At(own_p_, us));
    }
  }
  return links_.next_offer(slot) > k - links_.min_delay_steps(slot);
}

bool StepAssembler::NeighboursReady() {
  if (!begun_) return false;
  bool ready = true;
  for (size_t slot = 0; slot < neighbours_.size(); ++slot) ready = OfferNeighbours(slot) && ready;
  return ready;
}

std::vector<const core::ErrorTriple*> StepAssembler::Live() {
  SWARM_ASSERT(begun_ && !live_taken_);
  live_taken_ = true;
  return links_.Live(static_cast<long>(current_));
}

void StepAssembler::Complete() {
  SWARM_ASSERT(begun_ && live_taken_);
  states_.erase(current_);
  // Own positions are kept while some link still has errors of theirs to offer.
  long oldest = static_cast<long>(current_) + 1;
  for (size_t slot = 0; slot < neighbours_.size(); ++slot) oldest = std::min(oldest, links_.next_offer(slot));
  own_p_.erase_before(static_cast<uint64_t>(std::max(oldest, 0L)));
  begun_ = false;
  live_taken_ = false;
  track_.reset();
  leader_.reset();
  if (current_ >= limits_.last_step) {
    finished_ = true;
    states_.clear();
    leaders_.clear();
    for (auto& e : errors_) e.clear();
    return;
  }
  ++current_;
}

void StepAssembler::SkipTo(uint64_t step) {
  // Real time only: the steps before `step` go through the links with what
  // had arrived for them (a missing leader state or error counts as not
  // sent), so that the links' draws stay in step order.
  while (current_ < step && !finished_) {
    const long k = static_cast<long>(current_);
    if (!begun_) {
      while (feed_.next_offer() <= k) {
        const uint64_t s = static_cast<uint64_t>(feed_.next_offer());
        if (const core::LeaderBroadcast* l = leaders_.find(s)) {
          feed_.Offer(static_cast<long>(s), l);
          leaders_.erase(s);
        } else {
          feed_.Offer(feed_.next_offer(), nullptr, /*sent=*/false);  // never came
        }
      }
      if (!states_.contains(current_)) states_.emplace(current_, At(states_, step));  // position for the range (a copy)
      Begin();
    }
    for (size_t slot = 0; slot < neighbours_.size(); ++slot) {
      while (links_.next_offer(slot) <= k) {
        const long s = links_.next_offer(slot);
        if (mode_step_[slot] != s) {
          mode_cache_[slot] = neighbour_modes_[slot].Step(s, nullptr);
          mode_step_[slot] = s;
        }
        const uint64_t us = static_cast<uint64_t>(s);
        const core::NeighbourMessage* m = errors_[slot].find(us);
        const bool sent = m != nullptr && mode_cache_[slot] == core::VehicleMode::kRunning;
        if (m != nullptr && !sent) ++refused_later_;  // from a neighbour that did not control then
        links_.Offer(slot, s, sent ? m : nullptr, At(own_p_, us));
        if (m != nullptr) errors_[slot].erase(us);
      }
    }
    if (!live_taken_) Live();
    Complete();
  }
}

void StepAssembler::Prefetch() const {
  // What Begin and NeighboursReady read first: the per-neighbour arrays
  // (their headers are in this object, in the cache by now), then the
  // entries behind them.
  core::PrefetchBytes(errors_.data(), errors_.size() * sizeof(errors_[0]));
  core::PrefetchBytes(mode_step_.data(), mode_step_.size() * sizeof(mode_step_[0]));
  core::PrefetchBytes(mode_cache_.data(), mode_cache_.size() * sizeof(mode_cache_[0]));
  core::PrefetchBytes(neighbour_modes_.data(), neighbour_modes_.size() * sizeof(neighbour_modes_[0]));
  links_.Prefetch();
  states_.Prefetch();
  own_p_.Prefetch();
  for (const auto& e : errors_) e.Prefetch();
}

bool StepAssembler::HasState() const { return begun_ || states_.contains(current_); }

bool StepAssembler::HasLeader() const {
  return begun_ || feed_.next_offer() > static_cast<long>(current_) - feed_.min_delay_steps();
}

bool StepAssembler::HasNeighbour(size_t slot) const {
  return links_.next_offer(slot) > static_cast<long>(current_) - links_.min_delay_steps(slot);
}

}  // namespace swarm::agents
