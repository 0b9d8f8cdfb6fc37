#include "agents/agent_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "dds/topics.h"
#include "engine/cmdline/log.h"
#include "engine/loop/engine.h"
#include "runtime/convert.h"

namespace swarm::agents {

using runtime::Clock;

AgentApp::AgentApp(const engine::LoadedScenario& scenario, const runtime::Options& options, uint32_t id,
                   LocalBus& bus, runtime::StatusBoard& status, GroupLink& link)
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
      link_(link),
      status_(status),
      last_step_(scenario.scenario.timing.control_steps()),
      period_(scenario.scenario.timing.control_period_s),
      steps_(scenario.scenario.network, static_cast<int>(id) - 1, agent_.neighbour_indices(),
             scenario.scenario.timing.control_period_s,
             StepAssembler::Limits{static_cast<uint64_t>(last_step_), kLockstepAhead, dds::kLeaderLeadSteps,
                                   options.realtime_factor > 0.0}),
      sensors_(scenario.scenario.sensors, static_cast<int>(id), scenario.scenario.timing.control_period_s) {
  for (int j : agent_.neighbour_indices()) neighbour_ids_.push_back(static_cast<uint32_t>(j + 1));
  received_from_.assign(neighbour_ids_.size(), 0);
  neighbour_silence_s_ = runtime::NeighbourSilenceS(o_, s_.scenario.timing.control_period_s);
  patience_ = runtime::WritePatience(o_, s_.scenario.timing.control_period_s);
  heard_from_.assign(neighbour_ids_.size(), Clock::now());
  telemetry_.id(id);
  telemetry_.records().reserve(dds::kTelemetryBatchSteps);
  // Neighbour-restricted: this controller hears each neighbour's errors and
  // nothing else; a neighbour whose controller runs in this process on the
  // bus, the others through the GroupLink's reader of their process.
  for (size_t slot = 0; slot < neighbour_ids_.size(); ++slot) {
    const auto on_error = [this, slot](const msg::TrackingError& m) { Locked([&] { return OnError(slot, m); }); };
    if (bus_.Hosts(neighbour_ids_[slot])) {
      bus_.Subscribe(neighbour_ids_[slot], on_error);
      remote_.push_back(0);
    } else {
      link_.OnError(neighbour_ids_[slot], on_error);
      remote_.push_back(1);
    }
  }
  link_.OnLeader([this](const msg::LeaderBlock& m) { Locked([&] { return OnLeader(m); }); });
  link_.OnState(id, [this](const msg::VehicleState& m) { Locked([&] { return OnState(m); }); });
}

AgentApp::~AgentApp() = default;

template <class F>
void AgentApp::Locked(F&& f) {
  std::unique_lock<std::mutex> lock(mu_);
  if (!f()) return;  // nothing new to step on (refused)
  if (DeferredSteps::Dispatching()) {
    // A listener callback: after its other samples (agents/deferred_steps.h).
    if (!deferred_) {
      deferred_ = true;
      DeferredSteps::Defer(this);
    }
    return;
  }
  Advance();
  Send(lock);
}

void AgentApp::PrefetchObject() const { core::PrefetchBytes(this, sizeof(AgentApp)); }

void AgentApp::PrefetchData() const {
  steps_.Prefetch();
  // Where this step's telemetry record goes.
  const auto& records = telemetry_.records();
  if (records.size() < records.capacity()) core::PrefetchBytes(records.data() + records.size(), sizeof(records[0]));
}

void AgentApp::AdvanceDeferred() {
  std::unique_lock<std::mutex> lock(mu_);
  deferred_ = false;  // a sample from now on asks again
  Advance();
  Send(lock);
}

bool AgentApp::Accepted(StepAssembler::Verdict v) {
  if (v == StepAssembler::Verdict::kAccepted) return true;
  ++rejected_;  // stale, too far ahead, beyond the horizon, not finite, duplicate, after the end
  return false;
}

bool AgentApp::OnState(const msg::VehicleState& m) {
  if (m.id() != id_) {
    ++rejected_;  // not this vehicle's state
    return false;
  }
  if (!Accepted(steps_.OfferState(m.step(), runtime::Finite(m), runtime::FromMsg(m)))) return false;
  if (!have_first_state_) {
    have_first_state_ = true;  // the run has started: the step timeout counts from here
    last_progress_ = Clock::now();
    first_state_at_ = last_progress_;
    first_state_step_ = m.step();
    std::fill(heard_from_.begin(), heard_from_.end(), last_progress_);  // and a neighbour's silence
  }
  return true;
}

bool AgentApp::OnLeader(const msg::LeaderBlock& block) {
  if (block.states().empty()) ++rejected_;  // carries nothing: not a valid sample
  // Each state stands on its own: a bad one is rejected and counted, the
  // others of the block are used.
  bool any = false;
  for (const msg::LeaderState& m : block.states()) {
    any = Accepted(steps_.OfferLeader(m.step(), runtime::Finite(m), runtime::FromMsg(m))) || any;
  }
  return any;
}

bool AgentApp::OnError(size_t slot, const msg::TrackingError& m) {
  if (m.id() != neighbour_ids_[slot]) {
    ++rejected_;  // unknown id on this neighbour's topic
    return false;
  }
  // Only a neighbour heard over DDS can fall silent alone (a clock read per
  // error on the bus showed in the agents' profile).
  if (remote_[slot]) heard_from_[slot] = Clock::now();
  const core::NeighbourMessage nm{runtime::FromMsg(m), runtime::FromMsg(m.p_m())};
  if (!Accepted(steps_.OfferNeighbour(slot, m.step(), runtime::Finite(m), nm))) return false;
  ++received_from_[slot];
  return true;
}

void AgentApp::LogLinks(uint64_t k, const std::vector<uint32_t>& dropped) {
  // Every drop and recovery of an edge, as the summary's events list them.
  const std::string at = " at step " + std::to_string(k);
  for (uint32_t j : dropped) {
    if (std::find(dropped_.begin(), dropped_.end(), j) == dropped_.end()) {
      engine::log::Info("agent " + std::to_string(id_) + ": edge to " + std::to_string(j) + " dropped" + at +
                        " (no error from it within the age limit)");
    }
  }
  for (uint32_t j : dropped_) {
    if (std::find(dropped.begin(), dropped.end(), j) == dropped.end()) {
      engine::log::Info("agent " + std::to_string(id_) + ": edge to " + std::to_string(j) + " back" + at);
    }
  }
  dropped_ = dropped;
}

void AgentApp::Advance() {
  while (!steps_.finished()) {
    if (!steps_.Begin()) return;  // its state, or a leader state its link may deliver by now, not there yet
    const uint64_t k = steps_.current();
    const core::Measurement& state = *steps_.state();
    const core::VehicleMode mode = steps_.mode();
    const bool restarted = steps_.TakeRestart();  // once per rejoin, even across steps real time skipped
    if (restarted) cstate_ = core::ControllerState{};
    if (restarted || mode != mode_) {
      // Faults of the scenario (core/network.h), logged as they come.
      std::string what = restarted ? "rejoins (a new controller: filter state zero)" : core::ModeName(mode);
      if (mode == core::VehicleMode::kFailed) what += ": its controller stops; the plant holds its last command";
      if (mode == core::VehicleMode::kFrozen) what += ": computes and sends nothing until it resumes";
      engine::log::Info("agent " + std::to_string(id_) + ": " + what + " from step " + std::to_string(k));
      mode_ = mode;
    }
    const bool running = mode == core::VehicleMode::kRunning;
    if (running && steps_.track() == nullptr) {
      // What its own sensors read (the truth when perfect), as the engine.
      sensed_ = sensors_.Sense(static_cast<long>(k), state);
      steps_.SetTrack(agent_.Track(sensed_, *steps_.leader()));
      errors_out_.push_back(runtime::ToMsg(id_, k, k * period_, steps_.track()->error, state.p_m));
    }
    if (!steps_.NeighboursReady()) return;
    const std::vector<const core::ErrorTriple*> live = steps_.Live();
    if (running) {
      engine::VehicleLinks links;
      for (size_t slot = 0; slot < live.size(); ++slot) {
        if (live[slot] == nullptr) links.dropped.push_back(neighbour_ids_[slot]);
      }
      LogLinks(k, links.dropped);
      links.leader_age_steps = steps_.leader_age_steps();
      const bool leader_lost = links.leader_age_steps > s_.scenario.network.leader_max_age_steps;
      if (leader_lost != leader_lost_) {
        // The fallback (docs/network.md): the last leader state, extrapolated.
        engine::log::Info("agent " + std::to_string(id_) +
                          (leader_lost ? ": leader lost at step " + std::to_string(k) + " (its newest state is " +
                                             std::to_string(links.leader_age_steps) +
                                             " steps old): extrapolating it"
                                       : ": leader back at step " + std::to_string(k)));
        leader_lost_ = leader_lost;
      }
      links.delivered = steps_.delivered();
      links.lost = steps_.lost();
      links.late = steps_.late();
      const core::TrackResult& track = *steps_.track();
      // The rate limits start from what the plant held over the last period
      // (its state says), as in the engine: its own last command when every
      // command arrived, trim at the start, and what the plant flies for an
      // agent started again mid-run.
      const core::ControlResult c = agent_.Control(cstate_, track, live, sensed_, &state.inputs_held);
      const double t = k * period_;
      msg::Command cmd = runtime::ToMsg(id_, k, t, c.inputs, c.out.tau_mps2);
      if (o_.inject_nan_step >= 0 && static_cast<uint64_t>(o_.inject_nan_step) == k &&
          (o_.inject_nan_id == 0 || o_.inject_nan_id == id_)) {
        cmd.load_factor(std::numeric_limits<double>::quiet_NaN());  // test hook: a corrupt command
      }
      commands_out_.push_back(cmd);
      msg::Telemetry& tm = telemetry_.records().emplace_back();
      tm.id(id_);
      tm.step(k);
      tm.t_s(t);
      // Logged: the true errors (the controller's are of what it measured).
      runtime::SetSignals(
          engine::SampleOf(state, agent_.LoggedTrack(track, sensors_.perfect(), state, *steps_.leader()), c), &tm);
      runtime::SetLinks(links, neighbour_ids_, &tm);
      tm.rejected_samples(Rejected());
      cstate_ = c.out.next;
      ++completed_;
    }
    if (!running) {
      // A vehicle that does not control (a fault of the scenario) answers the
      // plant with a hold, so that the lockstep stays a lockstep.
      commands_out_.push_back(runtime::HoldMsg(id_, k, k * period_));
    }
    // Every kTelemetryBatchSteps steps, staggered by id: a process's
    // controllers hand over their telemetry at different steps, so that its
    // samples to the monitor spread over the steps (1000 controllers: some
    // 1000 records a step, not 16000 every 16th step).
    if (!telemetry_.records().empty() &&
        ((k + id_) % dds::kTelemetryBatchSteps == dds::kTelemetryBatchSteps - 1 ||
         telemetry_.records().size() >= dds::kTelemetryBatchSteps || static_cast<long>(k) >= last_step_ || !running)) {
      SendTelemetry();
    }
    steps_.Complete();
    last_progress_ = Clock::now();
    if (steps_.finished()) {
      done_ = true;
      cv_.notify_all();
      return;
    }
  }
}

uint64_t AgentApp::Rejected() const {
  // What the process's readers refused (foreign vehicles, empty batches)
  // counts with its first controller.
  return rejected_ + steps_.refused_later() + (id_ == link_.name() ? link_.rejected() : 0);
}

void AgentApp::SendTelemetry() {
  if (telemetry_.records().empty()) return;
  // Moved, not copied (a copy of its records showed in the agents' profile):
  // what is left keeps its id, and its records are cleared.
  telemetry_out_.push_back(std::move(telemetry_));
  telemetry_.records().clear();
  telemetry_.records().reserve(dds::kTelemetryBatchSteps);
}

void AgentApp::Send(std::unique_lock<std::mutex>& lock) {
  if (errors_out_.empty() && commands_out_.empty() && telemetry_out_.empty()) return;
  std::vector<msg::TrackingError> errors;
  std::vector<msg::Command> commands;
  std::vector<msg::TelemetryBatch> telemetry;
  errors.swap(errors_out_);
  commands.swap(commands_out_);
  telemetry.swap(telemetry_out_);
  // Handed over with mu_ released: the listeners go on taking samples
  // meanwhile. Counted in flight, so that Run does not finish (and Finish
  // the GroupLink) between this unlock and the Post.
  ++in_flight_;
  lock.unlock();
  // The process's other controllers first (the bus), then the GroupLink,
  // which writes what goes over DDS when the listener callback that runs
  // this ends (one sample per topic), or at once outside one.
  for (const msg::TrackingError& e : errors) bus_.Deliver(e);
  link_.Post(std::move(errors), std::move(commands), std::move(telemetry));
  lock.lock();
  // Run's thread waits for this only once done (a wake-up per send would
  // cost a process of 1000 controllers some 300000 wake-ups a second).
  if (--in_flight_ == 0 && done_) cv_.notify_all();
}

void AgentApp::WaiveSilentNeighbours() {
  // Real time: a neighbour heard over DDS that has gone silent (killed,
  // frozen, cut off) is not waited for; its edge then drops by the age limit.
  const auto now = Clock::now();
  bool changed = false;
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
    if (!remote_[k]) continue;  // on the bus: in this process, not lost alone
    const double silent = std::chrono::duration<double>(now - heard_from_[k]).count();
    const bool waive = link_.Gone(neighbour_ids_[k]) || silent > neighbour_silence_s_;
    if (waive == steps_.waived(k)) continue;
    steps_.Waive(k, waive);
    changed = true;
    engine::log::Info("agent " + std::to_string(id_) + ": neighbour " + std::to_string(neighbour_ids_[k]) +
                      (waive ? " silent for " + std::to_string(silent) + " s: not waited for" : " heard again") +
                      " at step " + std::to_string(steps_.current()));
  }
  if (changed) {
    Advance();
    work_due_ = true;
  }
}

