#include "monitor/monitor_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "core/chattering.h"
#include "dds/topics.h"
#include "engine/cmdline/log.h"
#include "engine/outputs/summary.h"
#include "engine/report/report.h"
#include "runtime/security_grants.h"
#include "runtime/convert.h"

namespace swarm::monitor {

using runtime::Clock;

namespace {
std::string Seconds(Clock::duration d) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", std::chrono::duration<double>(d).count());
  return b;
}
}  // namespace

MonitorApp::MonitorApp(const engine::LoadedScenario& scenario, const runtime::Options& options)
    : s_(scenario),
      o_(options),
      n_(scenario.scenario.vehicles.size()),
      layout_(runtime::Layout::Parse("--layout", options.layout, static_cast<uint32_t>(n_))),
      last_step_(scenario.scenario.timing.control_steps()),
      rows_(n_, static_cast<uint64_t>(last_step_), scenario.scenario.network, scenario.scenario.timing.control_period_s),
      assumptions_(scenario.scenario) {
  rejected_.assign(n_, 0);
  agent_rejected_now_.assign(n_, 0);
  agent_rejected_base_.assign(n_, 0);
  for (size_t i = 0; i < n_; ++i) {
    std::vector<uint32_t>& ids = neighbour_ids_.emplace_back();
    for (int j : s_.scenario.graph->neighbours(static_cast<int>(i))) ids.push_back(static_cast<uint32_t>(j + 1));
  }
  agent_rejected_.assign(n_, 0);
  plant_health_.assign(n_, {0, 0, 0});
  last_state_step_.assign(n_, -1);
  engine::MakeRunDirectories(o_.out, o_.out);
  runlog::Header header;
  header.set_software_version(SWARM_VERSION);
  header.set_run_id(o_.run_id);
  header.set_mode(o_.realtime_factor > 0 ? "dds-realtime" : "dds-lockstep");
  header.set_scenario_name(s_.scenario.name);
  header.set_scenario_file(s_.path);
  header.set_scenario_fnv1a64(s_.hash);
  header.set_scenario_text(s_.text);
  header.set_controller(core::ControllerName(s_.scenario.controller.type));
  header.set_vehicles(static_cast<uint32_t>(n_));
  header.set_control_period_s(s_.scenario.timing.control_period_s);
  log_ = std::make_unique<engine::RunLogWriter>(o_.out + "/run.swlog", header);
  results_ = std::make_unique<engine::RunResults>(o_.out, s_, o_.summary);
  trace_ = std::make_unique<engine::ReportTrace>(static_cast<int>(n_));
  // WriteRolling's window, lround(1 / period) + 1 rows, is at least
  // PrintStatus's, floor(1 / period) + 1.
  keep_rows_ = static_cast<size_t>(std::max(std::lround(1.0 / s_.scenario.timing.control_period_s), 0L)) + 1;
  rolling_ << "t,tau_tv_per_s,tau_sign_changes_per_s,tau_ripple_rms,tau_hf_fraction,"
              "u_tv_per_s,u_sign_changes_per_s,u_ripple_rms,u_hf_fraction\n";
  started_ = Clock::now();
  runtime::SetAgentGroupNames(runtime::AgentGroupNames(layout_));
  participant_ = std::make_unique<dds::Participant>(runtime::MakeParticipantConfig(o_, "swarm_monitor", runtime::kMonitorIdentity));
  status_ = std::make_unique<runtime::StatusBoard>(*participant_, runtime::kMonitorStatusId, runtime::Role::kMonitor,
                                                   runtime::MakeIdentity(s_, o_),
                                                   [this](const msg::Status& st) { OnStatus(st); });
  std::vector<uint32_t> watched{runtime::kPlantStatusId, runtime::kLeaderStatusId};
  // In real time a lost agent is the plant's to judge (its states' lost
  // flag), unless --fatal-loss; in lockstep one gone agent ends the run.
  if (o_.realtime_factor <= 0.0 || o_.fatal_loss) {
    for (size_t g = 0; g < layout_.size(); ++g) watched.push_back(layout_.Name(g));  // one status per agent process
  }
  status_->Watch(watched);
  for (size_t g = 0; g < layout_.size(); ++g) {
    telemetry_subs_.push_back(std::make_unique<dds::Reader<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>>(
        *participant_, dds::TelemetryTopic(layout_.Name(g)), dds::kMoveSamples,
        [this, g](msg::TelemetryBatch&& b) {
          // Its telemetry is the agent process's heartbeat: on receipt, however
          // far behind the work is.
          if (b.id() == layout_.Name(g) &&
              std::any_of(b.records().begin(), b.records().end(), [&](const msg::Telemetry& m) { return Ours(g, m); })) {
            status_->Alive(layout_.Name(g));
          }
          // Moved, not copied, into the job (a batch of 100 vehicles is 80 kB).
          work_.Post([this, g, b = std::move(b)] { OnTelemetryBatch(g, b); });
        },
        dds::kLogReaderProfile));
  }
  fleet_sub_ = std::make_unique<dds::Reader<msg::FleetState, msg::FleetStatePubSubType>>(
      *participant_, dds::FleetTopic(), dds::kMoveSamples,
      [this](msg::FleetState&& m) { work_.Post([this, m = std::move(m)] { OnFleet(m); }); },
      dds::kLogReaderProfile);
}

