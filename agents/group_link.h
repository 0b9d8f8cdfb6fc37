// GroupLink: the DDS endpoints of one agent process, shared by its
// controllers (AgentApp), which see only their own vehicle's samples.
//
// Subscribes: swarm/states/<g> (the plant's states of this process's group
//             g), swarm/leader, swarm/errors/<h>/<g> for each group h that
//             runs a neighbour of one of g's vehicles.
// Publishes:  swarm/errors/<g>/<h> for each such h (only the errors of g's
//             vehicles that h's vehicles have as neighbours),
//             swarm/commands/<g>, swarm/telemetry/<g>.
//
// Batching: what the controllers post while one listener callback runs (a
// state batch completes every controller's first phase, an error batch
// completes several steps) goes out when that callback ends, one sample per
// topic. Outside a callback (a controller's own thread) a post goes out at
// once. Errors and commands are written with one try; a write that finds no
// room, and everything behind it, goes to the link's stream thread, which
// retries in order (WriteReliably); telemetry (a log writer that may block
// for seconds) always goes to its log thread. So no listener blocks.
//
// Deferred steps (agents/deferred_steps.h): within a listener callback the
// controllers step after its samples, not on each.
//
// Neighbour restriction: a process has readers only for its own group's
// states and for the errors its vehicles' neighbours send it; each sample's
// vehicle is checked against its topic's group and refused (counted) if it
// does not belong there.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "agents/deferred_steps.h"
#include "core/graph.h"
#include "runtime/layout.h"
#include "runtime/process.h"

namespace swarm::agents {

class GroupLink {
 public:
  // The group of `ids` (one group of `layout`) on `participant`, which must
  // outlive this; `graph` gives the neighbours.
  GroupLink(const engine::LoadedScenario& scenario, const runtime::Options& options, const runtime::Layout& layout,
            const std::vector<uint32_t>& ids, dds::Participant& participant);
  ~GroupLink();

  // Registration, before Open(): where each sample goes.
  void OnState(uint32_t id, std::function<void(const msg::VehicleState&)> f);
  void OnLeader(std::function<void(const msg::LeaderBlock&)> f);
  // A sample of status id `id`'s (the plant's states, the leader's block) was
  // received: it lives (runtime::StatusBoard::Alive). An agent catching up a
  // backlog (woken from a freeze, starved of the CPU) reads that process's
  // data before the statuses queued behind it.
  void OnAlive(std::function<void(uint32_t)> f) { alive_ = std::move(f); }
  // Vehicle `sender`'s errors (a neighbour in another group) for one controller.
  void OnError(uint32_t sender, std::function<void(const msg::TrackingError&)> f);
  // Creates the readers: samples flow from now on.
  void Open();
  // Deletes the readers: no callback runs after it returns.
  void CloseReaders();

  // True if vehicle `id` runs in another process (heard over DDS).
  bool Remote(uint32_t id) const { return layout_.GroupOf(id) != group_; }
  // The status id of vehicle `id`'s agent process: its group's first vehicle.
  uint32_t StatusIdOf(uint32_t id) const { return layout_.Name(layout_.GroupOf(id)); }
  // The reader of remote vehicle `id`'s group has lost its writer.
  bool Gone(uint32_t id) const;

  // From any thread, with no controller's lock held.
  void Post(std::vector<msg::TrackingError> errors, std::vector<msg::Command> commands,
            std::vector<msg::TelemetryBatch> telemetry);

  // Start-up: the parties this process's endpoints need (the plant, the
  // leader, the monitor, the neighbouring groups).
  std::vector<runtime::Party> Parties() const;
  // Waits for Parties() once for the whole process: the first controller
  // to ask waits (throws like runtime::WaitForParties), the others return
  // once it has.
  void AwaitParties(runtime::StatusBoard& status, const std::string& me, double timeout_s);
  // Waits until everything posted so far is written (at most `timeout`),
  // then for its acknowledgements (`errors_too`: also the error writers,
  // whose readers may be dead in real time).
  void Finish(std::chrono::milliseconds timeout, bool errors_too);

