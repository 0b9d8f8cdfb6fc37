// plant: the shared physics server of every vehicle.
//
// Subscribes: swarm/commands/<g> for every agent process's group g
//             (runtime::Layout), swarm/status.
// Publishes:  swarm/states/<g> (the states of group g's vehicles, one sample a
//             step), swarm/state/<i> only for a vehicle a leader follows
//             (--follow), swarm/fleet (all of them, dds::FleetBatchSteps(n)
//             steps per sample, for the monitor), swarm/clock, swarm/status.
//
// Which command a vehicle flies is CommandGate's (pure, unit-tested).
// Lockstep (default): state k and clock k are published; when every agent's
// command k has arrived, the listener of the last one only says so, and the
// main thread holds each vehicle's inputs, advances RK4 one control period
// and publishes step k+1 (no integration and no blocking write in a DDS
// listener).
// Real-time (--realtime=F): the main thread advances at wall-clock pace; a
// command that is not there in time is not waited for, the previous one is
// held, and the miss is counted.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/network.h"
#include "core/plant.h"
#include "plant/command_gate.h"
#include "plant/workers.h"
#include "runtime/layout.h"
#include "runtime/process.h"

namespace swarm::plant {

class PlantApp {
 public:
  PlantApp(const engine::LoadedScenario& scenario, const runtime::Options& options);
  ~PlantApp();
  int Run();

 private:
  void OnCommands(size_t g, const msg::CommandBatch& b, const dds::WriterId& writer);
  void OnCommand(size_t i, const msg::Command& m, const dds::WriterId& writer);  // with mu_ held
  void PublishStep();         // state k and clock k, with mu_ held
  void SendFleet();           // the fleet steps collected so far, as one sample, with mu_ held
  bool StepPhysics();         // advance every vehicle by one period, with mu_ held
  bool NextStep();            // StepPhysics, then publish step k+1, with mu_ held
  std::string MissingCommands() const;
  // Empty, or the failure to report once an agent has been gone a moment.
  std::string LostAgents();
  // Real time, losses survived: marks the vehicles whose agent is gone or
  // silent for LossSilenceS as lost (their inputs stay held), with mu_ held.
  void NoteLosses(runtime::Clock::time_point now);
  // The vehicles whose agent is gone (ascending): its command writer left, or it
  // has been silent (runtime::Silent) at `now`; optionally not counting
  // agents that said they are done.
  std::vector<uint32_t> GoneAgents(bool except_done, runtime::Clock::time_point now) const;
  // "the agent of vehicle 3 is gone (...)", "the agents of vehicles 3-5 are gone (...)".
  static std::string GoneMessage(const std::vector<uint32_t>& vehicles);

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  size_t n_;
  runtime::Layout layout_;  // the agent processes' groups
  size_t fleet_batch_states_;  // n_ x dds::FleetBatchSteps(n_): a full swarm/fleet sample
  long last_step_;
  std::vector<core::PointMassPlant> plants_;
  std::vector<core::PlantState> x_;
  // One physics thread per core beyond the first, from 64 vehicles on
  // (below, waking a thread costs more than the integration it takes over).
  Workers physics_{n_ >= 64 ? std::max(1u, std::thread::hardware_concurrency()) - 1 : 0};
  std::vector<char> left_;  // per vehicle: left the domain in the last StepPhysics
  std::unique_ptr<CommandGate> gate_;  // which command each vehicle flies (pure, unit-tested)
  core::FleetModes modes_;  // who controls at a step: only their commands are waited for
  void ExpectStep();        // gate_ told who controls at step_, with mu_ held
  void Answered();          // lockstep: every command or hold of step_ is in, with mu_ held

  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t step_ = 0;
  bool finished_ = false;
  bool step_due_ = false;  // lockstep: every command of step_ is in; the main thread steps
  runtime::Clock::time_point next_watch_;  // next look at the other processes (LostAgents, Trouble)
  std::string failure_;
  std::vector<uint64_t> missed_;  // per vehicle, published with its state (rejected, late: gate_)
  std::vector<char> lost_;        // real time: its agent counts as lost (published with its state)
  std::vector<uint32_t> losses_of_;  // per vehicle: times counted lost (published with its state)
  double loss_silence_s_ = 0.0;
  std::chrono::milliseconds patience_{5000};  // runtime::WritePatience
  runtime::Clock::time_point last_progress_;
  // Per vehicle, the writer whose command answered its last answered step
  // (its agent's, CommandGate::Offer), if any yet.
  std::vector<std::optional<dds::WriterId>> answering_writer_;
  std::vector<runtime::Clock::time_point> heard_from_;  // last command sample per vehicle
  // When an agent was first seen gone (see LostAgents).
  std::optional<runtime::Clock::time_point> lost_since_;
  static constexpr int kLostGraceMs = 1200;
  runtime::Clock::time_point step_started_;
  std::vector<float> step_us_;  // lockstep: wall time of each step [us]

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<runtime::StatusBoard> status_;
  std::unique_ptr<dds::Writer<msg::Clock, msg::ClockPubSubType>> clock_pub_;
  std::unique_ptr<dds::Writer<msg::FleetState, msg::FleetStatePubSubType>> fleet_pub_;
  msg::FleetState fleet_;  // the steps not yet sent to the monitor
  // Per group of layout_.
  std::vector<std::unique_ptr<dds::Writer<msg::StateBatch, msg::StateBatchPubSubType>>> state_pubs_;
  std::vector<std::unique_ptr<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>>> command_subs_;
  msg::StateBatch batch_;  // reused: one group's states
  // A following leader's vehicle (--follow swarm/state/<i>): its own topic.
  size_t followed_ = SIZE_MAX;
  std::unique_ptr<dds::Writer<msg::VehicleState, msg::VehicleStatePubSubType>> follow_pub_;
};

}  // namespace swarm::plant
