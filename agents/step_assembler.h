// The inputs of one agent's control steps, assembled from samples that
// arrive in any order, from any thread, early or late: per step its own
// plant state, the leader's states and each graph neighbour's tracking
// errors, passed through the scenario's simulated links (core/network.h)
// exactly as the in-process engine passes them. Pure logic (core types
// only; no DDS, no clock, no lock): AgentApp feeds it under its own lock and
// asks what the current step has.
//
// Step k is worked in two phases (agents/agent_app.h):
// 1. Begin(): once its own state k is there and the leader's link has every
//    state it may deliver by k (all of them through k - the link's least
//    delay), the faults and the link say the vehicle's mode at k; a running
//    vehicle tracks (its own error, which it sends).
// 2. NeighboursReady(): once every neighbour's link has every error it may
//    deliver by k (a neighbour that did not control at a step sent none:
//    core::FleetModes says which), Live() gives the errors to couple, null
//    for a dropped edge; Complete() moves on to k + 1.
// With perfect links (the paper) that is: state k, leader k and every
// neighbour's error k.
//
// A sample is refused (and the caller counts it) when it is not finite, for
// a step already used (stale), for a step beyond the horizon, for a step
// too far ahead of the current one (in lockstep nothing legitimate is more
// than `state_ahead`, or `leader_ahead` for leader states, beyond it), when
// it repeats what is already there (duplicate), or once the last step is
// done. An error from a neighbour for a step it did not control is dropped
// when its step comes up, and counted (refused_later()). In real time the
// agent may lag behind the plant: any step up to the horizon is kept, and a
// state for a later step moves the agent on to it; the skipped steps go
// through the links with what had arrived for them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "agents/step_map.h"
#include "core/agent.h"
#include "core/network.h"
#include "core/plant.h"

namespace swarm::agents {

class StepAssembler {
 public:
  struct Limits {
    uint64_t last_step = 0;     // the horizon's step index
    uint64_t state_ahead = 2;   // lockstep: a state or a neighbour's error at most this far ahead
    uint64_t leader_ahead = 2;  // lockstep: a leader state at most this far ahead
    bool realtime = false;
  };
  enum class Verdict { kAccepted, kNotFinite, kStale, kTooFarAhead, kBeyondHorizon, kDuplicate, kFinished };

  // Vehicle `index` with `neighbours` (indices, Agent::neighbour_indices()
  // order) of a scenario with `net` and control period `period_s`; `net`
  // must outlive this.
  StepAssembler(const core::NetworkSpec& net, int index, const std::vector<int>& neighbours, double period_s,
                Limits limits);

  Verdict OfferState(uint64_t step, bool finite, const core::Measurement& m);
  Verdict OfferLeader(uint64_t step, bool finite, const core::LeaderBroadcast& l);
  // `slot` < neighbours (the caller maps ids to slots and refuses others).
  Verdict OfferNeighbour(size_t slot, uint64_t step, bool finite, const core::NeighbourMessage& m);

  uint64_t current() const { return current_; }
  bool finished() const { return finished_; }

  // Phase 1 of the current step; true once it has begun. Then mode(),
  // restarted() (a rejoin at this step: a new controller), state() and, for
  // a running vehicle, leader() (the newest delivered leader state,
  // extrapolated to this step).
  bool Begin();
  core::VehicleMode mode() const { return mode_; }
  bool restarted() const { return restarted_; }
  // True once after a rejoin, at its step or (real time) at the first step
  // worked after it: the caller starts a new controller.
  bool TakeRestart() {
    const bool r = restart_pending_;
    restart_pending_ = false;
    return r;
  }
  const core::Measurement* state() const;
  const core::LeaderBroadcast* leader() const;
  int64_t leader_age_steps() const;  // running: steps since the leader state in use was sent
  void SetTrack(const core::TrackResult& track);
  const core::TrackResult* track() const { return track_ ? &*track_ : nullptr; }

  // Phase 2, after Begin(): true once every link has what it may deliver by
  // the current step. Live() then gives the errors to couple (null: the
  // edge is dropped), once per step.
  bool NeighboursReady();
  std::vector<const core::ErrorTriple*> Live();
  // The current step is done: on to the next one, or finished after the last.
  void Complete();

  // Real time: a neighbour silent too long is not waited for (its errors
  // that have not come count as not sent) until it is heard again.
  void Waive(size_t slot, bool waived) { waived_[slot] = waived ? 1 : 0; }
  bool waived(size_t slot) const { return waived_[slot] != 0; }

  // A hint to the memory: this assembler's per-neighbour data is read soon.
  void Prefetch() const;

  // What the current step still waits for (for messages).
  bool HasState() const;
  bool HasLeader() const;
  bool HasNeighbour(size_t slot) const;

  // Incoming messages so far, leader's included (core/network.h).
  // As of the current step's Live(): the same whenever the samples came.
  uint64_t delivered() const { return feed_.counts().delivered + links_.counts().delivered; }
  uint64_t lost() const { return feed_.counts().lost + links_.counts().lost; }
  uint64_t late() const { return feed_.counts().late + links_.counts().late; }
  uint64_t refused_later() const { return refused_later_; }

 private:
  Verdict Check(uint64_t step, bool finite, uint64_t ahead) const;
  void OfferLeaders();                 // the leader states that can go to the feed, in order
  bool OfferNeighbours(size_t slot);   // the slot's errors that can go, in order; true if ready
  void SkipTo(uint64_t step);          // real time: through the steps before `step`

  const core::NetworkSpec& net_;
  double period_;
  std::vector<int> neighbours_;
  Limits limits_;
  uint64_t current_ = 0;
  bool finished_ = false;
  core::LeaderFeed feed_;
  core::NeighbourLinks links_;
  std::vector<core::LeaderModeFeed> neighbour_modes_;  // per slot: whether it controls at a step
  std::vector<long> mode_step_;                    // per slot: the step of mode_cache_
  std::vector<core::VehicleMode> mode_cache_;
  // By step (agents/step_map.h: no allocation per sample).
  StepMap<core::Measurement> states_;
  StepMap<core::LeaderBroadcast> leaders_;  // received, not yet offered to feed_
  std::vector<StepMap<core::NeighbourMessage>> errors_;  // per slot: received, not yet offered
  StepMap<core::Vec3> own_p_;  // own positions of the steps still to offer errors of
  std::vector<char> waived_;              // per slot: real time, not waited for
  bool begun_ = false;
  core::VehicleMode mode_ = core::VehicleMode::kRunning;
  bool restarted_ = false;
  bool restart_pending_ = false;
  std::optional<core::LeaderBroadcast> leader_;
  std::optional<core::TrackResult> track_;
  bool live_taken_ = false;
  uint64_t refused_later_ = 0;
};

}  // namespace swarm::agents
