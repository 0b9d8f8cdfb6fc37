#include "monitor/monitor_app.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/chattering.h"
#include "dds/topics.h"
#include "engine/summary.h"
#include "runtime/convert.h"

namespace swarm::monitor {

using runtime::Clock;

MonitorApp::MonitorApp(const engine::LoadedScenario& scenario, const runtime::Options& options)
    : s_(scenario), o_(options), n_(scenario.scenario.vehicles.size()), last_step_(scenario.scenario.timing.control_steps()) {
  rejected_.assign(n_, 0);
  received_.assign(n_, 0);
  agent_rejected_.assign(n_, 0);
  latest_.assign(n_, -1);
  csv_ = std::make_unique<engine::TimeseriesWriter>(o_.out, static_cast<int>(n_));
  participant_ = std::make_unique<dds::Participant>(runtime::MakeParticipantConfig(o_, "swarm_monitor"));
  status_ = std::make_unique<runtime::StatusBoard>(*participant_, runtime::kMonitorStatusId, runtime::Role::kMonitor,
                                                   [this] { cv_.notify_all(); });
  for (size_t i = 0; i < n_; ++i) {
    telemetry_subs_.push_back(std::make_unique<dds::Reader<msg::Telemetry, msg::TelemetryPubSubType>>(
        *participant_, dds::TelemetryTopic(static_cast<uint32_t>(i + 1)),
        [this, i](const msg::Telemetry& m) { OnTelemetry(i, m); }, dds::kLogReaderProfile));
  }
}

MonitorApp::~MonitorApp() { telemetry_subs_.clear(); }

void MonitorApp::OnTelemetry(size_t i, const msg::Telemetry& m) {
  std::lock_guard<std::mutex> lock(mu_);
  if (m.id() != i + 1 || !runtime::Finite(m) || m.step() < next_ || m.step() > static_cast<uint64_t>(last_step_)) {
    ++rejected_[i];  // unknown id, NaN/Inf, stale or beyond the horizon
    return;
  }
  Row& row = rows_[m.step()];
  if (row.have.empty()) {
    row.have.assign(n_, 0);
    row.rec.vehicles.resize(n_);
    row.rec.step = static_cast<long>(m.step());
  }
  if (row.have[i]) {
    ++rejected_[i];
    return;
  }
  ++received_[i];
  latest_[i] = std::max(latest_[i], static_cast<long>(m.step()));
  agent_rejected_[i] = m.rejected_samples();
  row.have[i] = 1;
  ++row.count;
  row.rec.t_s = m.t_s();
  row.rec.vehicles[i] = {runtime::FromMsg(m.p_m()),   runtime::FromMsg(m.pd_m()),      runtime::FromMsg(m.e_m()),
                         runtime::FromMsg(m.ec_m()),  runtime::FromMsg(m.s()),         runtime::FromMsg(m.tau_mps2()),
                         runtime::FromMsg(m.tau_s_mps2()), runtime::FromMsg(m.tau_f_mps2()), runtime::FromMsg(m.u_mps2())};
  Flush();
}

void MonitorApp::Flush() {
  for (;;) {
    auto it = rows_.begin();
    if (it == rows_.end()) return;
    // A row is final when complete, or when every vehicle it lacks has
    // already sent a later step: agents handle steps in order, so it can no
    // longer complete (real-time mode skips steps; lockstep never does).
    bool final_row = true;
    for (size_t i = 0; i < n_ && final_row; ++i) {
      final_row = it->second.have[i] || (latest_[i] >= 0 && static_cast<uint64_t>(latest_[i]) > it->first);
    }
    if (!final_row) return;
    incomplete_ += it->first - next_;  // steps of which nothing arrived at all
    if (it->second.count == n_) {
      csv_->Write(it->second.rec);
      records_.push_back(it->second.rec);
      PrintStatus(it->second.rec);
    } else {
      ++incomplete_;
    }
    next_ = it->first + 1;
    rows_.erase(it);
    last_progress_ = Clock::now();
    cv_.notify_all();
  }
}

void MonitorApp::PrintStatus(const engine::StepRecord& r) {
  if (r.t_s + 1e-9 < next_print_s_ && r.step != last_step_) return;
  next_print_s_ = r.t_s + 5.0;
  double worst_e = 0.0, worst_ec = 0.0;
  for (const engine::VehicleSample& v : r.vehicles) {
    worst_e = std::max(worst_e, v.e.cwiseAbs().maxCoeff());
    worst_ec = std::max(worst_ec, v.ec.cwiseAbs().maxCoeff());
  }
  // Running chattering figure: mean total variation of tau over the last second.
  const size_t window = static_cast<size_t>(1.0 / s_.scenario.timing.control_period_s) + 1;
  double tv = 0.0;
  if (records_.size() >= 2) {
    const size_t from = records_.size() > window ? records_.size() - window : 0;
    for (size_t i = 0; i < n_; ++i) {
      for (int a = 0; a < 3; ++a) {
        std::vector<double> x;
        for (size_t k = from; k < records_.size(); ++k) x.push_back(records_[k].vehicles[i].tau[a]);
        tv += core::TotalVariationPerSecond(x, s_.scenario.timing.control_period_s);
      }
    }
    tv /= 3.0 * n_;
  }
  uint64_t rejected = 0;
  for (size_t i = 0; i < n_; ++i) rejected += rejected_[i] + agent_rejected_[i];
  char line[256];
  std::snprintf(line, sizeof line, "t = %7.2f s  worst |e| = %8.4f m  worst |e^c| = %8.4f m  TV(tau) 1 s = %8.4f  rejected %llu  incomplete %llu",
                r.t_s, worst_e, worst_ec, tv, static_cast<unsigned long long>(rejected),
                static_cast<unsigned long long>(incomplete_));
  std::cout << line << std::endl;
}

int MonitorApp::Run() {
  std::vector<runtime::Party> parties;
  for (size_t i = 0; i < n_; ++i) {
    parties.push_back(runtime::MatchedAtLeast([this, i] { return telemetry_subs_[i]->matched(); }, 1,
                                              "agent " + std::to_string(i + 1)));
  }
  if (!runtime::WaitForParties(parties, *status_, "monitor", o_.startup_timeout_s)) return runtime::kExitRuntime;
  status_->Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  last_progress_ = Clock::now();
  const auto limit = [&] { return next_ > 0 ? o_.step_timeout_s : o_.startup_timeout_s; };
  const auto stalled = [&] {
    std::ostringstream msg;
    msg << "monitor: no complete telemetry for step " << next_ << " within " << limit() << " s; missing vehicle";
    const auto it = rows_.find(next_);
    for (size_t i = 0; i < n_; ++i) {
      if (it == rows_.end() || !it->second.have[i]) msg << " " << i + 1;
    }
    return msg.str();
  };
  const auto done = [&] { return next_ > static_cast<uint64_t>(last_step_); };
  if (!runtime::Watch(lock, cv_, *status_, done, limit, last_progress_, stalled)) return runtime::kExitRuntime;
  const std::vector<engine::StepRecord> records = records_;
  lock.unlock();
  const engine::Summary sum = engine::Summarize(records, s_.scenario.timing.control_period_s);
  std::ostringstream health;
  health << "  \"health\": {\"incomplete_steps\": " << incomplete_ << ", \"vehicles\": [";
  for (size_t i = 0; i < n_; ++i) {
    health << (i ? ", " : "") << "{\"id\": " << i + 1 << ", \"telemetry_received\": " << received_[i]
           << ", \"telemetry_rejected\": " << rejected_[i] << ", \"agent_rejected\": " << agent_rejected_[i] << "}";
  }
  health << "]}";
  engine::WriteFileAtomically(o_.out + "/summary.json",
                              engine::SummaryJson(sum, engine::SummaryHeader(s_, o_.realtime_factor > 0 ? "dds-realtime" : "dds-lockstep") +
                                                           ",\n" + health.str()));
  csv_->Commit();
  status_->Publish(runtime::RunState::kDone);
  std::cout << "monitor: done; max |e| over the last 20% = " << sum.max_abs_e_tail_m
            << " m, RMS e over the last 40% = " << sum.rms_e_steady_m << " m, mean TV(tau) = " << sum.mean_tv_tau_per_s
            << "; wrote " << o_.out << "/timeseries.csv and summary.json" << std::endl;
  return runtime::kExitOk;
}

}  // namespace swarm::monitor
