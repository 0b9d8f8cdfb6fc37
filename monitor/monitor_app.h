// monitor: logs every agent's telemetry (coupled errors, surfaces, control
// signals) and chattering figures; writes the run's timeseries.csv and
// summary.json in exactly the format of `swarm sim`.
//
// Subscribes: swarm/telemetry/<i> for every vehicle, swarm/status.
// Publishes:  swarm/status.
#pragma once

#include <map>
#include <vector>

#include "engine/output.h"
#include "engine/record.h"
#include "runtime/process.h"

namespace swarm::monitor {

class MonitorApp {
 public:
  MonitorApp(const engine::LoadedScenario& scenario, const runtime::Options& options);
  ~MonitorApp();
  int Run();

 private:
  struct Row {
    engine::StepRecord rec;
    std::vector<char> have;
    size_t count = 0;
  };
  void OnTelemetry(size_t i, const msg::Telemetry& m);
  void Flush();  // complete rows in order, with mu_ held
  void PrintStatus(const engine::StepRecord& r);

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  size_t n_;
  long last_step_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<uint64_t, Row> rows_;
  uint64_t next_ = 0;  // next step to log
  std::vector<engine::StepRecord> records_;
  std::vector<uint64_t> rejected_, received_, agent_rejected_;
  std::vector<long> latest_;  // newest step received per vehicle, -1: none
  uint64_t incomplete_ = 0;
  double next_print_s_ = 0.0;
  runtime::Clock::time_point last_progress_;
  std::unique_ptr<engine::TimeseriesWriter> csv_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<runtime::StatusBoard> status_;
  std::vector<std::unique_ptr<dds::Reader<msg::Telemetry, msg::TelemetryPubSubType>>> telemetry_subs_;
};

}  // namespace swarm::monitor
