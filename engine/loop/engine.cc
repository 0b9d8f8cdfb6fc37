#include "engine/loop/engine.h"

#include <stdexcept>
#include <string>

namespace swarm::engine {

std::string LeftDomainMessage(int id, double t_s) {
  return "vehicle " + std::to_string(id) + " left the point-mass model's domain (stall or vertical flight) near t = " +
         std::to_string(t_s) + " s";
}

core::Agent MakeAgent(const core::Scenario& s, int index) {
  const core::Graph& g = *s.graph;
  std::vector<core::NeighbourError> weights;
  for (int j : g.neighbours(index)) weights.push_back({g.weight(index, j), {}});
  return core::Agent(s.vehicles[index].clearance, g.lambda(index), weights, g.neighbours(index),
                     core::MakeController(s, index));
}

Engine::Engine(const core::Scenario& scenario) : s_(scenario) {
  for (int i = 0; i < static_cast<int>(s_.vehicles.size()); ++i) {
    agents_.push_back(MakeAgent(s_, i));
    plants_.emplace_back(s_.vehicles[i].disturbance);
  }
}

void Engine::Run(const std::function<void(const StepRecord&)>& sink) {
  const size_t n = s_.vehicles.size();
  const double period = s_.timing.control_period_s, h = s_.timing.physics_step_s;
  const int substeps = s_.timing.substeps();
  const long steps = s_.timing.control_steps();

  std::vector<core::PlantState> x(n);
  std::vector<core::AircraftInputs> inputs(n);
  std::vector<core::ControllerState> cstate(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = core::StateFromPositionVelocity(s_.vehicles[i].p0_m, s_.vehicles[i].v0_mps);
    inputs[i] = core::PointMassPlant::TrimInputs(x[i]);
  }
  std::vector<core::Measurement> meas(n);
  std::vector<core::TrackResult> track(n);
  std::vector<core::ErrorTriple> nb;
  StepRecord rec;
  rec.vehicles.resize(n);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * period;
    const core::LeaderBroadcast leader = core::MakeBroadcast(s_.leader->Evaluate(t), s_.frame);
    for (size_t i = 0; i < n; ++i) {
      meas[i] = plants_[i].Measure(t, x[i], inputs[i]);
      track[i] = agents_[i].Track(meas[i], leader);
    }
    rec.step = k;
    rec.t_s = t;
    for (size_t i = 0; i < n; ++i) {
      nb.clear();
      for (int j : agents_[i].neighbour_indices()) nb.push_back(track[j].error);
      const core::ControlResult c = agents_[i].Control(cstate[i], track[i], nb, meas[i]);
      rec.vehicles[i] = SampleOf(meas[i], track[i], c);
      cstate[i] = c.out.next;
      inputs[i] = c.inputs;
    }
    sink(rec);
    if (k == steps) break;
    for (size_t i = 0; i < n; ++i) {
      if (!plants_[i].Advance(t, h, substeps, inputs[i], &x[i])) {
        throw std::runtime_error(LeftDomainMessage(s_.vehicles[i].id, t));
      }
    }
  }
}

}  // namespace swarm::engine
