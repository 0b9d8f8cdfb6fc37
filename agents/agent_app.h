// agent --id i: the controller of one UAV. A process may run several
// (--id 1-5): one AgentApp each, on one shared participant (agents/main.cc).
//
// Subscribes: swarm/state/<i> (own plant state), swarm/leader,
//             swarm/error/<j> for each neighbour j in N_i only (a neighbour
//             whose controller runs in this process: on the LocalBus instead,
//             no DDS reader), swarm/status.
// Publishes:  swarm/error/<i> (to its neighbours), swarm/command/<i> (plant),
//             swarm/telemetry/<i> (monitor, dds::kTelemetryBatchSteps steps per
//             sample), swarm/status.
//
// Step k: own state k + leader k -> core::Agent::Track -> publish error k;
// + every neighbour's error k -> core::Agent::Control -> command k, telemetry k.
// Which samples a step has, and which are refused, is StepAssembler's (pure,
// unit-tested); this class adds DDS, the lock and the core calls.
// A step runs in the listener that completes its inputs (or in the LocalBus
// call): the computation is pure and short, and its error and command are
// written with the lock released and one try each; a write that finds no
// room, and the telemetry (a writer that may block 5 s), are left to the
// process's own thread, so no listener sleeps or blocks on a full history.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <optional>

#include "agents/local_bus.h"
#include "agents/step_assembler.h"
#include "core/agent.h"
#include "runtime/process.h"

namespace swarm::agents {

class AgentApp {
 public:
  // The controller of vehicle `id` on `participant`, which must outlive it.
  // Neighbours that `bus` hosts (controllers of this process) are heard
  // through it, the others over DDS; `bus` must outlive this too.
  // Throws std::invalid_argument for an id the scenario does not have.
  // `status_hub`: the process's one swarm/status reader, shared by its
  // controllers; it must outlive this too.
  AgentApp(const engine::LoadedScenario& scenario, const runtime::Options& options, uint32_t id,
           dds::Participant& participant, LocalBus& bus, runtime::StatusHub& status_hub);
  ~AgentApp();
  int Run();
  // Deletes the DDS readers: no callback of this controller runs after it
  // returns. Called by the destructor; call it on every controller of a
  // process before destroying any (their callbacks reach each other).
  void CloseReaders();

 private:
  void OnState(const msg::VehicleState& m);
  void OnLeader(const msg::LeaderBlock& block);
  void SendTelemetry();  // the batch so far, with mu_ held
  void OnError(size_t slot, const msg::TrackingError& m);
  // A state or error is at most one step ahead in lockstep (the old window, 2, kept
  // one step of slack).
  static constexpr uint64_t kLockstepAhead = 2;
  void LogLinks(uint64_t k, const std::vector<uint32_t>& dropped);  // with mu_ held
  // Counts a refused sample; true if accepted.
  bool Accepted(StepAssembler::Verdict v);
  void Advance();  // with mu_ held: computes what the step's samples allow
  // Writes what Advance computed, with mu_ released: errors (also to this
  // process's other controllers on the LocalBus), commands, telemetry. In a
  // listener (patient = false): one try per error and command, and whatever
  // does not go (and the telemetry) is left to Run's thread (patient = true:
  // WriteReliably), in order.
  void Send(std::unique_lock<std::mutex>& lock, bool patient);
  // Runs f (a listener's work) with mu_ held, then Send.
  template <class F>
  void Locked(F&& f);
  std::string Missing() const;
  void WaiveSilentNeighbours();  // real time, with mu_ held
  double neighbour_silence_s_ = 0.0;
  std::chrono::milliseconds patience_{5000};  // runtime::WritePatience

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  uint32_t id_;
  int index_;
  core::Agent agent_;
  std::vector<uint32_t> neighbour_ids_;
  LocalBus& bus_;
  size_t remote_neighbours_ = 0;  // neighbours heard over DDS (not on bus_)
  // Computed by Advance, written by Send (mu_ released).
  std::vector<msg::TrackingError> errors_out_;
  std::vector<msg::Command> commands_out_;
  std::vector<msg::TelemetryBatch> telemetry_out_;
  long last_step_;
  double period_;  // control period: t = k * period_, as the plant's clock

  std::mutex mu_;
  std::condition_variable cv_;
  StepAssembler steps_;  // the current step and what it has
  bool done_ = false;
  bool work_due_ = false;  // something for Run's thread to write (Send)
  bool backlog_ = false;   // a write failed: later samples queue behind it
  std::string failure_;
  core::ControllerState cstate_;
  core::VehicleMode mode_ = core::VehicleMode::kRunning;  // as last logged
  std::vector<uint32_t> dropped_;  // neighbours whose edge is dropped, as last logged
  bool leader_lost_ = false;       // as last logged
  uint64_t rejected_ = 0;
  uint64_t completed_ = 0;  // steps whose command was sent (real time may skip some)
  std::vector<uint64_t> received_from_;  // error samples per neighbour slot
  std::vector<runtime::Clock::time_point> heard_from_;  // last error sample per neighbour slot
  runtime::Clock::time_point last_progress_;
  bool have_first_state_ = false;  // a state from the plant has arrived: the run has started
  std::atomic<int64_t> last_telemetry_ns_{0};  // when telemetry was last sent (steady clock): a heartbeat

  std::unique_ptr<runtime::StatusBoard> status_;
  std::unique_ptr<dds::Writer<msg::TrackingError, msg::TrackingErrorPubSubType>> error_pub_;
  std::unique_ptr<dds::Writer<msg::Command, msg::CommandPubSubType>> command_pub_;
  std::unique_ptr<dds::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>> telemetry_pub_;
  msg::TelemetryBatch telemetry_;  // computed steps not yet sent (dds::kTelemetryBatchSteps per sample)
  std::unique_ptr<dds::Reader<msg::VehicleState, msg::VehicleStatePubSubType>> state_sub_;
  std::unique_ptr<dds::Reader<msg::LeaderBlock, msg::LeaderBlockPubSubType>> leader_sub_;
  // Per neighbour slot; null for a neighbour on bus_.
  std::vector<std::unique_ptr<dds::Reader<msg::TrackingError, msg::TrackingErrorPubSubType>>> error_subs_;
};

}  // namespace swarm::agents