MonitorApp::~MonitorApp() {
  telemetry_subs_.clear();
  fleet_sub_.reset();
  work_.Stop();  // after the readers: nothing is posted any more
  status_.reset();
}

double MonitorApp::WallS() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

runlog::Record* MonitorApp::NewRecord(const char* rejected, double wall_s) {
  arena_.Reset();  // keeps its first block: no allocation per record
  record_ = google::protobuf::Arena::CreateMessage<runlog::Record>(&arena_);
  record_->set_wall_s(wall_s);
  if (rejected != nullptr) record_->set_rejected(rejected);
  return record_;
}

void MonitorApp::LogTelemetry(const msg::Telemetry& m, const engine::VehicleSample& v, const char* rejected,
                              double wall_s) {
  runlog::Telemetry* t = NewRecord(rejected, wall_s)->mutable_telemetry();
  t->set_id(m.id());
  t->set_step(m.step());
  t->set_t_s(m.t_s());
  engine::ToLog(v, t);
  t->set_rejected_samples(m.rejected_samples());
  for (uint32_t j : runtime::LinksOf(m, neighbour_ids_[m.id() >= 1 && m.id() <= n_ ? m.id() - 1 : 0]).dropped) {
    t->add_dropped_neighbours(j);
  }
  t->set_leader_age_steps(m.leader_age_steps());
  t->set_messages_delivered(m.messages_delivered());
  t->set_messages_lost(m.messages_lost());
  t->set_messages_late(m.messages_late());
  log_->Write(record_);
}

void MonitorApp::OnFleet(const msg::FleetState& m) {
  const size_t size = m.vehicles().size();
  const bool whole = size > 0 && size % n_ == 0 && m.first_id() == 1;
  // More than dds::kFleetStatesMax vehicles: slices of one step.
  const bool slice = n_ > dds::kFleetStatesMax && size > 0 && m.first_id() >= 1 && m.first_id() - 1 + size <= n_;
  if (!whole && !slice) {
    // Not whole steps of this scenario's fleet, nor a slice of one: nothing
    // in it can be attributed; counted.
    std::lock_guard<std::mutex> lock(mu_);
    ++rejected_fleet_;
    return;
  }
  // Both locks once for the sample, and one time for all its records (the
  // time it was logged): per state, they showed in the monitor's profile.
  std::lock_guard<std::mutex> lock(mu_);
  {
    std::lock_guard<std::mutex> log_lock(log_mu_);
    const double wall_s = WallS();
    for (size_t k = 0; k < size; ++k) OnState((m.first_id() - 1 + k) % n_, m.vehicles()[k], wall_s);
  }
  // Steps at which no vehicle controls have no telemetry to finish them.
  Flush();
}

