// Test helper for tests/integration/dds_run_test.sh: joins a running swarm's
// domain and publishes invalid samples that every process must reject and
// count, never use, in a run of one process per agent (groups of one
// vehicle): commands with an unknown id, stale commands and empty command
// batches on swarm/commands/2, NaN tracking errors and errors of a foreign
// vehicle on swarm/errors/1/2 and swarm/errors/1/3, states of a foreign
// vehicle on swarm/states/2, leader blocks that are empty or hold a NaN state
// for a step just ahead on swarm/leader, telemetry batches with a wrong id or
// a NaN record on swarm/telemetry/2, and swarm/fleet samples that are not
// whole steps of the fleet.
// Usage: rogue_publisher DOMAIN SECONDS [RUN_ID]
//        rogue_publisher hover DOMAIN RUN_ID TOPIC: publishes, for 20 s, the
//        VehicleState of a vehicle that hovers (no horizontal speed, so no
//        course) on TOPIC, for a leader that follows it (--leader-follow).
//        rogue_publisher probe DOMAIN RUN_ID SECONDS [KEY_DIR IDENTITY]: for
//        SECONDS, readers (clock, fleet, states/1, commands/2, errors/1/2,
//        telemetry/1) and writers (commands/1, states/2, errors/1/3,
//        leader, status) on the run's topics, with
//        the DDS-Security identity IDENTITY of KEY_DIR if given; prints what
//        matched and what was received and exits 0 if nothing matched and
//        nothing arrived, 3 otherwise (a secure run must not let it in),
//        4 if the participant itself was refused.
// With RUN_ID it joins that run's partition (runtime::RunPartition) and its
// samples reach the run's processes; without, it publishes in the default
// partition, which no run's process reads.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>
#include <algorithm>

#include <atomic>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/topics.h"
#include "dds/writer.h"
#include "swarm_topicsPubSubTypes.h"

namespace {
// A participant on `domain`, in run `run_id`'s partition (runtime::RunPartition), or
// in the default partition for an empty id.
swarm::dds::ParticipantConfig Config(const char* domain, const char* name, const std::string& run_id) {
  swarm::dds::ParticipantConfig config;
  config.domain_id = static_cast<uint32_t>(std::atoi(domain));
  config.name = name;
  if (!run_id.empty()) config.partition = "swarm.run." + run_id;
  return config;
}

int Hover(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: rogue_publisher hover DOMAIN RUN_ID TOPIC\n");
    return 2;
  }
  namespace sd = swarm::dds;
  namespace msg = swarm::msg;
  sd::Participant participant(Config(argv[2], "swarm_hover", argv[3]));
  sd::Writer<msg::VehicleState, msg::VehicleStatePubSubType> pub(participant, argv[4]);
  if (!pub.WaitForMatched(1, std::chrono::seconds(60))) return 1;
  for (int k = 0; k < 2000; ++k) {
    msg::VehicleState v;
    v.id(1);
    v.step(static_cast<uint64_t>(k));
    v.t_s(0.01 * k);
    v.p_m().z(-100.0);
    v.speed_mps(0.0);
    pub.write(v);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (pub.matched() == 0) break;  // the leader is gone
  }
  return 0;
}

