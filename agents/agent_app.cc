#include "agents/agent_app.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "dds/topics.h"
#include "engine/engine.h"
#include "runtime/convert.h"

namespace swarm::agents {

using runtime::Clock;

AgentApp::AgentApp(const engine::LoadedScenario& scenario, const runtime::Options& options, uint32_t id,
                   dds::Participant& participant, LocalBus& bus)
    : s_(scenario),
      o_(options),
      id_(id),
      index_(static_cast<int>(id) - 1),
      agent_([&]() {
        if (id < 1 || id > scenario.scenario.vehicles.size()) {
          throw std::invalid_argument("--id " + std::to_string(id) + ": the scenario has vehicles 1.." +
                                      std::to_string(scenario.scenario.vehicles.size()));
        }
        return engine::MakeAgent(scenario.scenario, static_cast<int>(id) - 1);
      }()),
      bus_(bus),
      last_step_(scenario.scenario.timing.control_steps()) {
  for (int j : agent_.neighbour_indices()) neighbour_ids_.push_back(static_cast<uint32_t>(j + 1));
  received_from_.assign(neighbour_ids_.size(), 0);
  heard_from_.assign(neighbour_ids_.size(), Clock::now());
  status_ = std::make_unique<runtime::StatusBoard>(participant, id, runtime::Role::kAgent,
                                                   runtime::MakeIdentity(scenario, options),
                                                   [this](const msg::Status&) { cv_.notify_all(); });
  std::vector<uint32_t> watched{runtime::kPlantStatusId, runtime::kLeaderStatusId};
  if (o_.with_monitor) watched.push_back(runtime::kMonitorStatusId);
  status_->Watch(watched);
  error_pub_ = std::make_unique<dds::Writer<msg::TrackingError, msg::TrackingErrorPubSubType>>(participant, dds::ErrorTopic(id));
  command_pub_ = std::make_unique<dds::Writer<msg::Command, msg::CommandPubSubType>>(participant, dds::CommandTopic(id));
  telemetry_pub_ = std::make_unique<dds::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>>(participant, dds::TelemetryTopic(id), dds::kLogWriterProfile);
  telemetry_.id(id);
  // Neighbour-restricted subscriptions: one reader per neighbour's topic, none other;
  // a neighbour whose controller runs in this process is heard on the bus instead.
  for (size_t slot = 0; slot < neighbour_ids_.size(); ++slot) {
    const auto on_error = [this, slot](const msg::TrackingError& m) { Locked([&] { OnError(slot, m); }); };
    if (bus_.Hosts(neighbour_ids_[slot])) {
      bus_.Subscribe(neighbour_ids_[slot], on_error);
      error_subs_.push_back(nullptr);
    } else {
      error_subs_.push_back(std::make_unique<dds::Reader<msg::TrackingError, msg::TrackingErrorPubSubType>>(
          participant, dds::ErrorTopic(neighbour_ids_[slot]), on_error));
      ++remote_neighbours_;
    }
  }
  leader_sub_ = std::make_unique<dds::Reader<msg::LeaderBlock, msg::LeaderBlockPubSubType>>(
      participant, dds::LeaderTopic(), [this](const msg::LeaderBlock& m) { Locked([&] { OnLeader(m); }); });
  state_sub_ = std::make_unique<dds::Reader<msg::VehicleState, msg::VehicleStatePubSubType>>(
      participant, dds::StateTopic(id), [this](const msg::VehicleState& m) { Locked([&] { OnState(m); }); });
}

AgentApp::~AgentApp() { CloseReaders(); }

void AgentApp::CloseReaders() {
  // Readers first: no callback may run while the rest is destroyed.
  state_sub_.reset();
  leader_sub_.reset();
  error_subs_.clear();
}

template <class F>
void AgentApp::Locked(F&& f) {
  std::vector<msg::TrackingError> out;
  {
    std::lock_guard<std::mutex> lock(mu_);
    f();
    out.swap(outbox_);
  }
  for (const msg::TrackingError& m : out) bus_.Deliver(m);
}

AgentApp::Pending& AgentApp::At(uint64_t step) {
  Pending& p = pending_[step];
  if (p.neighbours.size() != neighbour_ids_.size()) p.neighbours.resize(neighbour_ids_.size());
  return p;
}

bool AgentApp::Acceptable(uint64_t step, bool finite, uint64_t lockstep_ahead) {
  // Stale (a step already completed), too far ahead, or not finite: rejected and counted.
  // In lockstep nothing can be more than `lockstep_ahead` steps ahead: kLockstepAhead
  // for a state or a neighbour's error, dds::kLeaderLeadSteps for a leader state (its
  // blocks run ahead of the plant). In real time this agent may lag behind the plant,
  // so any step up to the horizon is kept (older ones are dropped when a newer state
  // arrives).
  const uint64_t ahead = o_.realtime_factor > 0.0 ? static_cast<uint64_t>(last_step_) : lockstep_ahead;
  if (!finite || step < current_ || step > static_cast<uint64_t>(last_step_) || step > current_ + ahead || done_) {
    ++rejected_;
    return false;
  }
  return true;
}

void AgentApp::OnState(const msg::VehicleState& m) {
  if (m.id() != id_ || !Acceptable(m.step(), runtime::Finite(m), kLockstepAhead)) {
    if (m.id() != id_) ++rejected_;
    return;
  }
  if (m.step() > current_) {
    // Real-time mode: the plant moved on without this step; drop what is older.
    pending_.erase(pending_.begin(), pending_.lower_bound(m.step()));
    current_ = m.step();
  }
  At(m.step()).state = runtime::FromMsg(m);
  if (!have_first_state_) {
    have_first_state_ = true;  // the run has started: the step timeout counts from here
    last_progress_ = Clock::now();
  }
  Advance();
}

void AgentApp::OnLeader(const msg::LeaderBlock& block) {
  if (block.states().empty()) ++rejected_;  // carries nothing: not a valid sample
  // Each state stands on its own: a bad one is rejected and counted, the
  // others of the block are used.
  for (const msg::LeaderState& m : block.states()) {
    if (Acceptable(m.step(), runtime::Finite(m), dds::kLeaderLeadSteps)) At(m.step()).leader = runtime::FromMsg(m);
  }
  Advance();
}

void AgentApp::OnError(size_t slot, const msg::TrackingError& m) {
  if (m.id() != neighbour_ids_[slot]) {
    ++rejected_;  // unknown id on this neighbour's topic
    return;
  }
  heard_from_[slot] = Clock::now();
  if (!Acceptable(m.step(), runtime::Finite(m), kLockstepAhead)) return;
  ++received_from_[slot];
  At(m.step()).neighbours[slot] = runtime::FromMsg(m);
  Advance();
}

void AgentApp::Advance() {
  while (!done_) {
    auto it = pending_.find(current_);
    if (it == pending_.end()) return;
    Pending& p = it->second;
    const uint64_t k = current_;
    if (!p.track) {
      if (!p.state || !p.leader) return;
      p.track = agent_.Track(*p.state, *p.leader);
      const msg::TrackingError e = runtime::ToMsg(id_, k, p.leader->t_s, p.track->error);
      error_pub_->WriteReliably(e);  // neighbours in other processes
      outbox_.push_back(e);          // neighbours in this one, once mu_ is released
    }
    std::vector<core::ErrorTriple> nb;
    nb.reserve(p.neighbours.size());
    for (const auto& e : p.neighbours) {
      if (!e) return;
      nb.push_back(*e);
    }
    const core::ControlResult c = agent_.Control(cstate_, *p.track, nb, *p.state);
    const double t = p.leader->t_s;
    msg::Command cmd = runtime::ToMsg(id_, k, t, c.inputs, c.out.tau_mps2);
    if (o_.inject_nan_step >= 0 && static_cast<uint64_t>(o_.inject_nan_step) == k &&
        (o_.inject_nan_id == 0 || o_.inject_nan_id == id_)) {
      cmd.load_factor(std::numeric_limits<double>::quiet_NaN());  // test hook: a corrupt command
    }
    command_pub_->WriteReliably(cmd);
    msg::Telemetry& tm = telemetry_.records().emplace_back();
    tm.id(id_);
    tm.step(k);
    tm.t_s(t);
    tm.p_m(runtime::ToMsg(p.state->p_m));
    tm.pd_m(runtime::ToMsg(p.track->desired.p_m));
    tm.e_m(runtime::ToMsg(p.track->error.e));
    tm.ec_m(runtime::ToMsg(c.coupled.e));
    tm.s(runtime::ToMsg(c.out.s));
    tm.tau_mps2(runtime::ToMsg(c.out.tau_mps2));
    tm.tau_s_mps2(runtime::ToMsg(c.out.tau_s_mps2));
    tm.tau_f_mps2(runtime::ToMsg(c.out.tau_f_mps2));
    tm.u_mps2(runtime::ToMsg(c.out.u_mps2));
    tm.rejected_samples(rejected_);
    if (telemetry_.records().size() >= dds::kTelemetryBatchSteps || static_cast<long>(k) >= last_step_) SendTelemetry();
    cstate_ = c.out.next;
    pending_.erase(it);
    ++completed_;
    last_progress_ = Clock::now();
    if (static_cast<long>(k) >= last_step_) {
      done_ = true;
      cv_.notify_all();
      return;
    }
    current_ = k + 1;
  }
}

void AgentApp::SendTelemetry() {
  if (telemetry_.records().empty()) return;
  telemetry_pub_->write(telemetry_);
  telemetry_.records().clear();
}

std::string AgentApp::Missing() const {
  std::ostringstream o;
  o << "agent " << id_ << " stalled at step " << current_ << ": waiting for";
  const auto it = pending_.find(current_);
  bool any = false;
  if (it == pending_.end() || !it->second.state) o << " its state from the plant", any = true;
  if (it == pending_.end() || !it->second.leader) o << (any ? "," : "") << " the leader", any = true;
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
    if (it == pending_.end() || !it->second.neighbours[k]) {
      o << (any ? "," : "") << " the error of neighbour " << neighbour_ids_[k];
      if (error_subs_[k] &&  // a controller of this process cannot be gone alone
          (error_subs_[k]->gone() || runtime::Silent(*status_, neighbour_ids_[k], heard_from_[k], Clock::now()))) {
        o << " (agent " << neighbour_ids_[k] << " is gone)";
      }
      any = true;
    }
  }
  return o.str();
}