void MonitorApp::OnState(size_t i, const msg::VehicleState& m, double wall_s) {
  const char* why = m.id() != i + 1 ? "unknown id" : (!runtime::Finite(m) ? "not finite" : nullptr);
  runlog::VehicleState* v = NewRecord(why, wall_s)->mutable_state();
  v->set_id(m.id());
  v->set_step(m.step());
  v->set_t_s(m.t_s());
  engine::ToLog(runtime::FromMsg(m.p_m()), v->mutable_p_m());
  engine::ToLog(runtime::FromMsg(m.v_mps()), v->mutable_v_mps());
  engine::ToLog(runtime::FromMsg(m.a_mps2()), v->mutable_a_mps2());
  v->set_speed_mps(m.speed_mps());
  v->set_chi_rad(m.chi_rad());
  v->set_gamma_rad(m.gamma_rad());
  v->set_rejected_commands(m.rejected_commands());
  v->set_late_commands(m.late_commands());
  v->set_missed_commands(m.missed_commands());
  engine::ToLog(runtime::FromMsg(m.b_wind_mps2()), v->mutable_b_wind_mps2());
  v->set_held_thrust_minus_drag_per_mass_mps2(m.held_thrust_minus_drag_per_mass_mps2());
  v->set_held_load_factor(m.held_load_factor());
  v->set_held_bank_rad(m.held_bank_rad());
  v->set_lost(m.lost());
  v->set_losses(m.losses());
  log_->Write(record_);
  if (why != nullptr) {
    ++rejected_[i];
    return;
  }
  for (const std::string& w : assumptions_.Add(i, static_cast<long>(m.step()), m.t_s(), runtime::FromMsg(m.b_wind_mps2()),
                                               runtime::FromMsg(m.v_mps()), runtime::FromMsg(m.a_mps2()))) {
    engine::log::Warn("monitor: " + w);
  }
  last_state_step_[i] = std::max(last_state_step_[i], static_cast<long>(m.step()));
  rows_.PlantSays(i, m.step(), m.lost(), m.losses());
  plant_health_[i] = {m.rejected_commands(), m.late_commands(), m.missed_commands()};
}

void MonitorApp::OnStatus(const msg::Status& st) {
  {
    // Only the log's mutex: this runs synchronously inside Publish() for the
    // monitor's own status, which may be called with mu_ held.
    std::lock_guard<std::mutex> lock(log_mu_);
    runlog::Status* r = NewRecord(nullptr, WallS())->mutable_status();
    r->set_id(st.id());
    r->set_role(st.role());
    r->set_state(st.state());
    r->set_message(st.message().to_string());
    log_->Write(record_);
  }
  cv_.notify_all();
}

bool MonitorApp::Ours(size_t g, const msg::Telemetry& m) const {
  return m.id() >= 1 && m.id() <= n_ && layout_.GroupOf(m.id()) == g;
}

void MonitorApp::OnTelemetryBatch(size_t g, const msg::TelemetryBatch& b) {
  std::lock_guard<std::mutex> lock(mu_);
  if (b.id() != layout_.Name(g) || b.records().empty()) {
    ++rejected_batches_;  // not group g's batch, or nothing in it: none of it can be attributed
    return;
  }
  {
    std::lock_guard<std::mutex> log_lock(log_mu_);
    const double wall_s = WallS();  // the batch's records were logged at one time
    for (const msg::Telemetry& m : b.records()) {
      const bool ours = Ours(g, m);
      // A record of a vehicle of another group: refused (as foreign) and counted with the group's first.
      const size_t i = ours ? m.id() - 1 : layout_.Name(g) - 1;
      OnTelemetry(i, m, wall_s);
    }
  }
  Flush();
}

void MonitorApp::OnTelemetry(size_t i, const msg::Telemetry& m, double wall_s) {
  const engine::VehicleSample v = runtime::SampleOf(m);
  const RowAssembler::Verdict verdict =
      rows_.Offer(i, m.id(), m.step(), runtime::Finite(m), m.t_s(), v, runtime::LinksOf(m, neighbour_ids_[i]));
  LogTelemetry(m, v, RowAssembler::Why(verdict), wall_s);
  if (verdict != RowAssembler::Verdict::kAccepted) {
    ++rejected_[i];
    return;
  }
  // A restarted agent counts from zero again: add what the earlier process counted.
  if (m.rejected_samples() < agent_rejected_now_[i]) agent_rejected_base_[i] += agent_rejected_now_[i];
  agent_rejected_now_[i] = m.rejected_samples();
  agent_rejected_[i] = agent_rejected_base_[i] + agent_rejected_now_[i];
}

