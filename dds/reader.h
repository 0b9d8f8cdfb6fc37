// swarm::dds::Reader<T, PubSubType>: a DataReader on one topic, QoS from an
// XML endpoint profile, that hands every valid sample to a callback.
//
// The callback runs inside DataReaderListener::on_data_available, on a Fast
// DDS receive thread (measured on the 2-core target: the lowest latency;
// waitsets add a thread hop, busy polling is worst). It is never called
// concurrently for one Reader. Keep it short and do not block in it; an
// exception it throws is caught and counted, never propagated into Fast DDS.
//
//   swarm::dds::Reader<swarm::msg::Clock, swarm::msg::ClockPubSubType>
//       clock_sub(participant, swarm::dds::ClockTopic(),
//                 [&](const swarm::msg::Clock& clock) { ... });
//
// A callback may also take the sample's writer (WriterId: its GUID), to
// tell one writer's samples from another's on the same topic. One that
// keeps the sample past the call (posts it to a work queue) takes it by
// rvalue, with the dds::kMoveSamples tag, and moves it instead of copying it:
// the next take deserializes into the same, emptied, sample.
//
//   Reader<Batch, BatchPubSubType> r(participant, topic, dds::kMoveSamples,
//       [&](Batch&& b) { queue.Post([b = std::move(b)] { ... }); });
#ifndef SWARM_DDS_READER_H_
#define SWARM_DDS_READER_H_

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/participant.h"

namespace swarm {
namespace dds {

// The writer of a sample: its GUID (participant prefix and entity id), as
// SampleInfo::publication_handle carries it. Without DDS-Security anyone on
// the domain can write a topic, but not with another writer's GUID.
struct WriterId {
  std::array<uint8_t, 16> value{};
  bool operator==(const WriterId& o) const { return value == o.value; }
  bool operator!=(const WriterId& o) const { return value != o.value; }
};

// The tag of a Reader whose callback takes each sample by rvalue.
struct MoveSamples {};
inline constexpr MoveSamples kMoveSamples{};

template <class T, class PubSubType>
class Reader {
 public:
  using Callback = std::function<void(const T&)>;
  using SourcedCallback = std::function<void(const T&, const WriterId&)>;
  using MovingCallback = std::function<void(T&&)>;

  // Throws std::invalid_argument for an empty callback or an unknown profile,
  // std::runtime_error if Fast DDS refuses the topic or the DataReader.
  Reader(Participant& participant, const std::string& topic_name, Callback callback,
         const std::string& profile = kStreamReaderProfile)
      : listener_(Taking(std::move(callback))), alive_(participant.alive_token()), topic_name_(topic_name) {
    Open(participant, profile);
  }
  Reader(Participant& participant, const std::string& topic_name, SourcedCallback callback,
         const std::string& profile = kStreamReaderProfile)
      : listener_(Taking(std::move(callback))), alive_(participant.alive_token()), topic_name_(topic_name) {
    Open(participant, profile);
  }
  Reader(Participant& participant, const std::string& topic_name, MoveSamples, MovingCallback callback,
         const std::string& profile = kStreamReaderProfile)
      : listener_(Taking(std::move(callback))), alive_(participant.alive_token()), topic_name_(topic_name) {
    Open(participant, profile);
  }

  ~Reader() { Close(); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Deletes the DataReader now; no callback runs after Close() returns.
  // Idempotent.
  void Close() {
    if (reader_ != nullptr && !alive_.expired()) {
      (void)subscriber_->delete_datareader(reader_);
    }
    reader_ = nullptr;
  }

  // Waits until at least `n` writers are matched. False on timeout.
  bool WaitForMatched(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(listener_.matched_mutex);
    return listener_.matched_cv.wait_for(lock, timeout, [&] { return listener_.matched >= n; });
  }

  int matched() const { return listener_.matched.load(); }
  // No writer matched: the process that writes this topic left (or its
  // participant lease ended). A process that died without a goodbye on one
  // host stays matched; see runtime::Silent.
  bool gone() const { return matched() == 0; }
  // Valid samples handed to the callback.
  uint64_t received() const { return listener_.received.load(); }
  // take() errors other than NO_DATA, plus exceptions thrown by the callback.
  uint64_t errors() const { return listener_.errors.load(); }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  // What the listener calls: the sample is its own, to read or to move from.
  using TakingCallback = std::function<void(T&, const WriterId&)>;
  // Empty stays empty: Open() refuses it.
  static TakingCallback Taking(Callback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](T& sample, const WriterId&) { cb(sample); };
  }
  static TakingCallback Taking(SourcedCallback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](T& sample, const WriterId& writer) { cb(sample, writer); };
  }
  static TakingCallback Taking(MovingCallback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](T& sample, const WriterId&) { cb(std::move(sample)); };
  }

  // The DataReader, once listener_ has its callback.
  void Open(Participant& participant, const std::string& profile) {
    const std::string& topic_name = topic_name_;
    namespace fdds = eprosima::fastdds::dds;
    using eprosima::fastrtps::types::ReturnCode_t;
    if (!listener_.callback) {
      throw std::invalid_argument("DDS: Reader on '" + topic_name + "' needs a callback");
    }
    subscriber_ = participant.subscriber();
    if (subscriber_ == nullptr) throw std::runtime_error("DDS: participant has no subscriber");
    fdds::Topic* topic = participant.GetTopic<PubSubType>(topic_name);
    fdds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::invalid_argument("No DDS data reader profile '" + profile + "' in '" +
                                  participant.profiles_file() + "'");
    }
    const fdds::StatusMask mask = fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched();
    reader_ = subscriber_->create_datareader(topic, qos, &listener_, mask);
    if (reader_ == nullptr) {
      throw std::runtime_error("DDS: create_datareader(" + topic_name + ", " + profile + ") failed" +
                               participant.DeniedHint());
    }
  }

  struct Listener : public eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(TakingCallback cb) : callback(std::move(cb)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      using eprosima::fastrtps::types::ReturnCode_t;
      std::lock_guard<std::mutex> lock(take_mutex);
      eprosima::fastdds::dds::SampleInfo info;
      for (;;) {
        const ReturnCode_t ret = reader->take_next_sample(&sample, &info);
        if (ret == ReturnCode_t::RETCODE_NO_DATA) break;
        if (ret != ReturnCode_t::RETCODE_OK) {
          ++errors;
          break;
        }
        if (!info.valid_data) continue;  // dispose / unregister notification
        ++received;
        WriterId writer;
        const eprosima::fastrtps::rtps::octet* handle = static_cast<const eprosima::fastdds::dds::SampleInfo&>(info)
                                                            .publication_handle.value;
        std::copy(handle, handle + writer.value.size(), writer.value.begin());
        try {
          callback(sample, writer);
        } catch (...) {
          ++errors;
        }
      }
    }

    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override {
      {
        std::lock_guard<std::mutex> lock(matched_mutex);
        matched = info.current_count;
      }
      matched_cv.notify_all();
    }

    TakingCallback callback;
    std::mutex take_mutex;
    T sample;  // reused by take_next_sample (moved from by a MovingCallback), guarded by take_mutex
    std::mutex matched_mutex;
    std::condition_variable matched_cv;
    std::atomic<int> matched{0};
    std::atomic<uint64_t> received{0};
    std::atomic<uint64_t> errors{0};
  };

  // Declared before reader_: the DataReader must go before its listener.
  Listener listener_;
  std::weak_ptr<void> alive_;
  std::string topic_name_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_READER_H_
