#include "leader/leader_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/agent.h"
#include "dds/topics.h"
#include "engine/cmdline/log.h"
#include "runtime/security_grants.h"
#include "runtime/convert.h"
#include "runtime/layout.h"

namespace swarm::leader {

using runtime::Clock;

LeaderApp::LeaderApp(const engine::LoadedScenario& scenario, const runtime::Options& options)
    : s_(scenario),
      o_(options),
      last_step_(scenario.scenario.timing.control_steps()),
      schedule_(static_cast<uint64_t>(last_step_), !options.follow_topic.empty(), options.realtime_factor > 0.0) {
  participant_ = std::make_unique<dds::Participant>(runtime::MakeParticipantConfig(o_, "swarm_leader", runtime::kLeaderIdentity));
  status_ = std::make_unique<runtime::StatusBoard>(*participant_, runtime::kLeaderStatusId, runtime::Role::kLeader,
                                                   runtime::MakeIdentity(s_, o_),
                                                   [this](const msg::Status&) { cv_.notify_all(); });
  std::vector<uint32_t> watched{runtime::kPlantStatusId};
  if (o_.with_monitor) watched.push_back(runtime::kMonitorStatusId);
  status_->Watch(watched);
  status_->SetRejectedCount([this] { return rejected_.load(); });
  leader_pub_ = std::make_unique<dds::Writer<msg::LeaderBlock, msg::LeaderBlockPubSubType>>(*participant_, dds::LeaderTopic());
  clock_sub_ = std::make_unique<dds::Reader<msg::Clock, msg::ClockPubSubType>>(
      *participant_, dds::ClockTopic(), [this](const msg::Clock& c) { OnClock(c); });
  if (!o_.follow_topic.empty()) {
    follow_sub_ = std::make_unique<dds::Reader<msg::VehicleState, msg::VehicleStatePubSubType>>(
        *participant_, o_.follow_topic, [this](const msg::VehicleState& m) { OnReal(m); });
  }
}

LeaderApp::~LeaderApp() {
  follow_sub_.reset();
  clock_sub_.reset();
}

msg::LeaderState LeaderApp::StateAt(uint64_t step) const {
  const double t = step * s_.scenario.timing.control_period_s;
  core::LeaderState state;
  if (real_) {
    const msg::VehicleState& m = *real_;
    core::Vec3 jerk = core::Vec3::Zero();
    if (real_prev_ && m.t_s() > real_prev_->t_s()) {
      jerk = (runtime::FromMsg(m.a_mps2()) - runtime::FromMsg(real_prev_->a_mps2())) / (m.t_s() - real_prev_->t_s());
    }
    state = core::LeaderStateFromNavigation(t, runtime::FromMsg(m.p_m()), runtime::FromMsg(m.v_mps()),
                                            runtime::FromMsg(m.a_mps2()), jerk);
  } else {
    state = s_.scenario.leader->Evaluate(t);
  }
  return runtime::ToMsg(step, core::MakeBroadcast(state, s_.scenario.frame));
}

void LeaderApp::PublishBlock(uint64_t steps) {
  msg::LeaderBlock block;
  for (uint64_t k = 0; k < steps; ++k) block.states().push_back(StateAt(schedule_.published() + k));
  if (!block.states().empty()) leader_pub_->WriteReliably(block);
  schedule_.Published(steps);
}

void LeaderApp::PublishDue() {
  // What is due is LeadSchedule's (pure, unit-tested); a following leader in
  // lockstep waits for the real vehicle's sample of the previous step.
  const double period = s_.scenario.timing.control_period_s;
  for (;;) {
    const double previous = (static_cast<double>(schedule_.published()) - 1.0) * period;
    const bool have_previous_real = real_ && real_->t_s() >= previous - 1e-9;
    const uint64_t n = schedule_.NextBlock(clock_step_, have_previous_real);
    if (n == 0) return;
    PublishBlock(n);
  }
}

void LeaderApp::OnClock(const msg::Clock& c) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  uint64_t elapsed_steps = 0;  // real time: what the plant can have done since the newest clock
  if (o_.realtime_factor > 0.0 && clock_step_ >= 0) {
    const double s = std::chrono::duration<double>(now - last_clock_at_).count();
    elapsed_steps = static_cast<uint64_t>(std::ceil(s * o_.realtime_factor / s_.scenario.timing.control_period_s));
  }
  if (!std::isfinite(c.t_s()) || !schedule_.ClockPlausible(c.step(), c.final_step(), clock_step_, elapsed_steps)) {
    ++rejected_;
    return;
  }
  if (static_cast<long>(c.step()) > clock_step_) last_clock_at_ = now;
  last_progress_ = now;
  clock_step_ = std::max(clock_step_, static_cast<long>(c.step()));
  PublishOrFail([this] { PublishDue(); });
  if (c.final_step() || static_cast<long>(c.step()) >= last_step_) {
    finished_ = true;
    cv_.notify_all();
  }
}