void MonitorApp::Flush() {
  std::vector<engine::StepRecord> final_rows = rows_.TakeFinal();
  if (final_rows.empty() && rows_.next() == flushed_next_) return;
  for (engine::StepRecord& r : final_rows) {
    // Its CSV row and figures now, so that no row is kept to the end (a
    // large run's rows took gigabytes): the formatting competes with the
    // lockstep for the CPU, but it no longer runs alone on one core after it.
    results_->Add(r);
    trace_->Add(r);
    records_.push_back(std::move(r));
    while (records_.size() > keep_rows_) records_.pop_front();
    PrintStatus(records_.back());
    WriteRolling(records_.back());
    WatchLiveGraph(records_.back());
  }
  flushed_next_ = rows_.next();
  last_progress_ = Clock::now();
  // Run() waits for the last row; it looks at the progress every 50 ms of
  // its own. Woken at every flush, it could take mu_ from under this thread.
  if (rows_.done()) cv_.notify_all();
}

void MonitorApp::WatchLiveGraph(const engine::StepRecord& r) {
  // As the run goes (docs/network.md): the live graph of this row, as the
  // summary worked it out (results_ has just taken the row; its eigenvalues
  // again only when its links changed); a warning when it splits, leaves a
  // vehicle cut off from the leader or H_live loses definiteness, a note
  // when that ends. The summary has the totals.
  const engine::LiveGraph* g = results_->live_graph();
  if (g == nullptr) return;
  const bool split = engine::IsSplit(*g), cut = engine::IsCutOff(*g), not_pd = engine::IsNotPositiveDefinite(*g);
  if (split == live_split_ && cut == live_cut_ && not_pd == live_not_pd_) return;
  char at[64];
  std::snprintf(at, sizeof at, " at t = %.2f s", r.t_s);
  const auto say = [&](bool now, bool& was, const std::string& what) {
    if (now == was) return;
    was = now;
    (now ? engine::log::Warn : engine::log::Info)("monitor: " + std::string(now ? "" : "no longer: ") + what + at);
  };
  say(split, live_split_, "the live graph is split (algebraic connectivity 0)");
  std::string who;
  for (int i : g->cut_off) who += " " + std::to_string(i + 1);
  say(cut, live_cut_, "vehicles cut off from the leader (no fresh leader state, nor a live path to one):" + who);
  say(not_pd, live_not_pd_, "H of the live graph is not positive definite (symmetric part)");
}

void MonitorApp::WriteRolling(const engine::StepRecord& r) {
  // Every simulated second: the four chattering metrics of tau and u over the
  // last second, averaged over vehicles and axes (chattering_rolling.csv).
  const double period = s_.scenario.timing.control_period_s;
  const long per_second = std::lround(1.0 / period);
  if (per_second <= 0 || r.step == 0 || r.step % per_second != 0 || records_.size() < 2) return;
  const size_t window = static_cast<size_t>(per_second) + 1;
  const size_t from = records_.size() > window ? records_.size() - window : 0;
  core::ChatteringMetrics tau{}, u{};
  std::vector<double> x, y;
  double m = 0.0;  // vehicle-axes counted: a vehicle that did not control in the window is left out
  for (size_t i = 0; i < n_; ++i) {
    bool active = true;
    for (size_t k = from; k < records_.size() && active; ++k) active = !engine::IsInactive(records_[k].vehicles[i]);
    if (!active) continue;
    for (int a = 0; a < 3; ++a) {
      x.clear();
      y.clear();
      for (size_t k = from; k < records_.size(); ++k) {
        x.push_back(records_[k].vehicles[i].tau_mps2[a]);
        y.push_back(records_[k].vehicles[i].u_mps2[a]);
      }
      m += 1.0;
      const core::ChatteringMetrics mt = core::ComputeChattering(x, period, 0.2);
      const core::ChatteringMetrics mu = core::ComputeChattering(y, period, 0.2);
      tau.total_variation_per_s += mt.total_variation_per_s;
      tau.sign_changes_per_s += mt.sign_changes_per_s;
      tau.ripple_rms += mt.ripple_rms;
      tau.high_frequency_fraction += mt.high_frequency_fraction;
      u.total_variation_per_s += mu.total_variation_per_s;
      u.sign_changes_per_s += mu.sign_changes_per_s;
      u.ripple_rms += mu.ripple_rms;
      u.high_frequency_fraction += mu.high_frequency_fraction;
    }
  }
  if (m == 0.0) m = 1.0;
  char line[512];
  std::snprintf(line, sizeof line, "%.17g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.t_s,
                tau.total_variation_per_s / m, tau.sign_changes_per_s / m, tau.ripple_rms / m,
                tau.high_frequency_fraction / m, u.total_variation_per_s / m, u.sign_changes_per_s / m,
                u.ripple_rms / m, u.high_frequency_fraction / m);
  rolling_ << line;
}

