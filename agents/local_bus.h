// LocalBus: the tracking errors exchanged between controllers of ONE agent
// process (swarm_agent --id 1-3), handed over by a function call instead of a
// round trip through the process's own DDS transport.
//
// Why: with Fast DDS's intra-process delivery off (docs/dds.md), a sample
// between two controllers of one process still goes out through shared
// memory and comes back on the process's receive thread, a wake-up and
// context switches for every one. The bus hands it over directly. What each
// controller receives is unchanged: agent i subscribes only to its
// neighbours j in N_i, here as over DDS, and a sample goes through the same
// checks (AgentApp::OnError). An error still goes out on swarm/error/<j> too,
// for the neighbours in other processes.
//
// Locking: Deliver() must be called with no lock held; the handler takes the
// receiving controller's own lock. So a controller never holds its lock while
// another's runs, and two threads cannot take two controllers' locks in
// opposite orders (the deadlock that keeps intra-process delivery off).
//
// Life cycle: Subscribe() while the controllers are built, then Seal(),
// which publishes the subscriptions to every thread. Deliver() before Seal()
// hands nothing over: no error of a run can exist then (the plant starts
// after every controller is ready), so only a stray sample can cause one.
// The handlers must not run once their controller is destroyed: close every
// controller's DDS readers (the only callers of Deliver) before destroying
// any of them.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include "core/types.h"
#include "swarm_topics.h"

namespace swarm::agents {

class LocalBus {
 public:
  using Handler = std::function<void(const msg::TrackingError&)>;

  // The vehicles whose controllers this process runs.
  explicit LocalBus(const std::vector<uint32_t>& hosted) : hosted_(hosted.begin(), hosted.end()) {}

  bool Hosts(uint32_t id) const { return hosted_.count(id) != 0; }

  // `handler` receives every error vehicle `from` sends. Only before Seal(),
  // and only for a vehicle this process runs (aborts otherwise: a bug).
  void Subscribe(uint32_t from, Handler handler) {
    SWARM_ASSERT(!sealed_.load());
    SWARM_ASSERT(Hosts(from));
    handlers_[from].push_back(std::move(handler));
  }

  void Seal() { sealed_.store(true); }

  // Hands `m` to every subscriber of vehicle m.id(). No lock may be held.
  void Deliver(const msg::TrackingError& m) const {
    if (!sealed_.load()) return;  // before the run (see above)
    const auto it = handlers_.find(m.id());
    if (it == handlers_.end()) return;
    for (const Handler& h : it->second) h(m);
  }

 private:
  std::set<uint32_t> hosted_;
  std::map<uint32_t, std::vector<Handler>> handlers_;
  std::atomic<bool> sealed_{false};
};

}  // namespace swarm::agents