  // Samples refused by this process's readers (foreign vehicles, empty batches).
  uint64_t rejected() const { return rejected_.load(); }
  // "51=1001 52=1001": the error samples this process's readers accepted,
  // per sending vehicle (the integration test checks that they are exactly
  // the neighbours of this process's vehicles that run elsewhere).
  std::string ReceivedFrom() const;
  uint32_t name() const { return layout_.Name(group_); }

 private:
  struct Pending {
    int kind = 0;     // 0 errors, 1 commands
    size_t dest = 0;  // errors: index into error_pubs_
    msg::ErrorBatch errors;
    msg::CommandBatch commands;
  };
  // Runs f as a listener callback; the outermost one flushes what was posted.
  template <class F>
  void Dispatch(F&& f);
  void Flush();
  // The stream samples of what is pending, in order.
  std::vector<Pending> Batches(std::vector<msg::TrackingError>& errors, std::vector<msg::Command>& commands) const;
  bool TryWrite(const Pending& p);
  bool WriteReliably(const Pending& p);
  void StreamThread();
  void LogThread();

  const runtime::Layout& layout_;
  size_t group_;
  std::vector<uint32_t> ids_;
  std::chrono::milliseconds patience_{5000};
  bool with_monitor_;
  dds::Participant& participant_;

  // Vehicle id -> where this group's errors of it go (indices into error_pubs_).
  std::map<uint32_t, std::vector<size_t>> error_dests_;
  std::vector<size_t> error_groups_out_;  // the group of each error_pubs_ entry
  std::vector<size_t> error_groups_in_;   // the group of each error_subs_ entry
  std::map<uint32_t, std::function<void(const msg::VehicleState&)>> state_handlers_;
  std::vector<std::function<void(const msg::LeaderBlock&)>> leader_handlers_;
  std::function<void(uint32_t)> alive_;
  std::map<uint32_t, std::vector<std::function<void(const msg::TrackingError&)>>> error_handlers_;
  std::atomic<uint64_t> rejected_{0};
  mutable std::mutex received_mu_;
  std::map<uint32_t, uint64_t> received_;  // accepted error samples per sending vehicle

  // Posted, not yet flushed.
  std::mutex out_mu_;
  std::vector<msg::TrackingError> errors_;
  std::vector<msg::Command> commands_;
  // Stream samples for the stream thread (a write found no room), in order.
  std::mutex write_mu_;  // every stream write, and the check that nothing is queued
  std::mutex queue_mu_;
  // The stream thread waits on stream_cv_, the log thread on log_cv_,
  // Finish on idle_cv_: a post wakes only the thread it is for, once per
  // listener callback (with 500 controllers posting telemetry at different
  // steps, one shared condition woke both threads thousands of times a second).
  std::condition_variable stream_cv_, log_cv_, idle_cv_;
  bool telemetry_due_ = false;  // posted since the log thread was last woken (guarded by queue_mu_)
  std::deque<Pending> backlog_;
  std::deque<msg::TelemetryBatch> telemetry_;  // for the log thread
  size_t writing_ = 0;  // batches the threads have taken and not finished
  // Flushes that have taken posted samples and not yet written or queued
  // them all: counted when taken (with out_mu_ held), uncounted with
  // queue_mu_ held, so that Finish waits for another thread's flush too.
  std::atomic<size_t> flushing_{0};
  bool stop_ = false;

  std::mutex ready_mu_;
  bool ready_ = false;
  std::exception_ptr wait_failure_;  // AwaitParties failed: every controller rethrows it

  std::unique_ptr<dds::Reader<msg::StateBatch, msg::StateBatchPubSubType>> state_sub_;
  std::unique_ptr<dds::Reader<msg::LeaderBlock, msg::LeaderBlockPubSubType>> leader_sub_;
  std::vector<std::unique_ptr<dds::Reader<msg::ErrorBatch, msg::ErrorBatchPubSubType>>> error_subs_;
  std::vector<std::unique_ptr<dds::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType>>> error_pubs_;
  std::unique_ptr<dds::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>> command_pub_;
  std::unique_ptr<dds::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>> telemetry_pub_;
  std::thread stream_thread_, log_thread_;
};

}  // namespace swarm::agents
