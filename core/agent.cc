#include "core/agent.h"

namespace swarm::core {

LeaderBroadcast MakeBroadcast(const LeaderState& s, FrameType frame) {
  LeaderBroadcast b;
  b.t_s = s.t_s;
  b.k = s.k;
  b.chi_rad = s.chi_rad;
  b.gamma_rad = s.gamma_rad;
  b.frame = Frame(frame, s);
  return b;
}

Agent::Agent(Clearance clearance, double lambda, std::vector<NeighbourError> neighbour_weights,
             std::vector<int> neighbour_indices, std::shared_ptr<const Controller> controller,
             ActuatorLimits limits, double period_s)
    : clearance_(std::move(clearance)),
      lambda_(lambda),
      neighbours_(std::move(neighbour_weights)),
      neighbour_indices_(std::move(neighbour_indices)),
      controller_(std::move(controller)),
      limits_(limits),
      period_s_(period_s) {
  SWARM_ASSERT(neighbours_.size() == neighbour_indices_.size());
  SWARM_ASSERT(controller_ != nullptr);
  SWARM_ASSERT(!limits_.enabled || period_s_ > 0.0);
}

TrackResult Agent::Track(const Measurement& own, const LeaderBroadcast& leader) const {
  TrackResult r;
  r.desired = DesiredState(leader.k, leader.frame, clearance_, leader.t_s);
  r.error = TrackingError(own.p_m, own.v_mps, own.a_mps2, r.desired);
  return r;
}

ControlResult Agent::Control(const ControllerState& state, const TrackResult& track,
                             const std::vector<ErrorTriple>& neighbour_errors, const Measurement& own,
                             const AircraftInputs* previous) const {
  std::vector<const ErrorTriple*> live;
  live.reserve(neighbour_errors.size());
  for (const ErrorTriple& e : neighbour_errors) live.push_back(&e);
  return Control(state, track, live, own, previous);
}

ControlResult Agent::Control(const ControllerState& state, const TrackResult& track,
                             const std::vector<const ErrorTriple*>& neighbour_errors, const Measurement& own,
                             const AircraftInputs* previous) const {
  SWARM_ASSERT(neighbour_errors.size() == neighbours_.size());
  std::vector<NeighbourError> nb;
  nb.reserve(neighbours_.size());
  for (size_t k = 0; k < neighbours_.size(); ++k) {
    if (neighbour_errors[k] != nullptr) nb.push_back({neighbours_[k].weight, *neighbour_errors[k]});
  }
  ControlResult r;
  r.coupled = CoupledError(lambda_, track.error, nb);
  ControllerInput in{track.desired, track.error, r.coupled};
  r.out = controller_->Step(state, in);
  // Eq. (13) with the wind frame of the measured velocity, then Eq. (7).
  const Mat3 r_wind = WindToNed(own.chi_rad, own.gamma_rad);
  r.commanded = InputsFromTau(r_wind, r.out.tau_mps2);
  r.inputs = r.commanded;
  r.tau_applied_mps2 = r.out.tau_mps2;
  if (limits_.enabled) {
    SWARM_ASSERT(previous != nullptr);
    const LimitedInputs l = LimitInputs(limits_, r.commanded, *previous, period_s_);
    if (l.saturated != 0) {
      r.inputs = l.applied;
      r.saturated = l.saturated;
      r.tau_applied_mps2 = TauFromInputs(r_wind, l.applied);
      if (limits_.anti_windup) r.out.next = ClampWindup(state, r.out.next, r.tau_applied_mps2 - r.out.tau_mps2);
    }
  }
  return r;
}

}  // namespace swarm::core
