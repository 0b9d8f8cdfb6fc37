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
                     core::MakeController(s, index), s.actuators, s.timing.control_period_s);
}

Engine::Engine(const core::Scenario& scenario) : s_(scenario), check_(scenario) {
  for (int i = 0; i < static_cast<int>(s_.vehicles.size()); ++i) {
    agents_.push_back(MakeAgent(s_, i));
    plants_.emplace_back(s_.vehicles[i].disturbance, s_.wind);
  }
}

void Engine::Run(const std::function<void(const StepRecord&)>& sink) {
  const size_t n = s_.vehicles.size();
  const double period = s_.timing.control_period_s, h = s_.timing.physics_step_s;
  const int substeps = s_.timing.substeps();
  const long steps = s_.timing.control_steps();
  const core::NetworkSpec& net = s_.network;

  std::vector<core::PlantState> x(n);
  std::vector<core::AircraftInputs> inputs(n);
  std::vector<core::ControllerState> cstate(n);
  std::vector<core::LeaderFeed> feeds;
  std::vector<core::NeighbourLinks> links;
  for (size_t i = 0; i < n; ++i) {
    x[i] = core::StateFromPositionVelocity(s_.vehicles[i].p0_m, s_.vehicles[i].v0_mps);
    inputs[i] = core::InitialInputs(s_.vehicles[i]);  // trim, as the DDS plant
    feeds.emplace_back(net, static_cast<int>(i), period);
    links.emplace_back(net, static_cast<int>(i), agents_[i].neighbour_indices(), period);
  }
  std::vector<core::Measurement> meas(n), sensed(n);
  std::vector<core::Sensors> sensors;
  for (size_t i = 0; i < n; ++i) sensors.emplace_back(s_.sensors, s_.vehicles[i].id, period);
  std::vector<core::LeaderBroadcast> seen_leader(n);
  std::vector<core::TrackResult> track(n);
  std::vector<core::VehicleMode> mode(n);
  StepRecord rec;
  rec.vehicles.resize(n);
  rec.links.resize(n);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * period;
    const core::LeaderBroadcast leader = core::MakeBroadcast(s_.leader->Evaluate(t), s_.frame);
    for (size_t i = 0; i < n; ++i) {
      // The order of every DDS agent (agents/agent_app.cc): the leader's
      // link and the faults, a rejoin's fresh start, its own track.
      mode[i] = feeds[i].Step(k, &leader);
      if (feeds[i].restarted()) {
        links[i].Restart(k);
        cstate[i] = core::ControllerState{};
      }
      meas[i] = plants_[i].Measure(t, x[i], inputs[i]);
      // The truth the DDS plant sends the monitor in VehicleState.b_wind_mps2.
      for (const std::string& w :
           check_.Add(i, k, t, core::SeenDisturbance(meas[i]), meas[i].v_mps, meas[i].a_mps2)) {
        if (warn_) warn_(w);
      }
      if (mode[i] == core::VehicleMode::kRunning) {
        // What its own sensors read (core/sensors.h; the truth when perfect),
        // sampled only at steps it runs, as in an agent process.
        sensed[i] = sensors[i].Sense(k, meas[i]);
        const core::Inbox<core::LeaderBroadcast>::Entry& l = *feeds[i].newest();
        seen_leader[i] = core::ExtrapolateLeader(l.value, k - l.sent, period);
        track[i] = agents_[i].Track(sensed[i], seen_leader[i]);
      }
    }
    rec.step = k;
    rec.t_s = t;
    for (size_t i = 0; i < n; ++i) {
      const std::vector<int>& nb = agents_[i].neighbour_indices();
      for (size_t slot = 0; slot < nb.size(); ++slot) {
        const size_t j = static_cast<size_t>(nb[slot]);
        const core::NeighbourMessage m{track[j].error, meas[j].p_m};
        links[i].Offer(slot, k, mode[j] == core::VehicleMode::kRunning ? &m : nullptr, meas[i].p_m);
      }
      const std::vector<const core::ErrorTriple*> live = links[i].Live(k);
      VehicleLinks& vl = rec.links[i];
      vl = VehicleLinks{};
      vl.mode = static_cast<uint8_t>(mode[i]);
      if (mode[i] != core::VehicleMode::kRunning) {
        rec.vehicles[i] = InactiveSample();  // the plant holds its last command
        continue;
      }
      for (size_t slot = 0; slot < nb.size(); ++slot) {
        if (live[slot] == nullptr) vl.dropped.push_back(static_cast<uint32_t>(nb[slot] + 1));
      }
      vl.leader_age_steps = k - feeds[i].newest()->sent;
      vl.delivered = links[i].counts().delivered + feeds[i].counts().delivered;
      vl.lost = links[i].counts().lost + feeds[i].counts().lost;
      vl.late = links[i].counts().late + feeds[i].counts().late;
      // The previous inputs: what the plant held over the last period (a DDS
      // agent reads them in its state).
      const core::ControlResult c = agents_[i].Control(cstate[i], track[i], live, sensed[i], &meas[i].inputs_held);
      // Logged: the true errors (the controller's are of what it measured).
      rec.vehicles[i] =
          SampleOf(meas[i], agents_[i].LoggedTrack(track[i], sensors[i].perfect(), meas[i], seen_leader[i]), c);
      cstate[i] = c.out.next;
      // The plant limits what it flies as the DDS plant does (a command
      // within the limits is flown as it is).
      inputs[i] = core::LimitInputs(s_.actuators, c.inputs, inputs[i], period).applied;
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
