// Workers: a few threads that run f(i) for i in 0..n-1 together, index i on
// part i mod (threads + 1), the caller of Run taking part 0; Run returns
// when every index is done. The plant integrates a step's vehicles with it
// (each vehicle on its own, so the numbers are the same whatever the split).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarm::plant {

class Workers {
 public:
  explicit Workers(size_t threads) : parts_(threads + 1) {
    // Each thread is given its part; the number of parts is fixed before any
    // starts (a thread must not read threads_ while this fills it).
    for (size_t k = 0; k < threads; ++k) threads_.emplace_back([this, k] { Loop(k + 1); });
  }
  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  size_t parts() const { return parts_; }

  // f must not throw.
  void Run(size_t n, const std::function<void(size_t)>& f) {
    if (parts_ == 1) {
      for (size_t i = 0; i < n; ++i) f(i);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = &f;
      n_ = n;
      pending_ = parts_ - 1;
      ++generation_;
    }
    cv_.notify_all();
    for (size_t i = 0; i < n; i += parts_) f(i);  // part 0 on this thread
    std::unique_lock<std::mutex> lock(mu_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void Loop(size_t part) {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      const std::function<void(size_t)>* f = job_;
      const size_t n = n_;
      lock.unlock();
      for (size_t i = part; i < n; i += parts_) (*f)(i);
      lock.lock();
      if (--pending_ == 0) done_cv_.notify_all();
    }
  }

  const size_t parts_;
  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(size_t)>* job_ = nullptr;
  size_t n_ = 0, pending_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace swarm::plant