// What a participant outside a secure run sees of it (probe mode).
int Probe(int argc, char** argv) {
  if (argc != 5 && argc != 7) {
    std::fprintf(stderr, "usage: rogue_publisher probe DOMAIN RUN_ID SECONDS [KEY_DIR IDENTITY]\n");
    return 2;
  }
  namespace sd = swarm::dds;
  namespace msg = swarm::msg;
  sd::ParticipantConfig config = Config(argv[2], "swarm_probe", argv[3]);
  if (argc == 7) {
    config.security_dir = argv[5];
    config.security_identity = argv[6];
  }
  std::unique_ptr<sd::Participant> participant;
  try {
    participant = std::make_unique<sd::Participant>(config);
  } catch (const std::exception& e) {
    std::printf("rogue_publisher probe: participant refused: %s\n", e.what());
    return 4;
  }
  std::atomic<long> received{0};
  int denied = 0;
  std::vector<std::function<int()>> matched;
  std::vector<std::shared_ptr<void>> keep;
  auto reader = [&](auto* tag, const std::string& topic) {
    using R = std::remove_pointer_t<decltype(tag)>;
    try {
      auto r = std::make_shared<R>(*participant, topic, [&](const auto&) { ++received; });
      matched.push_back([r] { return r->matched(); });
      keep.push_back(r);
    } catch (const std::runtime_error&) {
      ++denied;  // its own permissions (another CA's) do not grant it
    }
  };
  auto writer = [&](auto* tag, const std::string& topic) {
    using W = std::remove_pointer_t<decltype(tag)>;
    try {
      auto w = std::make_shared<W>(*participant, topic);
      matched.push_back([w] { return w->matched(); });
      keep.push_back(w);
    } catch (const std::runtime_error&) {
      ++denied;
    }
  };
  // Read and written topics are disjoint: a participant's own readers and
  // writers of one topic match each other, which would count as a way in.
  reader(static_cast<sd::Reader<msg::Clock, msg::ClockPubSubType>*>(nullptr), sd::ClockTopic());
  reader(static_cast<sd::Reader<msg::FleetState, msg::FleetStatePubSubType>*>(nullptr), sd::FleetTopic());
  reader(static_cast<sd::Reader<msg::StateBatch, msg::StateBatchPubSubType>*>(nullptr), sd::StatesTopic(1));
  reader(static_cast<sd::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>*>(nullptr), sd::CommandsTopic(2));
  reader(static_cast<sd::Reader<msg::ErrorBatch, msg::ErrorBatchPubSubType>*>(nullptr), sd::ErrorsTopic(1, 2));
  reader(static_cast<sd::Reader<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>*>(nullptr), sd::TelemetryTopic(1));
  writer(static_cast<sd::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>*>(nullptr), sd::CommandsTopic(1));
  writer(static_cast<sd::Writer<msg::StateBatch, msg::StateBatchPubSubType>*>(nullptr), sd::StatesTopic(2));
  writer(static_cast<sd::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType>*>(nullptr), sd::ErrorsTopic(1, 3));
  writer(static_cast<sd::Writer<msg::LeaderBlock, msg::LeaderBlockPubSubType>*>(nullptr), sd::LeaderTopic());
  writer(static_cast<sd::Writer<msg::Status, msg::StatusPubSubType>*>(nullptr), sd::StatusTopic());
  int most = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[4]));
  while (std::chrono::steady_clock::now() < end) {
    int now = 0;
    for (const auto& m : matched) now += m();
    most = std::max(most, now);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("rogue_publisher probe: %zu endpoints (%d denied by its own permissions), at most %d matches, "
              "%ld samples received\n",
              matched.size(), denied, most, received.load());
  return most == 0 && received.load() == 0 ? 0 : 3;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "hover") return Hover(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "probe") return Probe(argc, argv);
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: rogue_publisher DOMAIN SECONDS [RUN_ID]\n");
    return 2;
  }
  namespace sd = swarm::dds;
  namespace msg = swarm::msg;
  sd::Participant participant(Config(argv[1], "swarm_rogue", argc == 4 ? argv[3] : ""));
  sd::Writer<msg::CommandBatch, msg::CommandBatchPubSubType> command_pub(participant, sd::CommandsTopic(2));
  sd::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType> error_pub_2(participant, sd::ErrorsTopic(1, 2));
  sd::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType> error_pub_3(participant, sd::ErrorsTopic(1, 3));
  sd::Writer<msg::StateBatch, msg::StateBatchPubSubType> state_pub(participant, sd::StatesTopic(2));
  sd::Writer<msg::LeaderBlock, msg::LeaderBlockPubSubType> leader_pub(participant, sd::LeaderTopic());
  sd::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType> telemetry_pub(participant, sd::TelemetryTopic(2),
                                                                                sd::kLogWriterProfile);
  sd::Writer<msg::FleetState, msg::FleetStatePubSubType> fleet_pub(participant, sd::FleetTopic(), sd::kLogWriterProfile);
  // The plant reads swarm/commands/2; agents 2 and 3 read vehicle 1's errors,
  // agent 2 its states; all five agents read swarm/leader; the monitor reads
  // swarm/telemetry/2 and swarm/fleet.
  if (!command_pub.WaitForMatched(1, std::chrono::seconds(60)) || !error_pub_2.WaitForMatched(1, std::chrono::seconds(60)) ||
      !error_pub_3.WaitForMatched(1, std::chrono::seconds(60)) || !state_pub.WaitForMatched(1, std::chrono::seconds(60)) ||
      !leader_pub.WaitForMatched(5, std::chrono::seconds(60)) || !telemetry_pub.WaitForMatched(1, std::chrono::seconds(60)) ||
      !fleet_pub.WaitForMatched(1, std::chrono::seconds(60))) {
    std::fprintf(stderr, "rogue_publisher: the swarm's readers did not match\n");
    return 1;
  }
  // Start once the run is past step 10, so that a "stale" step-0 command is
  // really stale (at step 0 it would be a valid command).
  std::atomic<unsigned long long> clock_step{0};
  sd::Reader<msg::Clock, msg::ClockPubSubType> clock_sub(
      participant, sd::ClockTopic(), [&](const msg::Clock& c) { clock_step = c.step(); });
  for (int i = 0; i < 6000 && clock_step < 10; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (clock_step < 10) {
    std::fprintf(stderr, "rogue_publisher: the run did not start\n");
    return 1;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[2]));
  long sent = 0;
  while (std::chrono::steady_clock::now() < end) {
    msg::Command unknown;  // id 7 on vehicle 2's topic, finite, current-looking step
    unknown.id(7);
    unknown.step(100 + sent);
    unknown.load_factor(1.0);
    msg::Command stale;    // vehicle 2's id, but step 0: long past
    stale.id(2);
    stale.step(0);
    stale.load_factor(3.0);
    msg::ErrorBatch poisoned;  // vehicle 1's id, NaN error; and vehicle 4's, not of group 1
    poisoned.errors().emplace_back().id(1);
    poisoned.errors().back().step(clock_step + 1);
    poisoned.errors().back().e_m().x(nan);
    poisoned.errors().emplace_back().id(4);
    poisoned.errors().back().step(clock_step + 1);
    msg::StateBatch foreign_state;  // vehicle 4's state on vehicle 2's topic
    foreign_state.states().emplace_back().id(4);
    foreign_state.states().back().step(clock_step + 1);
    msg::CommandBatch commands;  // the unknown and the stale command
    commands.commands().push_back(unknown);
    commands.commands().push_back(stale);
    msg::LeaderBlock empty_block;  // no states at all
    msg::LeaderBlock nan_block;    // one state for a step just ahead, NaN position
    msg::LeaderState nan_leader;
    nan_leader.step(clock_step + 3);
    nan_leader.p0_m().x(nan);
    nan_block.states().push_back(nan_leader);
    msg::TelemetryBatch wrong_batch;  // id 7 on vehicle 2's topic
    wrong_batch.id(7);
    wrong_batch.records().emplace_back().id(7);
    msg::TelemetryBatch nan_batch;  // vehicle 2's id, one NaN record
    nan_batch.id(2);
    msg::Telemetry& nan_record = nan_batch.records().emplace_back();
    nan_record.id(2);
    nan_record.step(clock_step + 3);
    nan_record.e_m().x(nan);
    msg::FleetState partial_fleet;  // 3 states: not whole steps of 5 vehicles
    partial_fleet.vehicles().resize(3);
    command_pub.write(commands);
    command_pub.write(msg::CommandBatch{});  // empty
    error_pub_2.write(poisoned);
    error_pub_3.write(poisoned);
    state_pub.write(foreign_state);
    leader_pub.write(empty_block);
    leader_pub.write(nan_block);
    telemetry_pub.write(wrong_batch);
    telemetry_pub.write(nan_batch);
    fleet_pub.write(partial_fleet);
    ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("rogue_publisher: sent %ld of each invalid sample\n", sent);
  return 0;
}