void MonitorApp::PrintStatus(const engine::StepRecord& r) {
  if (r.t_s + 1e-9 < next_print_s_ && r.step != last_step_) return;
  next_print_s_ = r.t_s + 5.0;
  double worst_e = 0.0, worst_ec = 0.0;
  for (const engine::VehicleSample& v : r.vehicles) {
    worst_e = std::max(worst_e, v.e_m.cwiseAbs().maxCoeff());
    worst_ec = std::max(worst_ec, v.ec_m.cwiseAbs().maxCoeff());
  }
  // Running chattering figures: mean total variation of tau and u over the last second.
  const size_t window = static_cast<size_t>(1.0 / s_.scenario.timing.control_period_s) + 1;
  double tv = 0.0, tv_u = 0.0;
  if (records_.size() >= 2) {
    const size_t from = records_.size() > window ? records_.size() - window : 0;
    std::vector<double> x, y;
    double m = 0.0;
    for (size_t i = 0; i < n_; ++i) {
      bool active = true;
      for (size_t k = from; k < records_.size() && active; ++k) active = !engine::IsInactive(records_[k].vehicles[i]);
      if (!active) continue;  // not controlling in the last second
      for (int a = 0; a < 3; ++a) {
        x.clear();
        y.clear();
        for (size_t k = from; k < records_.size(); ++k) {
          x.push_back(records_[k].vehicles[i].tau_mps2[a]);
          y.push_back(records_[k].vehicles[i].u_mps2[a]);
        }
        tv += core::TotalVariationPerSecond(x, s_.scenario.timing.control_period_s);
        tv_u += core::TotalVariationPerSecond(y, s_.scenario.timing.control_period_s);
        m += 1.0;
      }
    }
    tv /= std::max(m, 1.0);
    tv_u /= std::max(m, 1.0);
  }
  uint64_t rejected = 0;
  for (size_t i = 0; i < n_; ++i) {
    rejected += rejected_[i] + agent_rejected_[i] + std::get<0>(plant_health_[i]);
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "t = %7.2f s  worst |e| = %8.4f m  worst |e^c| = %8.4f m  TV(tau) 1 s = %8.4f  TV(u) 1 s = %8.3f  "
                "rejected %llu  incomplete %llu",
                r.t_s, worst_e, worst_ec, tv, tv_u, static_cast<unsigned long long>(rejected),
                static_cast<unsigned long long>(rows_.incomplete()));
  engine::log::Info(line);
}

