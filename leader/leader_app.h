// leader: the virtual leader.
//
// Subscribes: swarm/clock, swarm/status.
// Publishes:  swarm/leader (p0 and derivatives, the formation frame R_r with
//             omega_r and its derivative), swarm/status.
//
// The virtual leader publishes steps 0..15 once every agent is ready; then it
// stays dds::kLeaderMinLeadSteps (9) ahead of the plant's clock or more,
// sending the trajectory in blocks (swarm::msg::LeaderBlock,
// dds::kLeaderBlockSteps steps each), so it is never on the lockstep's
// critical path and costs each agent one delivery per block.
//
// Non-virtual leader (--follow TOPIC): the leader forwards a real vehicle's
// navigation solution, a swarm::msg::VehicleState stream on TOPIC (p, v, a
// in NED; a bridge from the vehicle's autopilot publishes it), instead of the
// scenario's trajectory: step q carries the newest sample, its flight angles
// and the formation frame computed from it (jerk by finite differences of
// consecutive accelerations). In lockstep, step q >= 1 waits for a sample
// with t_s >= (q-1) T, so runs stay deterministic; in real time the newest
// sample is used. Until the first sample arrives, step 0 is the scenario's
// leader at t = 0. A following leader cannot look ahead: it sends blocks of
// one step, one step ahead of the clock.
#pragma once

#include <atomic>
#include <functional>
#include <optional>

#include "core/leader.h"
#include "leader/lead_schedule.h"
#include "runtime/process.h"

namespace swarm::leader {

class LeaderApp {
 public:
  LeaderApp(const engine::LoadedScenario& scenario, const runtime::Options& options);
  ~LeaderApp();
  int Run();

 private:
  msg::LeaderState StateAt(uint64_t step) const;
  void PublishBlock(uint64_t steps);  // the next `steps` steps (LeadSchedule caps them), with mu_ held
  void OnClock(const msg::Clock& c);
  void OnReal(const msg::VehicleState& m);
  void PublishDue();  // with mu_ held
  // Runs publish() with mu_ held; an exception becomes failure_ (listeners must not throw).
  void PublishOrFail(const std::function<void()>& publish);
  // With `lock` on mu_: if failure_ is set, unlocks and fails the run with it.
  void FailIfFailed(std::unique_lock<std::mutex>& lock);

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  long last_step_;
  std::mutex mu_;
  std::condition_variable cv_;
  LeadSchedule schedule_;  // which steps are published when (pure, unit-tested)
  bool finished_ = false;
  std::string failure_;  // set in a listener, reported by Run
  std::atomic<uint64_t> rejected_{0};
  runtime::Clock::time_point last_clock_at_{};  // when the newest accepted clock step arrived  // read by the status heartbeat thread (StatusBoard::SetRejectedCount)
  long clock_step_ = -1;  // newest clock step seen
  std::optional<msg::VehicleState> real_, real_prev_;
  runtime::Clock::time_point last_progress_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<runtime::StatusBoard> status_;
  std::unique_ptr<dds::Writer<msg::LeaderBlock, msg::LeaderBlockPubSubType>> leader_pub_;
  std::unique_ptr<dds::Reader<msg::Clock, msg::ClockPubSubType>> clock_sub_;
  std::unique_ptr<dds::Reader<msg::VehicleState, msg::VehicleStatePubSubType>> follow_sub_;
};

}  // namespace swarm::leader
