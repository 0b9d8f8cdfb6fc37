// Deferred steps: while a listener callback runs on a thread, a controller
// given a sample does not step at once; it is queued (Defer) and stepped
// once the callback has handed out all its samples, in the order queued, and
// the controllers it hands errors to on the LocalBus are queued behind it in
// turn. So a state batch of 500 vehicles steps each controller about twice
// (its track, then its control once its neighbours' errors are in), not once
// per sample, and the queue says which controllers step next: their data is
// asked of the memory ahead (measured at 1000 vehicles, the agents' steps are
// memory-bound: docs/benchmarks.md). The results do not depend on the order:
// StepAssembler orders what arrives by step. Pure (no DDS, no lock); the
// queue is per thread.
#pragma once

#include <cstddef>

namespace swarm::agents {

class DeferredSteps {
 public:
  // A controller to step after the current callback's samples.
  class Step {
   public:
    virtual void AdvanceDeferred() = 0;  // takes the controller's lock itself
    // Hints to the memory for what AdvanceDeferred reads, asked for the
    // controllers further down the queue while one steps: the object itself
    // two places behind it, then what it points to (read from the object, in
    // the cache by then) one place behind.
    virtual void PrefetchObject() const = 0;
    virtual void PrefetchData() const = 0;

   protected:
    ~Step() = default;
  };

  // Runs f as a listener callback on this thread; the outermost one then
  // steps what was queued (and what that queues, until none is left) before
  // it returns. Should a step throw, the ones behind it stay queued for this
  // thread's next callback (stepping one twice does nothing the second time).
  template <class F>
  static void AsCallback(F&& f) {
    Enter();
    try {
      f();
      if (Depth() == 1) Drain();
    } catch (...) {
      Leave();
      throw;
    }
    Leave();
  }

  // True inside a callback on this thread (also while its queue is stepped).
  static bool Dispatching() { return Depth() > 0; }
  // Queues `s` on this thread; only while Dispatching(). The caller queues a
  // controller once until it steps.
  static void Defer(Step* s);
  // Queued on this thread, not yet stepped.
  static size_t Queued();

 private:
  static int Depth();
  static void Enter();
  static void Leave();
  static void Drain();
};

}  // namespace swarm::agents
