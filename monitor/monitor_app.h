// monitor: logs every agent's telemetry (coupled errors, surfaces, control
// signals) and chattering figures; writes the run's timeseries.csv and
// summary.json in exactly the format of `swarm sim`.
//
// Subscribes: swarm/telemetry/<g> for every agent process's group g
//             (runtime::Layout; batches of several steps of its vehicles), swarm/fleet (every vehicle's state, a few steps per
//             sample), swarm/status.
// Publishes:  swarm/status.
// Writes:     timeseries.csv, summary.json (with health counts), run.swlog
//             (every sample seen, idl/runlog.proto), chattering_rolling.csv
//             (metrics over the last second, every second), report.md and figures.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>
#include <vector>

#include <google/protobuf/arena.h>

#include "engine/outputs/output.h"
#include "engine/outputs/record.h"
#include "engine/outputs/runlog.h"
#include "engine/report/report.h"
#include "monitor/row_assembler.h"
#include "runtime/layout.h"
#include "runtime/process.h"
#include "runtime/serial_queue.h"

namespace swarm::monitor {

class MonitorApp {
 public:
  MonitorApp(const engine::LoadedScenario& scenario, const runtime::Options& options);
  ~MonitorApp();
  int Run();

 private:
  // One record logged at `wall_s`, with mu_ and log_mu_ held; Flush() after.
  void OnTelemetry(size_t i, const msg::Telemetry& m, double wall_s);
  void OnFleet(const msg::FleetState& m);  // every vehicle's OnState
  void OnState(size_t i, const msg::VehicleState& m, double wall_s);  // with mu_ and log_mu_ held
  void OnStatus(const msg::Status& s);
  runlog::Record* NewRecord(const char* rejected, double wall_s);  // with log_mu_ held
  double WallS() const;  // seconds since the monitor started: a record's wall_s
  void OnTelemetryBatch(size_t g, const msg::TelemetryBatch& b);
  bool Ours(size_t g, const msg::Telemetry& m) const;  // a record of a vehicle of group g
  // With log_mu_ held.
  void LogTelemetry(const msg::Telemetry& m, const engine::VehicleSample& v, const char* rejected, double wall_s);
  void Flush();  // complete rows in order, with mu_ held
  void PrintStatus(const engine::StepRecord& r);
  void WriteRolling(const engine::StepRecord& r);  // chattering over the last second

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  size_t n_;
  runtime::Layout layout_;  // the agent processes' groups
  long last_step_;
  std::mutex mu_;
  std::condition_variable cv_;
  RowAssembler rows_;  // the telemetry of each step (pure, unit-tested)
  core::AssumptionCheck assumptions_;  // Eqs. 38-39 and Omega on the plant's truth, as the engine checks them
  uint64_t flushed_next_ = 0;  // rows_.next() at the last Flush
  // The last second's rows (the running chattering figures); every row goes
  // to results_ and trace_ as it is final, and none is kept beyond that.
  std::deque<engine::StepRecord> records_;
  size_t keep_rows_ = 2;
  std::unique_ptr<engine::RunResults> results_;  // timeseries.csv as the rows come, the summary's figures
  std::unique_ptr<engine::ReportTrace> trace_;   // what report.md draws
  std::vector<std::vector<uint32_t>> neighbour_ids_;  // per vehicle, ascending: the telemetry's dropped mask
  void WatchLiveGraph(const engine::StepRecord& r);  // warns as the live graph changes, with mu_ held
  bool live_split_ = false, live_cut_ = false, live_not_pd_ = false;
  std::vector<uint64_t> rejected_, agent_rejected_;
  std::vector<uint64_t> agent_rejected_now_, agent_rejected_base_;  // per agent process incarnation (a restart counts from 0)
  uint64_t rejected_fleet_ = 0;  // fleet samples that are not whole steps of n vehicles
  uint64_t rejected_batches_ = 0;  // telemetry batches with a wrong group id or no records
  std::vector<long> last_state_step_;       // newest step of each vehicle's valid state, -1 before the first
  std::vector<std::tuple<uint64_t, uint64_t, uint64_t>> plant_health_;  // rejected, late, missed commands
  std::unique_ptr<engine::RunLogWriter> log_;
  std::mutex log_mu_;  // guards log_, the arena and record_; taken after mu_, never before
  // Each run-log record is built on an arena that the next one resets: its
  // payload and vectors cost no allocation nor destructor (12% of the
  // monitor's perf samples at 100 vehicles when they were allocated and
  // freed per record, 3% now).
  alignas(8) char arena_block_[64 * 1024];
  google::protobuf::Arena arena_{ArenaOptions(arena_block_, sizeof arena_block_)};
  runlog::Record* record_ = nullptr;
  static google::protobuf::ArenaOptions ArenaOptions(char* block, size_t size) {
    google::protobuf::ArenaOptions o;
    o.initial_block = block;
    o.initial_block_size = size;
    return o;
  }
  runtime::Clock::time_point started_;
  std::ostringstream rolling_;  // chattering_rolling.csv, written at the end
  double next_print_s_ = 0.0;
  runtime::Clock::time_point last_progress_;
  // The telemetry and fleet samples' work, off the DDS receive thread
  // (runtime/serial_queue.h); declared before the readers that post to it.
  runtime::SerialQueue work_{"monitor"};
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<runtime::StatusBoard> status_;
  std::vector<std::unique_ptr<dds::Reader<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>>> telemetry_subs_;
  std::unique_ptr<dds::Reader<msg::FleetState, msg::FleetStatePubSubType>> fleet_sub_;
};

}  // namespace swarm::monitor