int AgentApp::Run() {
  // Wait for every party this agent exchanges data with. The graph is
  // undirected: the neighbours that read swarm/error/<i> over DDS are the
  // ones this agent hears over DDS.
  const std::string me = "agent " + std::to_string(id_);
  std::vector<runtime::Party> parties{
      runtime::MatchedAtLeast([&] { return state_sub_->matched(); }, 1, "the plant (swarm/state/" + std::to_string(id_) + ")"),
      runtime::MatchedAtLeast([&] { return leader_sub_->matched(); }, 1, "the leader"),
      runtime::MatchedAtLeast([&] { return command_pub_->matched(); }, 1, "the plant (swarm/command)"),
      runtime::MatchedAtLeast([&] { return error_pub_->matched(); }, static_cast<int>(remote_neighbours_),
                              "the neighbours' readers of swarm/error/" + std::to_string(id_))};
  if (o_.with_monitor) parties.push_back(runtime::MatchedAtLeast([&] { return telemetry_pub_->matched(); }, 1, "the monitor"));
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
    if (!error_subs_[k]) continue;  // on the bus: built with this process
    parties.push_back(runtime::MatchedAtLeast([&, k] { return error_subs_[k]->matched(); }, 1,
                                              "agent " + std::to_string(neighbour_ids_[k])));
  }
  {
    // Who is heard how: the integration test checks the split.
    const auto heard = [&](bool over_dds) {
      std::string list;
      for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
        if ((error_subs_[k] != nullptr) == over_dds) list += (list.empty() ? "" : " ") + std::to_string(neighbour_ids_[k]);
      }
      return "{" + list + "}";
    };
    // One write: controllers of one process print concurrently.
    std::cout << me + ": neighbours over DDS " + heard(true) + ", on the local bus " + heard(false) + "\n" << std::flush;
  }
  if (!runtime::WaitForParties(parties, *status_, me, o_.startup_timeout_s)) return runtime::kExitRuntime;
  status_->Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  last_progress_ = Clock::now();
  // Until the plant's first state arrives it may still wait for slower
  // processes (the leader's first block can come much earlier): use the
  // start-up timeout. The step timeout then counts from that first state
  // (OnState resets last_progress_), not from this agent's own start: with a
  // slow start-up the two can lie more than a step timeout apart.
  const auto limit = [&] { return have_first_state_ ? o_.step_timeout_s : o_.startup_timeout_s; };
  const bool finished = runtime::Watch(lock, cv_, *status_, [&] { return done_; }, limit, last_progress_,
                                       [&] { return Missing(); });
  if (!finished) return runtime::kExitRuntime;
  // The snapshot for the done line, while no listener can change it.
  std::ostringstream done;  // one write: controllers of one process print concurrently
  done << "agent " << id_ << ": done, " << completed_ << " of " << last_step_ + 1
       << " steps computed; rejected samples " << rejected_ << "; error samples received from neighbours:";
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) done << " " << neighbour_ids_[k] << "=" << received_from_[k];
  done << "\n";
  lock.unlock();
  command_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  telemetry_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  error_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  status_->Publish(runtime::RunState::kDone);
  std::cout << done.str() << std::flush;
  if (o_.with_monitor) runtime::AwaitMonitor(*status_, me);
  return runtime::kExitOk;
}

}  // namespace swarm::agents
