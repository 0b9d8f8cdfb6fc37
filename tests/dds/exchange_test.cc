// Two participants exchange keyed samples on the loopback profile.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/writer.h"
#include "swarm_topicsPubSubTypes.h"
#include "tests/dds/dds_test_util.h"

extern char** environ;

namespace swarm {
namespace dds {
namespace test {

using StateWriter = Writer<msg::VehicleState, msg::VehicleStatePubSubType>;
using StateReader = Reader<msg::VehicleState, msg::VehicleStatePubSubType>;
using std::chrono::milliseconds;

constexpr uint32_t kIds = 10;     // instances (vehicles)
constexpr uint32_t kSteps = 100;  // samples per instance: 1000 in all

msg::VehicleState MakeState(uint32_t id, uint64_t step) {
  msg::VehicleState state;
  state.id(id);
  state.step(step);
  state.t_s(0.01 * static_cast<double>(step));
  state.p_m().x(1000.0 * id + static_cast<double>(step));
  state.v_mps().z(-1.0);
  state.speed_mps(20.0 + id);
  return state;
}

// Publishes kSteps rounds of one sample per instance. Every 16 rounds (half
// the KEEP_LAST depth of 32, so nothing unacknowledged is ever overwritten)
// waits until all is acknowledged; acknowledgements come with the periodic
// heartbeat (100 ms on loopback). Returns "" or an error.
std::string PublishRounds(StateWriter& writer, uint32_t ids, uint32_t steps) {
  for (uint64_t step = 0; step < steps; ++step) {
    for (uint32_t id = 0; id < ids; ++id) {
      if (!writer.write(MakeState(id, step))) return "write failed at step " + std::to_string(step);
    }
    if ((step + 1) % 16 != 0 && step + 1 != steps) continue;
    if (!writer.WaitForAcknowledgments(milliseconds(5000))) {
      return "no acknowledgment at step " + std::to_string(step);
    }
  }
  return "";
}

// Receives and checks: per instance, steps 0, 1, 2, ... in order, payload intact.
class StateSink {
 public:
  void operator()(const msg::VehicleState& state) {
    std::lock_guard<std::mutex> lock(mutex_);
    steps_[state.id()].push_back(state.step());
    if (state.p_m().x() != 1000.0 * state.id() + static_cast<double>(state.step()) ||
        state.speed_mps() != 20.0 + state.id() || state.v_mps().z() != -1.0) {
      ++corrupt_;
    }
  }
  void ExpectAll(uint32_t ids, uint32_t steps) {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(corrupt_, 0u);
    ASSERT_EQ(steps_.size(), ids);
    for (uint32_t id = 0; id < ids; ++id) {
      const std::vector<uint64_t>& got = steps_[id];
      ASSERT_EQ(got.size(), steps) << "instance " << id;
      for (uint64_t step = 0; step < steps; ++step) {
        ASSERT_EQ(got[step], step) << "instance " << id << " out of order";
      }
    }
  }

