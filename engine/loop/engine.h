// The in-process engine: the leader, every agent and the plant of a scenario
// in one process, with Section 4's timing (erratum 9): RK4 at the physics
// step, controllers every control period, inputs held in between. The DDS
// processes run the same core calls in the same order, so both give the same
// numbers.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/assumptions.h"
#include "core/plant.h"
#include "core/scenario.h"
#include "engine/outputs/record.h"

namespace swarm::engine {

// The runtime failure when vehicle `id`'s plant leaves its domain at t.
std::string LeftDomainMessage(int id, double t_s);

// Builds agent i of a scenario exactly as the agent process does.
core::Agent MakeAgent(const core::Scenario& s, int index);

class Engine {
 public:
  explicit Engine(const core::Scenario& scenario);

  // Runs to the horizon, calling sink once per control step (steps 0..K).
  // Throws std::runtime_error naming the vehicle if a plant leaves its domain.
  // The scenario's network and faults (core/network.h) apply in simulated
  // time, call for call as the DDS processes apply them.
  void Run(const std::function<void(const StepRecord&)>& sink);

  // Called during Run with each first violation of an assumption of Eq. (57)
  // (core/assumptions.h), as the DDS monitor logs them; default: none.
  void set_warn(std::function<void(const std::string&)> warn) { warn_ = std::move(warn); }
  // The assumptions as flown so far: the plant's truth at every control step,
  // fed to core::AssumptionCheck exactly as the DDS monitor feeds it.
  core::AssumptionFigures assumptions() const { return check_.Figures(); }

 private:
  const core::Scenario& s_;
  std::vector<core::Agent> agents_;
  std::vector<core::PointMassPlant> plants_;
  core::AssumptionCheck check_;
  std::function<void(const std::string&)> warn_;
};

}  // namespace swarm::engine
