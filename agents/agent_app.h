// agent --id i: the controller of one UAV. A process may run several
// (--id 1-5): one AgentApp each, sharing the process's GroupLink (its DDS
// endpoints, batched per process: group_link.h) and LocalBus.
//
// Hears: its own state and the leader (through the GroupLink), the error of
//        each neighbour j in N_i only: through the LocalBus if j runs in this
//        process, else through the GroupLink's reader of j's process;
//        swarm/status.
// Sends: its error (to its neighbours), its command (plant), its telemetry
//        (monitor, handed over every dds::kTelemetryBatchSteps steps), all
//        posted to the GroupLink; swarm/status.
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

#include <map>
#include <memory>
#include <optional>

#include "agents/group_link.h"
#include "agents/local_bus.h"
#include "agents/step_assembler.h"
#include "core/agent.h"
#include "core/sensors.h"
#include "runtime/process.h"

namespace swarm::agents {

class AgentApp final : private DeferredSteps::Step {
 public:
  // The controller of vehicle `id` on `participant`, which must outlive it.
  // Neighbours that `bus` hosts (controllers of this process) are heard
  // through it, the others over DDS; `bus` must outlive this too.
  // Throws std::invalid_argument for an id the scenario does not have.
  // `status_hub`: the process's one swarm/status reader, shared by its
  // controllers; it must outlive this too.
  // `link`: the process's DDS endpoints (its handlers are registered here,
  // before link.Open()); it must outlive this.
  // `status`: the process's one status board (its controllers are its
  // members, runtime::StatusBoard::SetMembers); it must outlive this.
  AgentApp(const engine::LoadedScenario& scenario, const runtime::Options& options, uint32_t id, LocalBus& bus,
           runtime::StatusBoard& status, GroupLink& link);
  ~AgentApp();
  // Steps the controller to the run's end (or its failure) and returns the
  // exit code; the wait for the monitor's done is the process's (RunAgents).
  int Run();

 private:
  // The sample handlers offer what they accept (true if anything) and do not
  // step: Locked steps (Advance, Send) at once, or after the listener
  // callback's other samples (DeferredSteps).
  bool OnState(const msg::VehicleState& m);
  bool OnLeader(const msg::LeaderBlock& block);
  void SendTelemetry();  // the batch so far, with mu_ held
  uint64_t Rejected() const;  // samples refused so far, with mu_ held
  bool OnError(size_t slot, const msg::TrackingError& m);
  void AdvanceDeferred() override;  // DeferredSteps::Step
  void PrefetchObject() const override;
  void PrefetchData() const override;
  // A state or error is at most one step ahead in lockstep (the old window, 2, kept
  // one step of slack).
  static constexpr uint64_t kLockstepAhead = 2;
  void LogLinks(uint64_t k, const std::vector<uint32_t>& dropped);  // with mu_ held
  // Counts a refused sample; true if accepted.
  bool Accepted(StepAssembler::Verdict v);
  void Advance();  // with mu_ held: computes what the step's samples allow
  // Hands over what Advance computed, with mu_ released: errors to this
  // process's other controllers on the LocalBus, then errors, commands and
  // telemetry to the GroupLink (which writes them, see group_link.h).
  void Send(std::unique_lock<std::mutex>& lock);
  // Runs f (a listener's work: an offer, true if accepted) with mu_ held,
  // then Advance and Send, or defers them (DeferredSteps).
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
  GroupLink& link_;
  runtime::StatusBoard& status_;
  std::vector<char> remote_;  // per neighbour slot: heard over DDS (not on bus_)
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
  bool deferred_ = false;  // queued with DeferredSteps::Defer, not yet stepped
  int in_flight_ = 0;      // Sends between their unlock and their Post (guarded by mu_)
  std::string failure_;
  core::ControllerState cstate_;
  core::Sensors sensors_;   // its own sensors (core/sensors.h)
  core::Measurement sensed_;  // what they read at the current step (set with its track)
  core::VehicleMode mode_ = core::VehicleMode::kRunning;  // as last logged
  std::vector<uint32_t> dropped_;  // neighbours whose edge is dropped, as last logged
  bool leader_lost_ = false;       // as last logged
  uint64_t rejected_ = 0;
  uint64_t completed_ = 0;  // steps whose command was sent (real time may skip some)
  std::vector<uint64_t> received_from_;  // error samples per neighbour slot
  std::vector<runtime::Clock::time_point> heard_from_;  // last error sample per neighbour slot heard over DDS
  runtime::Clock::time_point last_progress_;
  bool have_first_state_ = false;  // a state from the plant has arrived: the run has started
  runtime::Clock::time_point first_state_at_;  // when, and of which step
  uint64_t first_state_step_ = 0;
  // Real time, with mu_ held: the run is over by the clock and the others
  // have left (this agent woke too late to hear their done): why it stops,
  // or empty.
  std::string OverByTheClock() const;

  msg::TelemetryBatch telemetry_;  // computed steps not yet handed over (dds::kTelemetryBatchSteps at a time)
};

}  // namespace swarm::agents