void LeaderApp::OnReal(const msg::VehicleState& m) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!runtime::Finite(m) || (real_ && m.t_s() < real_->t_s())) {
    ++rejected_;  // NaN/Inf or older than what we have
    return;
  }
  real_prev_ = real_;
  real_ = m;
  PublishOrFail([this] { PublishDue(); });
}

void LeaderApp::PublishOrFail(const std::function<void()>& publish) {
  // A leader state that cannot be computed (a followed vehicle with no
  // horizontal speed: its course is undefined) must stop the run with its
  // reason, not vanish in the DDS listener (which would swallow it and leave
  // the leader silently stalled).
  if (!failure_.empty()) return;
  try {
    publish();
  } catch (const std::exception& e) {
    failure_ = "leader: cannot compute the leader state for step " + std::to_string(schedule_.published()) + ": " +
               e.what();
    cv_.notify_all();
  }
}

void LeaderApp::FailIfFailed(std::unique_lock<std::mutex>& lock) {
  if (failure_.empty()) return;
  const std::string failure = failure_;
  lock.unlock();
  runtime::Fail(*status_, failure);
}

int LeaderApp::Run() {
  const int agents = static_cast<int>(s_.scenario.vehicles.size());
  // One reader of swarm/leader and one status per agent process (runtime::Layout).
  const runtime::Layout layout = runtime::Layout::Parse("--layout", o_.layout, static_cast<uint32_t>(agents));
  const int processes = static_cast<int>(layout.size());
  runtime::SetAgentGroupNames(runtime::AgentGroupNames(layout));
  std::vector<runtime::Party> parties{
      runtime::MatchedAtLeast([&] { return clock_sub_->matched(); }, 1, "the plant"),
      runtime::MatchedAtLeast([&] { return leader_pub_->matched(); }, processes, "the agent processes")};
  // Step 0 goes out before the plant starts, so wait until every agent says it
  // is ready: only then has its reader matched this writer too. A reader that
  // has not yet discovered the writer drops the sample, and on a lossy link
  // that discovery can come well after the writer's side is matched.
  for (size_t g = 0; g < layout.size(); ++g) parties.push_back(runtime::ReadyParty(*status_, layout.Name(g)));
  runtime::WaitForParties(parties, *status_, "leader", o_.startup_timeout_s);
  {
    std::unique_lock<std::mutex> lock(mu_);
    PublishOrFail([this] {
      if (schedule_.published() == 0) PublishBlock(schedule_.FirstBlock());
    });
    last_progress_ = Clock::now();
    FailIfFailed(lock);
  }
  status_->Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  // Once the plant has started (a clock came, and OnClock set last_progress_): the step timeout.
  const auto limit = [&] { return clock_step_ >= 0 ? runtime::WaiterStepTimeout_s(o_) : o_.startup_timeout_s; };
  const auto stalled = [&] {
    const double quiet = std::chrono::duration<double>(Clock::now() - last_progress_).count();
    char line[160];
    std::snprintf(line, sizeof line, "leader: no clock from the plant for %.1f s (limit %g s) after step %ld", quiet,
                  limit(), clock_step_);
    return std::string(line);
  };
  runtime::Watch(lock, cv_, *status_, [&] { return finished_ || !failure_.empty(); }, limit, last_progress_, stalled);
  FailIfFailed(lock);
  lock.unlock();
  leader_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  status_->Publish(runtime::RunState::kDone);
  engine::log::Info("leader: done, " + std::to_string(schedule_.published()) + " steps published; rejected samples " +
                    std::to_string(rejected_.load()));
  if (o_.with_monitor) runtime::AwaitMonitor(*status_);
  return runtime::kExitOk;
}

}  // namespace swarm::leader