int MonitorApp::Run() {
  std::vector<runtime::Party> parties;
  for (size_t g = 0; g < layout_.size(); ++g) {
    parties.push_back(runtime::MatchedAtLeast([this, g] { return telemetry_subs_[g]->matched(); }, 1,
                                              "the agent process of vehicles " + runtime::IdRanges(layout_.group(g))));
  }
  parties.push_back(runtime::MatchedAtLeast([this] { return fleet_sub_->matched(); }, 1, "the plant (swarm/fleet)"));
  runtime::WaitForParties(parties, *status_, "monitor", o_.startup_timeout_s);
  status_->Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  last_progress_ = Clock::now();
  // Telemetry comes in batches: in real time at a slow factor one batch can
  // take longer than the step timeout to fill, so allow twice that.
  const double batch_wall_s = o_.realtime_factor > 0.0 ? 2.0 * dds::kTelemetryBatchSteps *
                                                             s_.scenario.timing.control_period_s / o_.realtime_factor
                                                       : 0.0;
  const auto limit = [&] {
    return rows_.next() > 0 ? std::max(runtime::WaiterStepTimeout_s(o_), batch_wall_s) : o_.startup_timeout_s;
  };
  const auto stalled = [&] {
    std::ostringstream msg;
    msg << "monitor: no complete telemetry for step " << rows_.next() << " within " << limit() << " s; missing vehicle";
    for (size_t i = 0; i < n_; ++i) {
      if (rows_.Expected(rows_.next(), i) && !rows_.Has(rows_.next(), i)) msg << " " << i + 1;
    }
    return msg.str();
  };
  const auto done = [&] { return rows_.done(); };
  runtime::Watch(lock, cv_, *status_, done, limit, last_progress_, stalled);
  lock.unlock();
  const Clock::time_point rows_done = Clock::now();  // what follows is the outputs' time (the last line says it)
  // The plant's counts come with each vehicle's state; wait briefly for the
  // final states so the health figures are complete (lockstep sends them
  // before the last commands can arrive).
  for (int k = 0; k < 100; ++k) {
    std::unique_lock<std::mutex> l(mu_);
    bool all = true;
    for (size_t i = 0; i < n_; ++i) all = all && last_state_step_[i] >= last_step_;
    if (all) break;
    l.unlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> relock(mu_);
  uint64_t plant_rejected = 0, plant_late = 0, plant_missed = 0, agents_rejected = 0, monitor_rejected = 0;
  engine::Json vehicles = engine::Json::array();
  for (size_t i = 0; i < n_; ++i) {
    const auto& [pr, pl, pm] = plant_health_[i];
    plant_rejected += pr;
    plant_late += pl;
    plant_missed += pm;
    agents_rejected += agent_rejected_[i];
    monitor_rejected += rejected_[i];
    vehicles.push_back({{"id", i + 1},
                        {"telemetry_received", rows_.received(i)},
                        {"telemetry_rejected", rejected_[i]},
                        {"steps_missing", rows_.missing(i)},
                        {"agent_rejected", agent_rejected_[i]},
                        {"plant_rejected_commands", pr},
                        {"plant_late_commands", pl},
                        {"plant_missed_commands", pm}});
  }
  monitor_rejected += rejected_fleet_ + rejected_batches_;
  // What the leader and the other processes said they rejected, in their
  // latest status (msg::Status::rejected) as of now: the leader's clock and
  // followed-vehicle samples (and statuses of other runs); the statuses of
  // other runs that the plant, the agent processes and the monitor refused.
  const uint64_t leader_rejected = status_->RejectedBy(runtime::kLeaderStatusId);
  uint64_t status_rejected = status_->foreign() + status_->RejectedBy(runtime::kPlantStatusId);
  for (size_t g = 0; g < layout_.size(); ++g) status_rejected += status_->RejectedBy(layout_.Name(g));
  // Degraded (docs/dds.md): anything a perfect run never has. Every threshold
  // is zero: in lockstep each of these counts is 0 unless something went
  // wrong, and each one means the result may not be the scenario's.
  std::vector<std::string> reasons;
  const auto reason = [&](uint64_t count, const std::string& what) {
    if (count > 0) reasons.push_back(std::to_string(count) + " " + what);
  };
  reason(rows_.incomplete(), "steps incomplete (rows missing from timeseries.csv)");
  reason(plant_missed, "commands missed by the plant (not there in time; the previous one was held)");
  reason(plant_late, "commands that reached the plant after their step");
  reason(plant_rejected, "commands rejected by the plant (NaN/Inf, wrong id, duplicate, future step)");
  reason(agents_rejected, "input samples rejected by the agents");
  reason(monitor_rejected, "samples rejected by the monitor");
  reason(leader_rejected, "samples rejected by the leader (implausible clock, bad followed state, another run's status)");
  reason(status_rejected, "status samples of another run rejected");
  // A sample's work that threw (logged as it happened): its records may be missing.
  reason(work_.failed(), "of the monitor's sample jobs failed (monitor.log says why; their samples may be missing)");
  for (const RowAssembler::Loss& l : rows_.losses()) {
    // An unplanned loss (real time) is a degradation; a planned fault is the experiment.
    const double period = s_.scenario.timing.control_period_s;
    std::ostringstream r;
    r << "vehicle " << l.index + 1 << " lost from t = " << l.from * period << " s (its agent silent; the plant held its last command)";
    if (l.back >= 0) r << ", back at t = " << l.back * period << " s";
    reasons.push_back(r.str());
  }
  std::string degraded;
  for (const std::string& r : reasons) degraded += (degraded.empty() ? "" : "; ") + r;
  const std::string mode = o_.realtime_factor > 0 ? "dds-realtime" : "dds-lockstep";
  engine::Json header = engine::SummaryHeader(s_, mode);
  // The identity every process announced: the run id and the scenario they all loaded.
  engine::Json agreed = engine::Json::array();
  for (uint32_t id : status_->Agreeing()) agreed.push_back(runtime::StatusName(id));
  header["run_id"] = o_.run_id;
  header["processes_agreed"] = {{"scenario_fnv1a64", s_.hash}, {"version", SWARM_VERSION}, {"processes", agreed}};
  header["health"] = {{"status", reasons.empty() ? "ok" : "degraded"},
                      {"reasons", reasons},
                      {"incomplete_steps", rows_.incomplete()},
                      {"log_records", log_->written()},
                      {"fleet_rejected", rejected_fleet_},
                      {"telemetry_batches_rejected", rejected_batches_},
                      {"plant_missed_commands", plant_missed},
                      {"plant_late_commands", plant_late},
                      {"plant_rejected_commands", plant_rejected},
                      {"agents_rejected_samples", agents_rejected},
                      {"monitor_rejected_samples", monitor_rejected},
                      {"leader_rejected_samples", leader_rejected},
                      {"status_samples_rejected", status_rejected},
                      {"vehicles", vehicles}};
  const core::AssumptionFigures assumptions = assumptions_.Figures();
  header["assumptions"] = engine::AssumptionsToJson(assumptions);
  if (assumptions.checked && !assumptions.held()) engine::log::Warn("monitor: " + engine::AssumptionsSentence(assumptions));
  const Clock::time_point summary_from = Clock::now();
  {
    // The run log first: one that could not be written whole (a full disk)
    // fails the run here, before summary.json says anything of it.
    std::lock_guard<std::mutex> log_lock(log_mu_);
    log_->Close();
  }
  const engine::Summary sum = results_->Finish(header);
  for (const std::string& w : sum.network.warnings) engine::log::Warn("monitor: " + w);
  engine::WriteFileAtomically(o_.out + "/chattering_rolling.csv", rolling_.str());
  {
    std::lock_guard<std::mutex> log_lock(log_mu_);
    log_->Commit();
  }
  std::ostringstream description;
  description << "Scenario `" << s_.scenario.name << "` (`" << s_.path << "`, FNV-1a " << s_.hash << "), controller `"
              << core::ControllerName(s_.scenario.controller.type) << "`, " << n_ << " vehicles, " << mode
              << " over DDS (leader, plant, agents and monitor as separate processes), run `" << o_.run_id
              << "`.\n\nHealth: **" << (reasons.empty() ? std::string("ok") : "DEGRADED: " + degraded) << "**. " << rows_.incomplete() << " incomplete steps; plant "
              << plant_rejected << " rejected, " << plant_late << " late, " << plant_missed
              << " missed commands; full counts in summary.json. Every sample the monitor saw is in run.swlog ("
              << log_->written() << " records; `swarm log run.swlog`).\n\n" << engine::AssumptionsSentence(assumptions);
  const Clock::time_point report_from = Clock::now();
  try {
    engine::WriteReport(o_.out, "Run " + s_.scenario.name + " (" + core::ControllerName(s_.scenario.controller.type) + ")",
                        description.str(), sum, *trace_, results_->csv_index());
  } catch (const std::exception& e) {
    engine::log::Warn(std::string("monitor: no report: ") + e.what());  // the data files are complete
  }
  const Clock::time_point report_done = Clock::now();
  status_->Publish(runtime::RunState::kDone, reasons.empty() ? "" : "degraded: " + degraded);
  if (!reasons.empty()) {
    // It is the last word of a degraded run for whoever started the monitor.
    engine::log::Warn("monitor: DEGRADED run (summary.json health): " + degraded);
  }
  std::ostringstream last;
  last << "monitor: done; max |e| over the last 20% = " << sum.max_abs_e_tail_m
       << " m, RMS e over the last 40% = " << sum.rms_e_steady_m << " m, mean TV(tau) = " << sum.mean_tv_tau_per_s
       << "; wrote " << o_.out << "/timeseries.csv and summary.json (samples waiting for the monitor's work: at most "
       << work_.peak() << "); after the last row: final states " << Seconds(summary_from - rows_done)
       << " s, summary.json and files " << Seconds(report_from - summary_from) << " s, report "
       << Seconds(report_done - report_from) << " s";
  engine::log::Info(last.str());
  return reasons.empty() || o_.allow_degraded ? runtime::kExitOk : runtime::kExitDegraded;
}

}  // namespace swarm::monitor
