// The decentralized agent of one vehicle, as pure functions of what it knows
// (Section 3, last paragraph before Remark 1): the leader's broadcast, its own
// measurement, and its neighbours' tracking errors. A step has two phases,
// matching the data exchange: Track() makes the error triple to share with the
// neighbours; Control() couples it with theirs and runs the controller.
#pragma once

#include <memory>
#include <vector>

#include "core/actuators.h"
#include "core/controller.h"
#include "core/errors.h"
#include "core/formation.h"
#include "core/nldi.h"
#include "core/plant.h"

namespace swarm::core {

// What the virtual leader publishes each control step.
struct LeaderBroadcast {
  double t_s = 0.0;
  PointKinematics k;  // p0, p0', p0'' (jerk unused by agents)
  double chi_rad = 0.0, gamma_rad = 0.0;
  FrameKinematics frame;
};

LeaderBroadcast MakeBroadcast(const LeaderState& s, FrameType frame);

struct TrackResult {
  Desired desired;
  ErrorTriple error;
};

struct ControlResult {
  ErrorTriple coupled;
  ControllerOutput out;         // out.next already unwound (ClampWindup) when a limit cut the command
  AircraftInputs commanded;     // NLDI of tau with the vehicle's own wind frame
  AircraftInputs inputs;        // what is sent: `commanded` within the actuator limits (core/actuators.h)
  uint32_t saturated = 0;       // SaturationBit mask of the limits that cut it; 0: inputs == commanded
  Vec3 tau_applied_mps2 = Vec3::Zero();  // Eq. (10) of `inputs` in the same wind frame; tau itself when not cut
};

class Agent {
 public:
  // neighbours: (index, a_ij) pairs, the order in which Control() expects errors.
  // limits: the vehicle's actuators (disabled: ideal, the paper), with the
  // control period its rates are per.
  Agent(Clearance clearance, double lambda, std::vector<NeighbourError> neighbour_weights,
        std::vector<int> neighbour_indices, std::shared_ptr<const Controller> controller,
        ActuatorLimits limits = {}, double period_s = 0.0);

  TrackResult Track(const Measurement& own, const LeaderBroadcast& leader) const;
  // What is logged: the track of the true state. `measured` (Track of what
  // the sensors gave) is that already when the sensors are perfect, then
  // truth and measurement are one; otherwise Track(truth, leader).
  TrackResult LoggedTrack(const TrackResult& measured, bool perfect_sensors, const Measurement& truth,
                          const LeaderBroadcast& leader) const {
    return perfect_sensors ? measured : Track(truth, leader);
  }
  // `previous`: the inputs applied over the last control period (trim
  // before the first command, InitialInputs), which the rate limits start
  // from; required when the limits are enabled.
  ControlResult Control(const ControllerState& state, const TrackResult& track,
                        const std::vector<ErrorTriple>& neighbour_errors, const Measurement& own,
                        const AircraftInputs* previous = nullptr) const;
  // The same with some edges dropped (core/network.h): a null error leaves
  // its neighbour out of the coupled error (Eq. 46); the others keep a_ij.
  ControlResult Control(const ControllerState& state, const TrackResult& track,
                        const std::vector<const ErrorTriple*>& neighbour_errors, const Measurement& own,
                        const AircraftInputs* previous = nullptr) const;

  const std::vector<int>& neighbour_indices() const { return neighbour_indices_; }

 private:
  Clearance clearance_;
  double lambda_;
  std::vector<NeighbourError> neighbours_;  // weights; errors filled per step
  std::vector<int> neighbour_indices_;
  std::shared_ptr<const Controller> controller_;
  ActuatorLimits limits_;
  double period_s_;
};

}  // namespace swarm::core