std::string AgentApp::OverByTheClock() const {
  const auto now = Clock::now();
  const double past_s = runtime::PastTheEndS(o_, period_, first_state_step_, static_cast<uint64_t>(last_step_),
                                             std::chrono::duration<double>(now - first_state_at_).count());
  if (past_s <= 0.0) return "";
  // Another process failed, or a foreign one: WatchOnce names that.
  if (!status_.OtherFailure().empty() || !status_.Mismatch().empty() || status_.Trouble().empty()) return "";
  const std::string gone = status_.Gone(now);
  if (gone.empty()) return "";
  char when[160];
  std::snprintf(when, sizeof when, "its last step, t = %.2f s, was due %.2f s ago at %gx real time",
                static_cast<double>(last_step_) * period_, past_s, o_.realtime_factor);
  return "agent " + std::to_string(id_) + ": the run is over by the clock (" + when + "), and " + gone +
         " left without a done this agent heard: it fell behind (frozen or starved of the CPU; at step " +
         std::to_string(steps_.current()) + " of " + std::to_string(last_step_) + ") and stops";
}

std::string AgentApp::Missing() const {
  std::ostringstream o;
  o << "agent " << id_ << " stalled at step " << steps_.current() << ": waiting for";
  bool any = false;
  if (!steps_.HasState()) o << " its state from the plant", any = true;
  if (!steps_.HasLeader()) o << (any ? "," : "") << " the leader", any = true;
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
    if (!steps_.HasNeighbour(k)) {
      o << (any ? "," : "") << " the error of neighbour " << neighbour_ids_[k];
      if (remote_[k] &&  // a controller of this process cannot be gone alone
          (link_.Gone(neighbour_ids_[k]) || runtime::Silent(status_, link_.StatusIdOf(neighbour_ids_[k]), heard_from_[k], Clock::now()))) {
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
  {
    // Who is heard how: the integration test checks the split.
    const auto heard = [&](bool over_dds) {
      std::string list;
      for (size_t k = 0; k < neighbour_ids_.size(); ++k) {
        if ((remote_[k] != 0) == over_dds) list += (list.empty() ? "" : " ") + std::to_string(neighbour_ids_[k]);
      }
      return "{" + list + "}";
    };
    engine::log::Info(me + ": neighbours over DDS " + heard(true) + ", on the local bus " + heard(false));
  }
  link_.AwaitParties(status_, me, o_.startup_timeout_s);  // the process's endpoints, once for all its controllers
  status_.Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  last_progress_ = Clock::now();
  // Until the plant's first state arrives it may still wait for slower
  // processes (the leader's first block can come much earlier): use the
  // start-up timeout. The step timeout then counts from that first state
  // (OnState resets last_progress_), not from this agent's own start: with a
  // slow start-up the two can lie more than a step timeout apart.
  const auto limit = [&] { return have_first_state_ ? runtime::WaiterStepTimeout_s(o_) : o_.startup_timeout_s; };
  // The listeners compute each step (pure: StepAssembler, core) and write its
  // error and command with one try each, which never sleeps; a write that
  // finds no room, and all telemetry (a writer that may block 5 s), is this
  // thread's.
  // Real time watches for silent neighbours every 50 ms; lockstep only for a
  // stall (10 s by default) or another's failure: every 250 ms, or longer in
  // a large process (runtime::WatchPeriod), its controllers' first looks
  // spread over the period (each one's stall is still seen within it, and
  // another process's failure by the first of them to look).
  const auto watch_period = runtime::WatchPeriod(o_, o_.ids.size());
  auto next_watch = Clock::now() + watch_period * static_cast<long>(id_ % 16) / 16;
  for (;;) {
    cv_.wait_until(lock, next_watch, [&] { return work_due_ || (done_ && in_flight_ == 0); });
    if (work_due_ || done_) {
      work_due_ = false;
      Send(lock);
    }
    if (done_ && in_flight_ == 0 && errors_out_.empty() && commands_out_.empty() && telemetry_out_.empty()) break;
    if (Clock::now() < next_watch) continue;
    next_watch = Clock::now() + watch_period;
    if (o_.realtime_factor > 0.0 && have_first_state_ && !done_) {
      WaiveSilentNeighbours();
      const std::string over = OverByTheClock();
      if (!over.empty()) runtime::Fail(status_, over);
    }
    runtime::WatchOnce(status_, limit, last_progress_, [&] { return Missing(); });
  }
  // The snapshot for the done line, while no listener can change it.
  std::ostringstream done;
  done << "agent " << id_ << ": done, " << completed_ << " of " << last_step_ + 1
       << " steps computed; rejected samples " << Rejected() << "; error samples received from neighbours:";
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) done << " " << neighbour_ids_[k] << "=" << received_from_[k];
  if (s_.scenario.network.enabled()) {
    done << "; simulated links: delivered " << steps_.delivered() << ", lost " << steps_.lost() << ", late "
         << steps_.late();
  }
  // Not when a neighbour went silent (real time): its reader may be dead and never answer.
  bool silent_neighbour = false;
  for (size_t k = 0; k < neighbour_ids_.size(); ++k) silent_neighbour = silent_neighbour || steps_.waived(k);
  lock.unlock();
  link_.Finish(patience_ + std::chrono::seconds(1), !silent_neighbour);
  status_.Publish(runtime::RunState::kDone);
  engine::log::Info(done.str());
  // The monitor's done is awaited once for the process, by RunAgents, after
  // every controller's Run: a thread per controller polling for it kept a
  // process of 500 controllers at a third of a core while the monitor wrote
  // the outputs.
  return runtime::kExitOk;
}

}  // namespace swarm::agents
