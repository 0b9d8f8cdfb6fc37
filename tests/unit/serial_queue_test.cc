// runtime/serial_queue.h: the monitor's samples are worked off the DDS
// receive thread in the order they came, one at a time; a job that throws
// does not stop the ones after it; Stop() on the way out drops what waits.
#include "runtime/serial_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swarm::runtime {
namespace {

TEST(SerialQueueTest, RunsJobsOneAtATimeInPostOrderFromSeveralThreads) {
  SerialQueue q("test");
  std::vector<int> seen;  // touched by the queue's thread only
  std::atomic<int> running{0}, overlap{0};
  // Two posting threads (two DDS readers): each one's jobs keep their order.
  auto poster = [&](int base) {
    for (int k = 0; k < 2000; ++k) {
      q.Post([&, v = base + k] {
        if (running.fetch_add(1) != 0) overlap.fetch_add(1);
        seen.push_back(v);
        running.fetch_sub(1);
      });
    }
  };
  std::thread a(poster, 0), b(poster, 100000);
  a.join();
  b.join();
  q.Drain();
  EXPECT_EQ(overlap.load(), 0);
  ASSERT_EQ(seen.size(), 4000u);
  int last_a = -1, last_b = 99999;
  for (int v : seen) {
    int& last = v < 100000 ? last_a : last_b;
    EXPECT_EQ(v, last + 1);
    last = v;
  }
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_GE(q.peak(), 1u);
  EXPECT_EQ(q.failed(), 0u);
}

TEST(SerialQueueTest, AThrowingJobIsCountedAndTheNextOnesStillRun) {
  SerialQueue q("test");
  std::atomic<int> after{0};
  q.Post([] { throw std::runtime_error("bad sample"); });
  q.Post([&] { after.fetch_add(1); });
  q.Post([] { throw 42; });
  q.Post([&] { after.fetch_add(1); });
  q.Drain();
  EXPECT_EQ(after.load(), 2);
  EXPECT_EQ(q.failed(), 2u);
}

TEST(SerialQueueTest, StopEndsAfterTheJobInHandAndDropsTheRest) {
  SerialQueue q("test");
  std::atomic<bool> started{false}, release{false};
  std::atomic<int> ran{0};
  q.Post([&] {
    started = true;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ran.fetch_add(1);
  });
  for (int k = 0; k < 10; ++k) q.Post([&] { ran.fetch_add(1); });
  while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::thread stopper([&] { q.Stop(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  release = true;
  stopper.join();
  EXPECT_EQ(ran.load(), 1);  // the job in hand finished; the ten waiting were dropped
  q.Post([&] { ran.fetch_add(1); });  // after Stop: dropped
  q.Drain();                          // returns: the thread has ended
  q.Stop();                           // idempotent
  EXPECT_EQ(ran.load(), 1);
  EXPECT_EQ(q.pending(), 0u);
}

}  // namespace
}  // namespace swarm::runtime