 private:
  std::mutex mutex_;
  std::map<uint32_t, std::vector<uint64_t>> steps_;
  uint64_t corrupt_ = 0;
};

// GIVEN two participants of one process on the loopback profile
// WHEN one publishes 1000 samples over 10 instances, lock-step
// THEN all arrive, in order per instance, none is rejected.
TEST(ExchangeTest, ThousandKeyedSamplesArriveInOrderPerInstance) {
  Participant publisher_participant(LoopbackConfig("exchange_pub"));
  Participant subscriber_participant(LoopbackConfig("exchange_sub"));
  const std::string topic = PrivateTopic("state");
  StateSink sink;
  StateReader reader(subscriber_participant, topic, std::ref(sink));
  StateWriter writer(publisher_participant, topic);
  ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
  ASSERT_TRUE(reader.WaitForMatched(1, milliseconds(10000)));

  ASSERT_EQ(PublishRounds(writer, kIds, kSteps), "");

  ASSERT_TRUE(WaitUntil([&] { return reader.received() >= kIds * kSteps; }, milliseconds(10000)))
      << "received " << reader.received();
  EXPECT_EQ(reader.received(), kIds * kSteps);
  EXPECT_EQ(reader.errors(), 0u);
  EXPECT_EQ(writer.failures(), 0u);
  sink.ExpectAll(kIds, kSteps);
}

// GIVEN a reader whose callback takes each sample by rvalue (kMoveSamples)
//   and moves it into a list it keeps, as the monitor moves samples into its
//   work queue
// WHEN 200 fleet samples of 1 to 50 vehicles each are published
// THEN every kept sample is whole: the next take did not reuse what was moved
//   out, nor leave an earlier sample's vehicles in a later one.
TEST(ExchangeTest, AMovingReaderKeepsEverySampleWhole) {
  using FleetWriter = Writer<msg::FleetState, msg::FleetStatePubSubType>;
  using FleetReader = Reader<msg::FleetState, msg::FleetStatePubSubType>;
  Participant publisher_participant(LoopbackConfig("exchange_move_pub"));
  Participant subscriber_participant(LoopbackConfig("exchange_move_sub"));
  const std::string topic = PrivateTopic("fleet");
  std::mutex mutex;
  std::vector<msg::FleetState> kept;
  FleetReader reader(subscriber_participant, topic, kMoveSamples, [&](msg::FleetState&& m) {
    std::lock_guard<std::mutex> lock(mutex);
    kept.push_back(std::move(m));
  });
  FleetWriter writer(publisher_participant, topic);
  ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
  ASSERT_TRUE(reader.WaitForMatched(1, milliseconds(10000)));
  constexpr uint32_t kSamples = 200;
  const auto size_of = [](uint32_t k) { return 1 + (k * 7) % 50; };  // sizes up and down
  for (uint32_t k = 0; k < kSamples; ++k) {
    msg::FleetState m;
    m.first_id(k);
    for (uint32_t i = 0; i < size_of(k); ++i) m.vehicles().push_back(MakeState(i + 1, k));
    ASSERT_TRUE(writer.write(m));
    if ((k + 1) % 16 == 0) {
      ASSERT_TRUE(writer.WaitForAcknowledgments(milliseconds(5000)));
    }
  }
  ASSERT_TRUE(WaitUntil([&] { return reader.received() >= kSamples; }, milliseconds(10000)))
      << "received " << reader.received();
  EXPECT_EQ(reader.errors(), 0u);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(kept.size(), kSamples);
  for (uint32_t k = 0; k < kSamples; ++k) {
    const msg::FleetState& m = kept[k];
    ASSERT_EQ(m.first_id(), k);
    ASSERT_EQ(m.vehicles().size(), size_of(k)) << "sample " << k;
    for (uint32_t i = 0; i < m.vehicles().size(); ++i) {
      const msg::VehicleState& v = m.vehicles()[i];
      ASSERT_EQ(v.id(), i + 1);
      ASSERT_EQ(v.step(), k);
      ASSERT_EQ(v.p_m().x(), 1000.0 * (i + 1) + k) << "sample " << k << " vehicle " << i + 1;
    }
  }
}

// Publishing side of the two-process test, run as `dds_test --writer-child`.
int RunWriterChild(int argc, char** argv) {
  if (argc != 6) return 3;
  try {
    ParticipantConfig config = LoopbackConfig("exchange_child");
    config.domain_id = static_cast<uint32_t>(std::strtoul(argv[2], nullptr, 10));
    config.partition = "swarm.test." + std::to_string(getppid());  // the parent test process's (LoopbackConfig)
    Participant participant(config);
    StateWriter writer(participant, argv[3]);
    const uint32_t ids = static_cast<uint32_t>(std::strtoul(argv[4], nullptr, 10));
    const uint32_t steps = static_cast<uint32_t>(std::strtoul(argv[5], nullptr, 10));
    if (!writer.WaitForMatched(1, milliseconds(10000))) return 4;
    if (!PublishRounds(writer, ids, steps).empty()) return 5;
    // Stay until the reader has gone, so nothing is cut off on exit.
    if (!WaitUntil([&] { return writer.matched() == 0; }, milliseconds(20000))) return 6;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "writer child: %s\n", e.what());
    return 7;
  }
}

// GIVEN a reader here and a writer in another process (shared memory or
// UDP on 127.0.0.1, as between the swarm processes)
// WHEN the child publishes 1000 samples over 10 instances
// THEN all arrive, in order per instance.
TEST(ExchangeTest, ThousandKeyedSamplesAcrossProcesses) {
  // Spawn first: Fast DDS opens its sockets without O_CLOEXEC, so a child
  // spawned later would inherit this participant's sockets.
  const std::string domain = std::to_string(PrivateDomainId());
  const std::string topic = PrivateTopic("state_across");
  const std::string ids = std::to_string(kIds);
  const std::string steps = std::to_string(kSteps);
  std::string self = "/proc/self/exe";
  std::string mode = "--writer-child";
  std::vector<char*> args = {self.data(), mode.data(), const_cast<char*>(domain.c_str()),
                             const_cast<char*>(topic.c_str()), const_cast<char*>(ids.c_str()),
                             const_cast<char*>(steps.c_str()), nullptr};
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, self.c_str(), nullptr, nullptr, args.data(), environ), 0);

  Participant participant(LoopbackConfig("exchange_parent"));
  StateSink sink;
  auto reader = std::make_unique<StateReader>(participant, topic, std::ref(sink));

  const bool all = WaitUntil([&] { return reader->received() >= kIds * kSteps; },
                             milliseconds(30000));
  reader->Close();  // unmatches: the child may exit
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_TRUE(all) << "received " << reader->received();
  EXPECT_EQ(reader->errors(), 0u);
  sink.ExpectAll(kIds, kSteps);
}

}  // namespace test
}  // namespace dds
}  // namespace swarm
