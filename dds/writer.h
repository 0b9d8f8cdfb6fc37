// swarm::dds::Writer<T, PubSubType>: a DataWriter on one topic, QoS from an
// XML endpoint profile, that never throws once constructed: write() returns
// false and counts the failure.
//
//   swarm::dds::Writer<swarm::msg::Command, swarm::msg::CommandPubSubType>
//       command_pub(participant, swarm::dds::CommandTopic(id));
//   if (!command_pub.write(command)) { ... }
//
// A Writer must not outlive its Participant's process, but may outlive the
// Participant object: it then stops (write() returns false).
#ifndef SWARM_DDS_WRITER_H_
#define SWARM_DDS_WRITER_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/common/InstanceHandle.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "dds/participant.h"

namespace swarm {
namespace dds {

template <class T, class PubSubType>
class Writer {
 public:
  // Throws std::invalid_argument for an unknown profile, std::runtime_error
  // if Fast DDS refuses the topic or the DataWriter.
  Writer(Participant& participant, const std::string& topic_name,
         const std::string& profile = kStreamWriterProfile)
      : alive_(participant.alive_token()), topic_name_(topic_name) {
    namespace fdds = eprosima::fastdds::dds;
    using eprosima::fastrtps::types::ReturnCode_t;
    publisher_ = participant.publisher();
    if (publisher_ == nullptr) throw std::runtime_error("DDS: participant has no publisher");
    fdds::Topic* topic = participant.GetTopic<PubSubType>(topic_name);
    fdds::DataWriterQos qos;
    // Across hosts a profile may have a "_lan" variant (faster loss repair).
    const bool lan = !participant.loopback_only() &&
                     publisher_->get_datawriter_qos_from_profile(profile + "_lan", qos) == ReturnCode_t::RETCODE_OK;
    if (!lan && publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::invalid_argument("No DDS data writer profile '" + profile + "' in '" +
                                  participant.profiles_file() + "'");
    }
    writer_ = publisher_->create_datawriter(topic, qos, &listener_,
                                            fdds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw std::runtime_error("DDS: create_datawriter(" + topic_name + ", " + profile + ") failed" +
                               participant.DeniedHint());
    }
  }

  ~Writer() { Close(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Publishes `sample`. False, and failures() + 1, if the writer is closed,
  // its participant is gone, or Fast DDS returns anything but RETCODE_OK
  // (e.g. RETCODE_TIMEOUT / OUT_OF_RESOURCES when a KEEP_ALL history is full).
  bool write(const T& sample) {
    if (writer_ == nullptr || alive_.expired()) {
      ++failures_;
      return false;
    }
    // The (data, handle) overload: in 2.9, write(void*) returns a bool, which
    // compares silently (and wrongly) against a ReturnCode_t. HANDLE_NIL: the
    // instance comes from the key. write() does not modify the sample.
    if (writer_->write(const_cast<T*>(&sample), eprosima::fastdds::dds::HANDLE_NIL) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      ++failures_;
      return false;
    }
    ++written_;
    return true;
  }

  // Deletes the DataWriter now (e.g. to unmatch before the process exits).
  // Idempotent; later write() calls return false.
  void Close() {
    if (writer_ != nullptr && !alive_.expired()) {
      (void)publisher_->delete_datawriter(writer_);
    }
    writer_ = nullptr;
  }

  // write() until it succeeds, for at most `patience`: a lock-step sample
  // that is not sent is never repaired, and the step stalls. A write fails
  // when Fast DDS runs out of room within the profile's max_blocking_time
  // (e.g. shared-memory buffers still held by a slow reader). Failed tries
  // count in failures(); retries() counts the tries after the first.
  bool WriteReliably(const T& sample, std::chrono::milliseconds patience = std::chrono::seconds(5)) {
    const auto until = std::chrono::steady_clock::now() + patience;
    for (;;) {
      if (write(sample)) return true;
      if (writer_ == nullptr || alive_.expired() || std::chrono::steady_clock::now() >= until) return false;
      ++retries_;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // Waits until every sample written so far is acknowledged by every
  // matched reliable reader. False on timeout or if closed.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    if (writer_ == nullptr || alive_.expired()) return false;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t max_wait(static_cast<int32_t>(ns / 1000000000),
                                                  static_cast<uint32_t>(ns % 1000000000));
    return writer_->wait_for_acknowledgments(max_wait) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  // Waits until at least `n` readers are matched. False on timeout.
  bool WaitForMatched(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(listener_.mutex);
    return listener_.cv.wait_for(lock, timeout, [&] { return listener_.matched >= n; });
  }

  int matched() const { return listener_.matched.load(); }
  uint64_t written() const { return written_.load(); }
  uint64_t failures() const { return failures_.load(); }
  uint64_t retries() const { return retries_.load(); }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  struct Listener : public eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& info) override {
      {
        std::lock_guard<std::mutex> lock(mutex);
        matched = info.current_count;
      }
      cv.notify_all();
    }
    std::mutex mutex;
    std::condition_variable cv;
    std::atomic<int> matched{0};
  };

  // Declared before writer_: the DataWriter must go before its listener.
  Listener listener_;
  std::weak_ptr<void> alive_;
  std::string topic_name_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> failures_{0};
  std::atomic<uint64_t> retries_{0};
};

}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_WRITER_H_
