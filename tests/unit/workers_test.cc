// plant/workers.h: every index is run exactly once, whatever the number of
// threads and of indices, step after step (the plant integrates each vehicle
// of a step once: a vehicle skipped or integrated twice gives wrong physics).
#include "plant/workers.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace swarm::plant {
namespace {

TEST(WorkersTest, EveryIndexRunsOnceInEveryRunWhateverTheThreads) {
  for (size_t threads : {0u, 1u, 2u, 3u, 7u}) {
    // Built and used at once, again and again: the threads start while the
    // first Run is handed out (how an early thread once took the wrong part).
    for (int build = 0; build < 20; ++build) {
      Workers w(threads);
      EXPECT_EQ(w.parts(), threads + 1);
      for (size_t n : {0u, 1u, 5u, 64u, 1000u}) {
        std::vector<std::atomic<int>> runs(n);
        for (auto& r : runs) r = 0;
        w.Run(n, [&](size_t i) { runs[i].fetch_add(1); });
        for (size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "index " << i << " of " << n << ", " << threads << " threads";
      }
    }
  }
}

}  // namespace
}  // namespace swarm::plant
