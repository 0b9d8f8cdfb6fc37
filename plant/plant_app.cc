#include "plant/plant_app.h"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <thread>

#include "dds/topics.h"
#include "engine/cmdline/log.h"
#include "engine/loop/engine.h"
#include "runtime/security_grants.h"
#include "runtime/convert.h"

namespace swarm::plant {

using runtime::Clock;

PlantApp::PlantApp(const engine::LoadedScenario& scenario, const runtime::Options& options)
    : s_(scenario),
      o_(options),
      n_(scenario.scenario.vehicles.size()),
      layout_(runtime::Layout::Parse("--layout", options.layout, static_cast<uint32_t>(n_))),
      fleet_batch_states_(n_ * dds::FleetBatchSteps(static_cast<uint32_t>(n_))),
      last_step_(scenario.scenario.timing.control_steps()),
      modes_(scenario.scenario.network, static_cast<int>(scenario.scenario.vehicles.size()),
             scenario.scenario.timing.control_period_s) {
  std::vector<core::AircraftInputs> trim;
  for (const core::VehicleSpec& v : s_.scenario.vehicles) {
    plants_.emplace_back(v.disturbance, s_.scenario.wind);
    x_.push_back(core::StateFromPositionVelocity(v.p0_m, v.v0_mps));
    trim.push_back(core::PointMassPlant::TrimInputs(x_.back()));
  }
  gate_ = std::make_unique<CommandGate>(trim, s_.scenario.actuators, s_.scenario.timing.control_period_s);
  left_.assign(n_, 0);
  ExpectStep();
  missed_.assign(n_, 0);
  lost_.assign(n_, 0);
  losses_of_.assign(n_, 0);
  loss_silence_s_ = runtime::LossSilenceS(o_, s_.scenario.timing.control_period_s);
  patience_ = runtime::WritePatience(o_, s_.scenario.timing.control_period_s);
  heard_from_.assign(n_, Clock::now());
  answering_writer_.assign(n_, std::nullopt);
  runtime::SetAgentGroupNames(runtime::AgentGroupNames(layout_));
  participant_ = std::make_unique<dds::Participant>(runtime::MakeParticipantConfig(o_, "swarm_plant", runtime::kPlantIdentity));
  status_ = std::make_unique<runtime::StatusBoard>(*participant_, runtime::kPlantStatusId, runtime::Role::kPlant,
                                                   runtime::MakeIdentity(s_, o_),
                                                   [this](const msg::Status&) { cv_.notify_all(); });
  // The agents are watched by their commands too (GoneAgents).
  std::vector<uint32_t> watched{runtime::kLeaderStatusId};
  if (o_.with_monitor) watched.push_back(runtime::kMonitorStatusId);
  status_->Watch(watched);
  clock_pub_ = std::make_unique<dds::Writer<msg::Clock, msg::ClockPubSubType>>(*participant_, dds::ClockTopic());
  // Lossless like the telemetry: the monitor logs every state (back-pressure
  // instead of loss if it falls behind).
  fleet_pub_ = std::make_unique<dds::Writer<msg::FleetState, msg::FleetStatePubSubType>>(
      *participant_, dds::FleetTopic(), dds::kLogWriterProfile);
  fleet_.vehicles().reserve(fleet_batch_states_);
  for (size_t i = 0; i < n_; ++i) {
    if (o_.follow_topic == dds::StateTopic(static_cast<uint32_t>(i + 1))) followed_ = i;
  }
  if (followed_ != SIZE_MAX) {
    follow_pub_ = std::make_unique<dds::Writer<msg::VehicleState, msg::VehicleStatePubSubType>>(*participant_,
                                                                                                o_.follow_topic);
  }
  batch_.states().reserve(dds::kBatchMax);
  for (size_t g = 0; g < layout_.size(); ++g) {
    state_pubs_.push_back(std::make_unique<dds::Writer<msg::StateBatch, msg::StateBatchPubSubType>>(
        *participant_, dds::StatesTopic(layout_.Name(g))));
  }
  for (size_t g = 0; g < layout_.size(); ++g) {
    command_subs_.push_back(std::make_unique<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>>(
        *participant_, dds::CommandsTopic(layout_.Name(g)), [this, g](const msg::CommandBatch& b, const dds::WriterId& writer) { OnCommands(g, b, writer); }));
  }
}

PlantApp::~PlantApp() { command_subs_.clear(); }

void PlantApp::PublishStep() {
  const double t = step_ * s_.scenario.timing.control_period_s;
  for (size_t g = 0; g < layout_.size(); ++g) {
    // One sample a step for the group (several beyond dds::kBatchMax).
    // All lost (real time): its reader may be dead, holding a buffer; one
    // try every 10 steps (and at the last), so that a restarted agent still
    // hears where it is, and when the run ends.
    bool all_lost = true;
    for (uint32_t id : layout_.group(g)) all_lost = all_lost && lost_[id - 1];
    const bool send = !all_lost || step_ % 10 == 0 || static_cast<long>(step_) >= last_step_;
    batch_.states().clear();
    for (uint32_t id : layout_.group(g)) {
      const size_t i = id - 1;
      const core::Measurement m = plants_[i].Measure(t, x_[i], gate_->inputs(i));
      msg::VehicleState s = runtime::ToMsg(id, step_, t, m);
      s.b_wind_mps2(runtime::ToMsg(core::SeenDisturbance(m)));  // as the engine's check
      s.rejected_commands(gate_->rejected(i));
      s.late_commands(gate_->late(i));
      s.missed_commands(missed_[i]);
      s.lost(lost_[i] != 0);
      s.losses(losses_of_[i]);
      if (i == followed_) follow_pub_->WriteReliably(s, patience_);
      if (o_.with_monitor) fleet_.vehicles().push_back(s);
      if (!send) continue;
      batch_.states().push_back(std::move(s));
      if (batch_.states().size() == dds::kBatchMax || id == layout_.group(g).back()) {
        if (all_lost) {
          state_pubs_[g]->write(batch_);
        } else {
          state_pubs_[g]->WriteReliably(batch_, patience_);
        }
        batch_.states().clear();
      }
    }
  }
  if (o_.with_monitor) {
    // The fleet in vehicle order (the groups may interleave ids).
    const size_t from = fleet_.vehicles().size() - n_;
    std::sort(fleet_.vehicles().begin() + static_cast<long>(from), fleet_.vehicles().end(),
              [](const msg::VehicleState& a, const msg::VehicleState& b) { return a.id() < b.id(); });
  }
  step_started_ = Clock::now();
  if (fleet_.vehicles().size() >= fleet_batch_states_ || static_cast<long>(step_) >= last_step_) SendFleet();
  msg::Clock c;
  c.step(step_);
  c.t_s(t);
  c.final_step(static_cast<long>(step_) >= last_step_);
  clock_pub_->WriteReliably(c, patience_);
}

void PlantApp::SendFleet() {
  if (fleet_.vehicles().empty()) return;
  if (fleet_.vehicles().size() <= dds::kFleetStatesMax) {
    fleet_.first_id(1);  // whole steps
    fleet_pub_->write(fleet_);
  } else {
    // More vehicles than a sample holds: this step in slices.
    msg::FleetState slice;
    for (size_t k = 0; k < fleet_.vehicles().size(); k += dds::kFleetStatesMax) {
      const size_t end = std::min(fleet_.vehicles().size(), k + dds::kFleetStatesMax);
      slice.vehicles().assign(fleet_.vehicles().begin() + static_cast<long>(k),
                              fleet_.vehicles().begin() + static_cast<long>(end));
      slice.first_id(fleet_.vehicles()[k].id());
      fleet_pub_->write(slice);
    }
  }
  fleet_.vehicles().clear();
}

bool PlantApp::StepPhysics() {
  const core::Timing& tm = s_.scenario.timing;
  const double t = step_ * tm.control_period_s;
  // Every vehicle on its own (no state is shared), so the vehicles are split
  // over the physics threads: the same numbers, bit for bit, in less time
  // (in lockstep the agents wait meanwhile, so their cores are free).
  physics_.Run(n_, [&](size_t i) {
    left_[i] = plants_[i].Advance(t, tm.physics_step_s, tm.substeps(), gate_->inputs(i), &x_[i]) ? 0 : 1;
  });
  for (size_t i = 0; i < n_; ++i) {
    if (left_[i]) {
      failure_ = engine::LeftDomainMessage(static_cast<int>(i + 1), t);
      return false;
    }
  }
  return true;
}

void PlantApp::OnCommands(size_t g, const msg::CommandBatch& b, const dds::WriterId& writer) {
  std::lock_guard<std::mutex> lock(mu_);
  const size_t first = layout_.Name(g) - 1;
  if (b.commands().empty()) gate_->Offer(first, 0, 0, false, {}, false);  // carries nothing: rejected, counted
  for (const msg::Command& m : b.commands()) {
    if (m.id() < 1 || m.id() > n_ || layout_.GroupOf(m.id()) != g) {
      // Not a vehicle of this topic's group: rejected, counted on its first.
      gate_->Offer(first, m.id(), m.step(), runtime::Finite(m), runtime::InputsFromMsg(m), m.holds());
      continue;
    }
    OnCommand(m.id() - 1, m, writer);
  }
}

void PlantApp::OnCommand(size_t i, const msg::Command& m, const dds::WriterId& writer) {
  // Its own agent's writer: the one whose command answered its last
  // answered step (none yet before its first). Once there is one, another
  // writer's rejected sample (anyone's on the domain, or a restarted agent's
  // before its first answer) neither says that the agent lives nor answers
  // for it; before the first answer any sample counts as a sign of life (the
  // plant cannot tell yet). Without DDS-Security a forger whose valid command
  // answers a step becomes the writer (docs/security.md, Limits).
  const bool own = answering_writer_[i] && *answering_writer_[i] == writer;
  const CommandGate::Verdict v =
      gate_->Offer(i, m.id(), m.step(), runtime::Finite(m), runtime::InputsFromMsg(m), m.holds(), own);
  const bool answered = v == CommandGate::Verdict::kFlown || v == CommandGate::Verdict::kHeld;
  if (own || answered || !answering_writer_[i]) heard_from_[i] = Clock::now();
  if (answered) answering_writer_[i] = writer;
  if (lost_[i] && (own || answered)) {
    // Real time: its agent is back (thawed after a freeze, or restarted).
    lost_[i] = 0;
    engine::log::Info("plant: vehicle " + std::to_string(i + 1) + " back at step " + std::to_string(step_) +
                      ": its commands are flown again");
  }
  if (v == CommandGate::Verdict::kRejected || v == CommandGate::Verdict::kLate) return;
  if (v == CommandGate::Verdict::kSettled) {
    engine::log::Info("plant: vehicle " + std::to_string(i + 1) + "'s agent sent an invalid command for step " +
                      std::to_string(step_) + ": rejected, its previous inputs held");
  }
  if (o_.realtime_factor > 0.0 || !gate_->all_answered()) return;
  Answered();
}

void PlantApp::Answered() {
  // Lockstep: the last command (or hold) of this step has arrived.
  last_progress_ = Clock::now();
  step_us_.push_back(static_cast<float>(
      std::chrono::duration<double, std::micro>(last_progress_ - step_started_).count()));
  if (static_cast<long>(step_) >= last_step_) {
    finished_ = true;
    gate_->Close();
  } else {
    step_due_ = true;  // the main thread integrates and publishes: no work in the listener
  }
  cv_.notify_all();
}

void PlantApp::ExpectStep() {
  std::vector<char> controlling(n_);
  for (size_t i = 0; i < n_; ++i) controlling[i] = modes_.Running(static_cast<int>(i), static_cast<long>(step_)) ? 1 : 0;
  modes_.Forget(static_cast<long>(step_));
  gate_->Expect(controlling);
}

bool PlantApp::NextStep() {
  if (!StepPhysics()) return false;
  ++step_;
  gate_->Advance(step_);
  ExpectStep();
  PublishStep();
  return true;
}

std::string PlantApp::MissingCommands() const {
  std::ostringstream o;
  o << "plant: no command for step " << step_ << " within " << o_.step_timeout_s << " s ";
  // The silent ones as ranges; then those that sent only invalid commands
  // (a writer that never answered for the step, its agent's first, or
  // another participant's), which do not answer either.
  std::vector<uint32_t> silent, invalid;
  for (size_t i = 0; i < n_; ++i) {
    if (gate_->expected(i) && !gate_->answered(i)) {
      (gate_->only_invalid(i) ? invalid : silent).push_back(static_cast<uint32_t>(i + 1));
    }
  }
  const auto from = [](const std::vector<uint32_t>& ids) {
    return (ids.size() == 1 ? "from vehicle " : "from vehicles ") + runtime::IdsInProse(ids);
  };
  if (!silent.empty()) o << from(silent);
  if (!invalid.empty()) {
    o << (silent.empty() ? "" : "; ") << from(invalid) << " (only invalid commands, none from its agent's known writer)";
  }
  // An agent whose command writer is gone (its process died) is the cause;
  // the others may only be waiting for its error.
  const std::vector<uint32_t> lost = GoneAgents(/*except_done=*/false, Clock::now());
  if (!lost.empty()) o << "; " << GoneMessage(lost);
  return o.str();
}

std::vector<uint32_t> PlantApp::GoneAgents(bool except_done, Clock::time_point now) const {
  std::vector<uint32_t> lost;
  for (size_t i = 0; i < n_; ++i) {
    const auto id = static_cast<uint32_t>(i + 1);
    const uint32_t process = layout_.Name(layout_.GroupOf(id));  // its agent process's status id
    const bool gone = command_subs_[layout_.GroupOf(id)]->gone() || runtime::Silent(*status_, process, heard_from_[i], now);
    // One that said done may leave; one that said it failed (often a relay of
    // another's failure, heard just before this look) left with a word of its
    // own, which Trouble() passes on: neither is gone without a word.
    if (!gone || (except_done && (status_->Seen(process, runtime::RunState::kDone) || status_->Failed(process)))) continue;
    lost.push_back(id);
  }
  return lost;
}

std::string PlantApp::GoneMessage(const std::vector<uint32_t>& vehicles) {
  const std::string limit = std::to_string(runtime::kSilentLimit.count());
  const std::string ids = runtime::IdsInProse(vehicles);
  if (vehicles.size() == 1) {
    return "the agent of vehicle " + ids + " is gone (its command writer left, or nothing from it for " + limit + " s)";
  }
  return "the agents of vehicles " + ids + " are gone (their command writers left, or nothing from them for " + limit +
         " s)";
}

void PlantApp::NoteLosses(Clock::time_point now) {
  for (size_t i = 0; i < n_; ++i) {
    const auto id = static_cast<uint32_t>(i + 1);
    if (lost_[i] || status_->Seen(layout_.Name(layout_.GroupOf(id)), runtime::RunState::kDone)) continue;
    const double silent = std::chrono::duration<double>(now - heard_from_[i]).count();
    const bool writer_left = command_subs_[layout_.GroupOf(id)]->gone();
    if (!writer_left && silent <= loss_silence_s_) continue;
    lost_[i] = 1;
    ++losses_of_[i];
    std::ostringstream o;
    o << "plant: vehicle " << id << " lost at step " << step_ << " (t = " << step_ * s_.scenario.timing.control_period_s
      << " s): " << (writer_left ? "its command writer left" : "no command for " + std::to_string(silent) + " s")
      << "; its last command is held and the run goes on (--fatal-loss: ends it)";
    engine::log::Warn(o.str());
  }
}

std::string PlantApp::LostAgents() {
  // An agent that said it is done may leave (real time: before the last step).
  const auto now = Clock::now();
  const std::vector<uint32_t> lost = GoneAgents(/*except_done=*/true, now);
  if (lost.empty()) {
    lost_since_.reset();
    return "";
  }
  // One fault (a host cut off, say) takes several agents, whose last beats
  // may lie up to a beat period apart: wait that long (and a little more) so
  // that the message names all of them.
  if (!lost_since_) lost_since_ = now;
  if (now - *lost_since_ < std::chrono::milliseconds(kLostGraceMs)) return "";
  return "plant: at step " + std::to_string(step_) + " " + GoneMessage(lost);
}

int PlantApp::Run() {
  std::vector<runtime::Party> parties;
  std::vector<uint32_t> ids{runtime::kLeaderStatusId};
  for (size_t g = 0; g < layout_.size(); ++g) ids.push_back(layout_.Name(g));  // one status per agent process
  if (o_.with_monitor) ids.push_back(runtime::kMonitorStatusId);
  for (uint32_t id : ids) parties.push_back(runtime::ReadyParty(*status_, id));
  // Every reader of a state topic must be matched on this side too before
  // step 0 is written: a VOLATILE writer never sends an earlier sample to a
  // reader it matches later. Counting "at least one" once let the monitor's
  // reader stand for the agent's, and with 50 vehicles an agent now and then
  // never got its first state. Readers: the agent and a following leader (the
  // monitor reads swarm/fleet).
  if (o_.with_monitor) {
    parties.push_back(runtime::MatchedAtLeast([this] { return fleet_pub_->matched(); }, 1, "the monitor (swarm/fleet)"));
  }
  for (size_t g = 0; g < layout_.size(); ++g) {
    parties.push_back([this, g]() -> std::string {
      return command_subs_[g]->matched() >= 1 && state_pubs_[g]->matched() >= 1
                 ? ""
                 : "the agent process of vehicles " + runtime::IdRanges(layout_.group(g)) + " (topics)";
    });
  }
  if (follow_pub_) {
    parties.push_back(runtime::MatchedAtLeast([this] { return follow_pub_->matched(); }, 1,
                                              "the following leader (" + o_.follow_topic + ")"));
  }
  parties.push_back(runtime::MatchedAtLeast([this] { return clock_pub_->matched(); }, 1, "the leader (swarm/clock)"));
  runtime::WaitForParties(parties, *status_, "plant", o_.startup_timeout_s);
  status_->Publish(runtime::RunState::kRunning);
  engine::log::Info(std::string("plant: ") + (o_.realtime_factor > 0.0 ? "real time" : "lockstep") + " from step 0, " +
                    std::to_string(n_) + " vehicles in " + std::to_string(layout_.size()) + " agent processes, DDS " +
                    participant_->profile() +
                    (participant_->security_identity().empty()
                         ? std::string(", no DDS-Security")
                         : ", DDS-Security identity '" + participant_->security_identity() + "'"));
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  gate_->Open();
  last_progress_ = Clock::now();
  std::fill(heard_from_.begin(), heard_from_.end(), last_progress_);
  PublishStep();
  const double period = s_.scenario.timing.control_period_s;
  bool stopped = false;
  while (!finished_ && failure_.empty()) {
    if (o_.realtime_factor > 0.0) {
      // Real time: step k ends at t0 + (k + 1) T / F, whatever has arrived.
      const auto until = t0 + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>((step_ + 1) * period / o_.realtime_factor));
      cv_.wait_until(lock, until, [&] { return !failure_.empty(); });
      if (Clock::now() < until) continue;
      for (size_t i = 0; i < n_; ++i) missed_[i] += !gate_->expected(i) || gate_->answered(i) || lost_[i] ? 0 : 1;
      if (static_cast<long>(step_) >= last_step_) {
        finished_ = true;
        gate_->Close();
        break;
      }
      if (!NextStep()) break;
    } else {
      cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return step_due_ || finished_ || !failure_.empty(); });
      if (finished_ || !failure_.empty()) break;
      if (step_due_) {
        step_due_ = false;
        if (!NextStep()) break;
      } else if (Clock::now() - last_progress_ - status_->DeafSince(last_progress_) > runtime::Ms(o_.step_timeout_s)) {
        failure_ = MissingCommands();
      }
    }
    if (runtime::StopRequested()) {
      stopped = true;
      break;
    }
    // The watch over the others, every 50 ms (not at every step).
    const auto now = Clock::now();
    if (now < next_watch_) continue;
    next_watch_ = now + std::chrono::milliseconds(50);
    if (failure_.empty()) {
      if (o_.realtime_factor > 0.0 && !o_.fatal_loss) {
        NoteLosses(now);  // real time: a lost agent is survived (docs/network.md)
      } else {
        failure_ = LostAgents();
      }
    }
    if (failure_.empty()) failure_ = status_->Trouble();
  }
  const std::string failure = failure_;
  const auto total = [](const std::vector<uint64_t>& v) { return std::accumulate(v.begin(), v.end(), uint64_t{0}); };
  uint64_t rejected = 0, late = 0;
  std::string limited;  // vehicles whose agents sent commands beyond the actuator limits
  for (size_t i = 0; i < n_; ++i) {
    rejected += gate_->rejected(i), late += gate_->late(i);
    if (gate_->limited(i) > 0) {
      limited += (limited.empty() ? "" : ", ") + std::to_string(i + 1) + " (" + std::to_string(gate_->limited(i)) + ")";
    }
  }
  const uint64_t missed = total(missed_);
  const uint64_t losses = std::accumulate(losses_of_.begin(), losses_of_.end(), uint64_t{0});
  std::vector<float> step_us = step_us_;
  lock.unlock();
  uint64_t retries = clock_pub_->retries(), failed_writes = clock_pub_->failures() + fleet_pub_->failures();
  for (const auto& w : state_pubs_) retries += w->retries(), failed_writes += w->failures();
  if (follow_pub_) retries += follow_pub_->retries(), failed_writes += follow_pub_->failures();
  (failed_writes > 0 ? engine::log::Warn : engine::log::Info)("plant: write retries " + std::to_string(retries) +
                                                              ", failed writes " + std::to_string(failed_writes));
  if (!limited.empty()) {
    // Its agents limit their own commands from their own last one: in
    // lockstep a cut here means an agent that does not (another build, a
    // broken one); in real time also a command that came after a missed
    // one (the plant flew an older command than the agent's last).
    engine::log::Warn("plant: commands beyond the actuator limits (from the inputs flown before), flown cut to them, "
                      "from vehicle (count) " +
                      limited +
                      (o_.realtime_factor > 0.0 ? " (in real time: after missed commands, docs/actuators.md)" : ""));
  }
  if (stopped) runtime::Stopped(*status_);
  if (!failure.empty()) runtime::Fail(*status_, failure);
  // Stay until the last states and clock are acknowledged: a lost sample can
  // only be repaired while its writer exists (matters on lossy links).
  // (not from a lost vehicle's reader: it may be dead and never answer)
  std::vector<char> lost;
  {
    std::lock_guard<std::mutex> relock(mu_);
    lost = lost_;
  }
  for (size_t g = 0; g < layout_.size(); ++g) {
    bool any_lost = false;
    for (uint32_t id : layout_.group(g)) any_lost = any_lost || lost[id - 1];
    if (!any_lost) state_pubs_[g]->WaitForAcknowledgments(std::chrono::seconds(2));
  }
  if (follow_pub_) follow_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  clock_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  fleet_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  status_->Publish(runtime::RunState::kDone);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::ostringstream done;
  done << "plant: done, " << last_step_ + 1 << " steps in " << wall << " s wall (" << s_.scenario.timing.horizon_s / wall
       << "x real time); rejected commands " << rejected << ", late commands " << late << ", missed commands " << missed;
  if (losses > 0) done << "; vehicles lost " << losses << " times";
  engine::log::Info(done.str());
  if (!step_us.empty()) {
    // Lockstep step time: from publishing step k to the last command of step k
    // (step_us[k] is step k's).
    const size_t slowest = static_cast<size_t>(std::max_element(step_us.begin(), step_us.end()) - step_us.begin());
    std::sort(step_us.begin(), step_us.end());
    const auto at = [&](double q) { return step_us[static_cast<size_t>(q * (step_us.size() - 1))]; };
    std::ostringstream times;
    times << "plant: step time median " << at(0.5) << " us, p99 " << at(0.99) << " us, max " << step_us.back()
          << " us (step " << slowest << ") over " << step_us.size() << " steps";
    engine::log::Info(times.str());
  }
  if (o_.with_monitor) runtime::AwaitMonitor(*status_);
  return runtime::kExitOk;
}

}  // namespace swarm::plant
