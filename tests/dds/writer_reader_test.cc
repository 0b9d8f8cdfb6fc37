// Writer / Reader helpers: failures are counted, not thrown; status latching.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/topics.h"
#include "dds/writer.h"
#include "swarm_topicsPubSubTypes.h"
#include "tests/dds/dds_test_util.h"

namespace swarm {
namespace dds {
namespace test {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;
using std::chrono::milliseconds;
using ClockWriter = Writer<msg::Clock, msg::ClockPubSubType>;
using ClockReader = Reader<msg::Clock, msg::ClockPubSubType>;
using StateWriter = Writer<msg::VehicleState, msg::VehicleStatePubSubType>;
using StateReader = Reader<msg::VehicleState, msg::VehicleStatePubSubType>;
using StatusWriter = Writer<msg::Status, msg::StatusPubSubType>;
using StatusReader = Reader<msg::Status, msg::StatusPubSubType>;

TEST(WriterTest, WriteAfterCloseReturnsFalse) {
  Participant participant(LoopbackConfig("close"));
  ClockWriter writer(participant, PrivateTopic("clock"));
  msg::Clock clock;
  EXPECT_TRUE(writer.write(clock));
  writer.Close();
  writer.Close();  // idempotent
  EXPECT_FALSE(writer.write(clock));
  EXPECT_EQ(writer.written(), 1u);
  EXPECT_EQ(writer.failures(), 1u);
  EXPECT_FALSE(writer.WaitForAcknowledgments(milliseconds(10)));
}

// One host: the 100 ms heartbeat (shared memory loses nothing; each heartbeat
// costs every reader a wake-up) and 10 ms NACK suppression (with 0, every
// sample to every reader wakes the writer's event thread). Across hosts
// Writer picks the "_lan" variant, whose 2 ms heartbeat and no suppression
// repair a lost packet quickly.
TEST(WriterTest, LoopbackWritersUseTheSlowHeartbeatAndLanVariantsTheFastOne) {
  Participant participant(LoopbackConfig("heartbeat"));
  ASSERT_TRUE(participant.loopback_only());
  ClockWriter stream(participant, PrivateTopic("clock"));
  StateWriter log(participant, PrivateTopic("log"), kLogWriterProfile);
  for (auto* w : {stream.get(), log.get()}) {
    EXPECT_EQ(w->get_qos().reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 100000000u));
    EXPECT_EQ(w->get_qos().reliable_writer_qos().times.nackSupressionDuration, eprosima::fastrtps::Duration_t(0, 10000000u));
  }
  for (const std::string profile : {kStreamWriterProfile, kLogWriterProfile}) {
    eprosima::fastdds::dds::DataWriterQos qos;
    ASSERT_EQ(participant.publisher()->get_datawriter_qos_from_profile(profile + "_lan", qos), ReturnCode_t::RETCODE_OK)
        << profile;
    EXPECT_EQ(qos.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 2000000u)) << profile;
    EXPECT_EQ(qos.reliable_writer_qos().times.nackSupressionDuration, eprosima::fastrtps::Duration_t(0, 0u)) << profile;
  }
}

// fastddsgen 2.3 maps string<512> to fixed_string<512>: the setter
// truncates, so an over-long status message is sent cut, never refused.
TEST(WriterTest, BoundedStringIsTruncatedNotRefused) {
  Participant participant(LoopbackConfig("bounded"));
  StatusWriter writer(participant, PrivateTopic("status"), kStatusWriterProfile);
  msg::Status status;
  status.message(std::string(600, 'x'));
  EXPECT_EQ(status.message().size(), 512u);
  EXPECT_TRUE(writer.write(status));
  EXPECT_EQ(writer.failures(), 0u);
}

// GIVEN a KEEP_ALL writer with the default resource limits (the trap the
//       swarm profiles avoid) and a matched reader that stops taking
// WHEN the writer keeps writing
// THEN write() returns false once the instance's history is full (sample
//      ~401: max_samples_per_instance 400; an unkeyed topic lasts until
//      max_samples 5000) instead of blocking for ever or crashing.
TEST(WriterTest, FullKeepAllHistoryMakesWriteReturnFalse) {
  const std::string file = "/tmp/swarm_dds_test_" + std::to_string(getpid()) + "_keep_all.xml";
  {
    std::ofstream out(file);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
           "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
           "<publisher profile_name=\"test_keep_all_writer\">"
           "<topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>"
           "<qos><reliability><kind>RELIABLE</kind>"
           "<max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>"
           "<data_sharing><kind>OFF</kind></data_sharing></qos></publisher>\n"
           "<subscriber profile_name=\"test_keep_all_reader\">"
           "<topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>"
           "<qos><reliability><kind>RELIABLE</kind></reliability>"
           "<data_sharing><kind>OFF</kind></data_sharing></qos></subscriber>\n"
           "</profiles></dds>\n";
  }
  ASSERT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file),
            ReturnCode_t::RETCODE_OK);
  std::remove(file.c_str());

  Participant a(LoopbackConfig("keep_all_a"));
  Participant b(LoopbackConfig("keep_all_b"));
  std::mutex mutex;
  std::condition_variable cv;
  bool release = false;
  StateReader reader(b, PrivateTopic("state"), [&](const msg::VehicleState&) {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return release; });  // stops this reader's receive thread
  }, "test_keep_all_reader");
  StateWriter writer(a, PrivateTopic("state"), "test_keep_all_writer");
  ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
  ASSERT_TRUE(reader.WaitForMatched(1, milliseconds(10000)));

  msg::VehicleState state;  // one instance, id 0
  uint64_t first_failure = 0;
  for (uint64_t step = 1; step <= 10000 && first_failure == 0; ++step) {
    state.step(step);
    if (!writer.write(state)) first_failure = step;
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    release = true;
  }
  cv.notify_all();
  RecordProperty("first_failure", static_cast<int>(first_failure));
  // 400 samples fill the instance, plus what the reader took (and
  // acknowledged) before its thread stopped: a few on an idle machine (401
  // to 410 seen), more when the writer's thread was descheduled meanwhile;
  // not an exact count (a flake under ctest -j). What is asserted: no write
  // fails before the history is full, and one fails soon after (far before
  // the 5000 of max_samples: the instance limit is the one that acts).
  EXPECT_GT(first_failure, 400u);
  EXPECT_LT(first_failure, 1000u) << "first failure at " << first_failure;
  EXPECT_EQ(writer.failures(), 1u);
}

