#include "leader/leader_app.h"

#include <cmath>
#include <iostream>
#include <thread>

#include "core/agent.h"
#include "dds/topics.h"
#include "runtime/convert.h"

namespace swarm::leader {

using runtime::Clock;

LeaderApp::LeaderApp(const engine::LoadedScenario& scenario, const runtime::Options& options)
    : s_(scenario), o_(options), last_step_(scenario.scenario.timing.control_steps()) {
  participant_ = std::make_unique<dds::Participant>(runtime::MakeParticipantConfig(o_, "swarm_leader"));
  status_ = std::make_unique<runtime::StatusBoard>(*participant_, runtime::kLeaderStatusId, runtime::Role::kLeader,
                                                   [this] { cv_.notify_all(); });
  leader_pub_ = std::make_unique<dds::Writer<msg::LeaderState, msg::LeaderStatePubSubType>>(*participant_, dds::LeaderTopic());
  clock_sub_ = std::make_unique<dds::Reader<msg::Clock, msg::ClockPubSubType>>(
      *participant_, dds::ClockTopic(), [this](const msg::Clock& c) { OnClock(c); });
}

LeaderApp::~LeaderApp() { clock_sub_.reset(); }

void LeaderApp::Publish(uint64_t step) {
  const double t = step * s_.scenario.timing.control_period_s;
  const core::LeaderBroadcast b = core::MakeBroadcast(s_.scenario.leader->Evaluate(t), s_.scenario.frame);
  leader_pub_->write(runtime::ToMsg(step, b));
}

void LeaderApp::OnClock(const msg::Clock& c) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!std::isfinite(c.t_s()) || c.step() > static_cast<uint64_t>(last_step_)) {
    ++rejected_;
    return;
  }
  last_progress_ = Clock::now();
  // Keep one step ahead of the plant's clock.
  while (published_ <= c.step() + 1 && published_ <= static_cast<uint64_t>(last_step_)) Publish(published_++);
  if (c.final_step() || static_cast<long>(c.step()) >= last_step_) {
    finished_ = true;
    cv_.notify_all();
  }
}

int LeaderApp::Run() {
  const int agents = static_cast<int>(s_.scenario.vehicles.size());
  const std::vector<runtime::Party> parties{
      runtime::MatchedAtLeast([&] { return clock_sub_->matched(); }, 1, "the plant"),
      runtime::MatchedAtLeast([&] { return leader_pub_->matched(); }, agents, "the agents")};
  if (!runtime::WaitForParties(parties, *status_, "leader", o_.startup_timeout_s)) return runtime::kExitRuntime;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (published_ == 0) Publish(published_++);
    last_progress_ = Clock::now();
  }
  status_->Publish(runtime::RunState::kReady);
  std::unique_lock<std::mutex> lock(mu_);
  bool started = false;
  const auto limit = [&] {
    started = started || published_ > 1;
    return started ? o_.step_timeout_s : o_.startup_timeout_s;
  };
  const auto stalled = [&] { return "leader: no clock from the plant for " + std::to_string(limit()) + " s"; };
  if (!runtime::Watch(lock, cv_, *status_, [&] { return finished_; }, limit, last_progress_, stalled)) {
    return runtime::kExitRuntime;
  }
  lock.unlock();
  leader_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  status_->Publish(runtime::RunState::kDone);
  std::cout << "leader: done, " << published_ << " steps published; rejected samples " << rejected_ << std::endl;
  return runtime::kExitOk;
}

}  // namespace swarm::leader
