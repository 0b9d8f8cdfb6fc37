// leader: the virtual leader.
//
// Subscribes: swarm/clock, swarm/status.
// Publishes:  swarm/leader (p0 and derivatives, the formation frame R_r with
//             omega_r and its derivative), swarm/status.
//
// Step 0 is published once every agent's reader has matched; on clock k it
// publishes step k+1, one step ahead, so the leader is never on the
// lockstep's critical path.
#pragma once

#include "core/leader.h"
#include "runtime/process.h"

namespace swarm::leader {

class LeaderApp {
 public:
  LeaderApp(const engine::LoadedScenario& scenario, const runtime::Options& options);
  ~LeaderApp();
  int Run();

 private:
  void Publish(uint64_t step);
  void OnClock(const msg::Clock& c);

  const engine::LoadedScenario& s_;
  runtime::Options o_;
  long last_step_;
  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t published_ = 0;  // next step to publish
  bool finished_ = false;
  uint64_t rejected_ = 0;
  runtime::Clock::time_point last_progress_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<runtime::StatusBoard> status_;
  std::unique_ptr<dds::Writer<msg::LeaderState, msg::LeaderStatePubSubType>> leader_pub_;
  std::unique_ptr<dds::Reader<msg::Clock, msg::ClockPubSubType>> clock_sub_;
};

}  // namespace swarm::leader
