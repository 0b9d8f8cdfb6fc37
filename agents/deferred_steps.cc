#include "agents/deferred_steps.h"

#include <algorithm>
#include <vector>

#include "core/types.h"

namespace swarm::agents {

namespace {

// Callbacks running on this thread (nested: a callback's posts reach other
// controllers through the LocalBus, whose posts nest in turn).
thread_local int depth = 0;
// The controllers to step before this thread's outermost callback ends, in
// the order queued; more join while they step.
thread_local std::vector<DeferredSteps::Step*> queue;

}  // namespace

int DeferredSteps::Depth() { return depth; }
void DeferredSteps::Enter() { ++depth; }
void DeferredSteps::Leave() { --depth; }
size_t DeferredSteps::Queued() { return queue.size(); }

void DeferredSteps::Defer(Step* s) {
  SWARM_ASSERT(depth > 0);
  queue.push_back(s);
}

void DeferredSteps::Drain() {
  // By index: stepping one may queue others behind it.
  size_t k = 0;
  try {
    for (; k < queue.size(); ++k) {
      if (k + 2 < queue.size()) queue[k + 2]->PrefetchObject();
      if (k + 1 < queue.size()) queue[k + 1]->PrefetchData();
      queue[k]->AdvanceDeferred();
    }
  } catch (...) {
    queue.erase(queue.begin(), queue.begin() + static_cast<long>(std::min(k + 1, queue.size())));
    throw;
  }
  queue.clear();
}

}  // namespace swarm::agents
