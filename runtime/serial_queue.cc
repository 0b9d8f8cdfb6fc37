#include "runtime/serial_queue.h"

#include <exception>
#include <utility>

#include "engine/cmdline/log.h"

namespace swarm::runtime {

SerialQueue::SerialQueue(std::string name) : name_(std::move(name)) {
  thread_ = std::thread([this] { Loop(); });
}

SerialQueue::~SerialQueue() { Stop(); }

void SerialQueue::Post(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) return;
    jobs_.push_back(std::move(job));
    if (jobs_.size() > peak_) peak_ = jobs_.size();
  }
  cv_.notify_one();
}

void SerialQueue::Drain() {
  std::unique_lock<std::mutex> lock(mu_);
  idle_cv_.wait(lock, [this] { return (jobs_.empty() && !running_job_) || exited_; });
}

void SerialQueue::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

size_t SerialQueue::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return jobs_.size() + (running_job_ ? 1 : 0);
}

size_t SerialQueue::peak() const {
  std::lock_guard<std::mutex> lock(mu_);
  return peak_;
}

uint64_t SerialQueue::failed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return failed_;
}

void SerialQueue::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
    if (stop_) break;  // what is still queued is dropped
    std::function<void()> job = std::move(jobs_.front());
    jobs_.pop_front();
    running_job_ = true;
    lock.unlock();
    std::string error;
    try {
      job();
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception";
    }
    lock.lock();
    running_job_ = false;
    if (!error.empty()) {
      ++failed_;
      lock.unlock();
      engine::log::Warn(name_ + ": a queued job failed: " + error);
      lock.lock();
    }
    idle_cv_.notify_all();
  }
  jobs_.clear();
  exited_ = true;
  idle_cv_.notify_all();
}

}  // namespace swarm::runtime
