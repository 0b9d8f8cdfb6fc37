// The inputs of one agent's control steps, assembled from samples that
// arrive in any order, from any thread, early or late: per step its own
// plant state, the leader's state and each graph neighbour's tracking error.
// Pure logic (core types only; no DDS, no clock, no lock): AgentApp feeds it
// under its own lock and asks what the current step has.
//
// Step k is worked in two phases (agents/agent_app.h): once its state and
// leader state are there, the agent tracks (its own error, which it sends);
// once every neighbour's error is there too, it computes the command and
// Complete() moves on to k + 1.
//
// A sample is refused (and the caller counts it) when it is not finite, for
// a step already completed (stale), for a step beyond the horizon, for a
// step too far ahead of the current one (in lockstep nothing legitimate is
// more than `state_ahead`, or `leader_ahead` for leader states, beyond it),
// when it repeats what the step already has (duplicate), or once the last
// step is done. In real time the agent may lag behind the plant: any step
// up to the horizon is kept, and a state for a later step than the current
// one moves the agent on to it, dropping the older steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/agent.h"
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

  StepAssembler(size_t neighbours, Limits limits);

  Verdict OfferState(uint64_t step, bool finite, const core::Measurement& m);
  Verdict OfferLeader(uint64_t step, bool finite, const core::LeaderBroadcast& l);
  // `slot` < neighbours (the caller maps ids to slots and refuses others).
  Verdict OfferNeighbour(size_t slot, uint64_t step, bool finite, const core::ErrorTriple& e);

  uint64_t current() const { return current_; }
  bool finished() const { return finished_; }
  // What the current step has so far (for messages).
  bool HasState() const;
  bool HasLeader() const;
  // Phase 1 of the current step: its state and leader state, or null until
  // both are there.
  const core::Measurement* state() const;
  const core::LeaderBroadcast* leader() const;
  // Phase 2: the agent's own tracking result, once set, and the neighbours'.
  void SetTrack(const core::TrackResult& track);
  const core::TrackResult* track() const;
  bool HasNeighbour(size_t slot) const;
  bool HasAllNeighbours() const;
  std::vector<core::ErrorTriple> Neighbours() const;  // in slot order; all must be there
  // The current step is done: on to the next one, or finished after the last.
  void Complete();

 private:
  struct Pending {
    std::optional<core::Measurement> state;
    std::optional<core::LeaderBroadcast> leader;
    std::vector<std::optional<core::ErrorTriple>> neighbours;
    std::optional<core::TrackResult> track;
  };
  Verdict Check(uint64_t step, bool finite, uint64_t ahead) const;
  Pending& At(uint64_t step);
  const Pending* Current() const;

  size_t neighbours_;
  Limits limits_;
  uint64_t current_ = 0;
  bool finished_ = false;
  std::map<uint64_t, Pending> pending_;
};

}  // namespace swarm::agents