// A Writer or Reader that outlives its Participant object stops cleanly.
TEST(WriterTest, WriteAfterParticipantDestroyedReturnsFalse) {
  auto participant = std::make_unique<Participant>(LoopbackConfig("destroyed"));
  ClockWriter writer(*participant, PrivateTopic("clock"));
  ClockReader reader(*participant, PrivateTopic("clock"), [](const msg::Clock&) {});
  participant.reset();
  EXPECT_FALSE(writer.write(msg::Clock()));
  EXPECT_EQ(writer.failures(), 1u);
}  // the Writer and Reader destructors must not touch the deleted entities

TEST(WriterTest, ConstructionErrorsThrow) {
  Participant participant(LoopbackConfig("errors"));
  EXPECT_THROW(ClockWriter(participant, PrivateTopic("clock"), "no_such_profile"),
               std::invalid_argument);
  EXPECT_THROW(ClockReader(participant, PrivateTopic("clock"), ClockReader::Callback()),
               std::invalid_argument);
  // One topic name, one type.
  ClockWriter clock_writer(participant, PrivateTopic("typed"));
  EXPECT_THROW(StatusWriter(participant, PrivateTopic("typed"), kStatusWriterProfile),
               std::invalid_argument);
}

// GIVEN a reader whose callback throws on every other sample
// WHEN samples arrive
// THEN the exceptions are counted, and the other samples still delivered.
TEST(ReaderTest, CallbackExceptionsAreCounted) {
  Participant a(LoopbackConfig("throw_a"));
  Participant b(LoopbackConfig("throw_b"));
  std::mutex mutex;
  std::set<uint64_t> ok;
  ClockReader reader(b, PrivateTopic("clock"), [&](const msg::Clock& clock) {
    if (clock.step() % 2 == 1) throw std::runtime_error("odd");
    std::lock_guard<std::mutex> lock(mutex);
    ok.insert(clock.step());
  });
  ClockWriter writer(a, PrivateTopic("clock"));
  ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
  ASSERT_TRUE(reader.WaitForMatched(1, milliseconds(10000)));
  msg::Clock clock;
  for (uint64_t step = 0; step < 10; ++step) {
    clock.step(step);
    ASSERT_TRUE(writer.write(clock));
  }
  ASSERT_TRUE(WaitUntil([&] { return reader.received() == 10; }, milliseconds(5000)));
  EXPECT_EQ(reader.errors(), 5u);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(ok, (std::set<uint64_t>{0, 2, 4, 6, 8}));
}

// GIVEN status written by three processes (roles) before any reader exists
// WHEN a monitor joins late with the status profile
// THEN it gets each process's latest status (TRANSIENT_LOCAL, KEEP_LAST 1,
//      instance = (role, id), so id 0 of three roles are three instances).
TEST(ReaderTest, LateStatusReaderGetsLatestStatePerProcess) {
  Participant a(LoopbackConfig("status_a"));
  Participant b(LoopbackConfig("status_b"));
  const std::string topic = PrivateTopic("status");
  StatusWriter writer(a, topic, kStatusWriterProfile);
  for (uint32_t role = 0; role < 3; ++role) {
    msg::Status status;
    status.id(0);
    status.role(role);
    status.state(0);  // ready
    ASSERT_TRUE(writer.write(status));
    status.state(1);  // running: replaces ready
    ASSERT_TRUE(writer.write(status));
  }
  std::mutex mutex;
  std::multiset<std::pair<uint32_t, uint32_t>> got;  // (role, state)
  StatusReader reader(b, topic, [&](const msg::Status& status) {
    std::lock_guard<std::mutex> lock(mutex);
    got.emplace(status.role(), status.state());
  }, kStatusReaderProfile);
  ASSERT_TRUE(WaitUntil([&] { return reader.received() >= 3; }, milliseconds(10000)));
  EXPECT_TRUE(writer.WaitForAcknowledgments(milliseconds(5000)));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(got, (std::multiset<std::pair<uint32_t, uint32_t>>{{0, 1}, {1, 1}, {2, 1}}));
}

}  // namespace
}  // namespace test
}  // namespace dds
}  // namespace swarm
