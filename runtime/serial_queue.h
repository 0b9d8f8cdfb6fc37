// runtime::SerialQueue: one thread that runs posted jobs one at a time, in
// the order they were posted. A DDS callback that has more to do than copy
// its sample posts the work here, so the receive thread it runs on (shared by
// every reader of the participant, swarm/status included) is free for the
// next sample at once: a process that falls behind then still hears every
// heartbeat, instead of taking the parties it cannot hear in time for gone.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace swarm::runtime {

class SerialQueue {
 public:
  // `name` is for the message of a job that throws (logged, counted).
  explicit SerialQueue(std::string name);
  ~SerialQueue();  // Stop()
  SerialQueue(const SerialQueue&) = delete;
  SerialQueue& operator=(const SerialQueue&) = delete;

  // Runs `job` on the queue's thread after every job posted before it. After
  // Stop() a job is dropped.
  void Post(std::function<void()> job);
  // Returns once every job posted before the call has run.
  void Drain();
  // Ends the thread once the job in hand (if any) is done; what is still
  // queued is dropped (a process on its way out). Idempotent.
  void Stop();

  size_t pending() const;    // posted, not yet finished
  size_t peak() const;       // the most jobs that waited at once
  uint64_t failed() const;   // jobs that threw

 private:
  void Loop();

  const std::string name_;
  mutable std::mutex mu_;
  std::condition_variable cv_;       // a job or the stop, for the thread
  std::condition_variable idle_cv_;  // a job done, for Drain()
  std::deque<std::function<void()>> jobs_;
  bool running_job_ = false;
  bool stop_ = false;
  bool exited_ = false;  // the thread has left Loop()
  size_t peak_ = 0;
  uint64_t failed_ = 0;
  std::thread thread_;
};

}  // namespace swarm::runtime
