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
//        rogue_publisher flood DOMAIN RUN_ID SECONDS [KEY_DIR IDENTITY]: for
//        the whole run (or SECONDS), as fast as it can, invalid samples on
//        every topic of a run of one process per agent (see Flood).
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
#include <mutex>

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

// The participant of the probe and flood modes: argv = MODE DOMAIN RUN_ID
// SECONDS [KEY_DIR IDENTITY]; nullptr (and a line saying why) if DDS-Security
// refused it.
std::unique_ptr<swarm::dds::Participant> Join(int argc, char** argv, const char* name) {
  swarm::dds::ParticipantConfig config = Config(argv[2], name, argv[3]);
  if (argc == 7) {
    config.security_dir = argv[5];
    config.security_identity = argv[6];
  }
  try {
    return std::make_unique<swarm::dds::Participant>(config);
  } catch (const std::exception& e) {
    std::printf("rogue_publisher %s: participant refused: %s\n", argv[1], e.what());
    return nullptr;
  }
}

// What a participant outside a secure run sees of it (probe mode).
int Probe(int argc, char** argv) {
  if (argc != 5 && argc != 7) {
    std::fprintf(stderr, "usage: rogue_publisher probe DOMAIN RUN_ID SECONDS [KEY_DIR IDENTITY]\n");
    return 2;
  }
  namespace sd = swarm::dds;
  namespace msg = swarm::msg;
  const std::unique_ptr<sd::Participant> participant = Join(argc, argv, "swarm_probe");
  if (!participant) return 4;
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
  auto writer = [&](auto* tag, const std::string& topic, const char* profile = sd::kStreamWriterProfile) {
    using W = std::remove_pointer_t<decltype(tag)>;
    try {
      auto w = std::make_shared<W>(*participant, topic, profile);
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
  // Latched, as the run's: a volatile writer would not match their readers.
  writer(static_cast<sd::Writer<msg::Status, msg::StatusPubSubType>*>(nullptr), sd::StatusTopic(), sd::kStatusWriterProfile);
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

// Flood mode: a hostile participant on the run's domain and partition (for
// a run of one process per agent, the paper scenario's graph) that, from the
// moment the run starts until SECONDS have passed or the run ends, writes
// invalid samples on every topic of the run as fast as the machine lets it:
// out of range (steps far ahead, past the horizon, final_step early), NaN,
// wrong ids, batches filled to their bound with other vehicles' entries, and
// replays of the run's own commands, states and errors 30 steps late. Prints
// what it sent and matched; exit 0 if it wrote (1 if the run's readers never
// matched, 4 if its participant was refused).
int Flood(int argc, char** argv) {
  if (argc != 5 && argc != 7) {
    std::fprintf(stderr, "usage: rogue_publisher flood DOMAIN RUN_ID SECONDS [KEY_DIR IDENTITY]\n");
    return 2;
  }
  namespace sd = swarm::dds;
  namespace msg = swarm::msg;
  const std::unique_ptr<sd::Participant> participant = Join(argc, argv, "swarm_flood");
  if (!participant) return 4;
  sd::Participant& p = *participant;
  using CommandW = sd::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>;
  using StateW = sd::Writer<msg::StateBatch, msg::StateBatchPubSubType>;
  using ErrorW = sd::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType>;
  std::unique_ptr<CommandW> commands_2, commands_1;
  std::unique_ptr<StateW> states_2, states_1;
  std::unique_ptr<ErrorW> errors_1_2, errors_1_3, errors_2_1;
  std::unique_ptr<sd::Writer<msg::LeaderBlock, msg::LeaderBlockPubSubType>> leader;
  std::unique_ptr<sd::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>> telemetry;
  std::unique_ptr<sd::Writer<msg::FleetState, msg::FleetStatePubSubType>> fleet;
  std::unique_ptr<sd::Writer<msg::Clock, msg::ClockPubSubType>> clock;
  std::unique_ptr<sd::Writer<msg::Status, msg::StatusPubSubType>> status;
  // What the run itself sends, kept for replay.
  std::mutex mu;
  std::vector<msg::CommandBatch> seen_commands;
  std::vector<msg::StateBatch> seen_states;
  std::vector<msg::ErrorBatch> seen_errors;
  std::atomic<uint64_t> clock_step{0};
  std::atomic<bool> started{false}, final_seen{false};
  std::unique_ptr<sd::Reader<msg::Clock, msg::ClockPubSubType>> clock_sub;
  std::unique_ptr<sd::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>> commands_sub;
  std::unique_ptr<sd::Reader<msg::StateBatch, msg::StateBatchPubSubType>> states_sub;
  std::unique_ptr<sd::Reader<msg::ErrorBatch, msg::ErrorBatchPubSubType>> errors_sub;
  int denied = 0;
  auto make = [&](auto& ptr, auto&&... args) {
    using T = typename std::remove_reference_t<decltype(ptr)>::element_type;
    try {
      ptr = std::make_unique<T>(p, std::forward<decltype(args)>(args)...);
    } catch (const std::runtime_error&) {
      ++denied;  // its own permissions (another CA's keys) do not grant it
    }
  };
  make(commands_2, sd::CommandsTopic(2));
  make(commands_1, sd::CommandsTopic(1));
  make(states_2, sd::StatesTopic(2));
  make(states_1, sd::StatesTopic(1));
  make(errors_1_2, sd::ErrorsTopic(1, 2));
  make(errors_1_3, sd::ErrorsTopic(1, 3));
  make(errors_2_1, sd::ErrorsTopic(2, 1));
  make(leader, sd::LeaderTopic());
  make(telemetry, sd::TelemetryTopic(2));
  make(fleet, sd::FleetTopic());
  make(clock, sd::ClockTopic());
  make(status, sd::StatusTopic(), sd::kStatusWriterProfile);  // latched, as the real ones: a volatile writer does not match
  // Its own readers hear its own writers too: forged clocks carry a negative
  // time (the leader does not look at it), replays are recorded only once.
  make(clock_sub, sd::ClockTopic(), [&](const msg::Clock& c) {
    if (!(c.t_s() >= 0.0)) return;
    if (c.final_step()) final_seen = true;
    clock_step = std::max<uint64_t>(clock_step, c.step());
    started = true;
  });
  make(commands_sub, sd::CommandsTopic(1), [&](const msg::CommandBatch& b) {
    std::lock_guard<std::mutex> lock(mu);
    if (!b.commands().empty() && (seen_commands.empty() || b.commands().front().step() > seen_commands.back().commands().front().step())) {
      seen_commands.push_back(b);
    }
  });
  make(states_sub, sd::StatesTopic(1), [&](const msg::StateBatch& b) {
    std::lock_guard<std::mutex> lock(mu);
    if (!b.states().empty() && (seen_states.empty() || b.states().front().step() > seen_states.back().states().front().step())) {
      seen_states.push_back(b);
    }
  });
  make(errors_sub, sd::ErrorsTopic(2, 1), [&](const msg::ErrorBatch& b) {
    std::lock_guard<std::mutex> lock(mu);
    if (!b.errors().empty() && (seen_errors.empty() || b.errors().front().step() > seen_errors.back().errors().front().step())) {
      seen_errors.push_back(b);
    }
  });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::min(60.0, std::atof(argv[4])));
  while (!started && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto count_matched = [&] {
    int m = 0;
    for (const int x : {commands_2 ? commands_2->matched() : 0, states_2 ? states_2->matched() : 0,
                        errors_1_2 ? errors_1_2->matched() : 0, leader ? leader->matched() : 0,
                        errors_1_3 ? errors_1_3->matched() : 0, telemetry ? telemetry->matched() : 0,
                        fleet ? fleet->matched() : 0, status ? status->matched() : 0}) {  // not the clock: its own reader matches
      m += x;
    }
    return m;
  };
  if (!started) {
    std::printf("rogue_publisher flood: the run never reached it (%d endpoints denied by its own permissions, "
                "%d matches)\n", denied, count_matched());
    return 1;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const uint64_t far = 1000000000ULL;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[4]));
  uint64_t sent = 0, replayed = 0, rounds = 0;
  size_t replay_c = 0, replay_s = 0, replay_e = 0;
  // $FLOOD_ONLY=commands,states,... limits it to those kinds (debugging).
  const char* only_env = std::getenv("FLOOD_ONLY");
  const std::string only = only_env != nullptr ? only_env : "";
  const auto on = [&](const char* kind) { return only.empty() || only.find(kind) != std::string::npos; };
  auto w = [&](auto& writer, const auto& sample) {
    if (writer && writer->write(sample)) ++sent;
  };
  while (std::chrono::steady_clock::now() < end && !final_seen) {
    const uint64_t k = clock_step;
    ++rounds;
    // Commands for the plant (vehicle 2's topic): unknown id, NaN (for the
    // next and the current step), a hold, far ahead, stale, and a batch of
    // 256 commands of vehicles that are not 2.
    if (on("commands")) {
      msg::CommandBatch b;
      b.commands().emplace_back().id(7);
      b.commands().back().step(k + 1);
      b.commands().emplace_back().id(2);
      b.commands().back().step(k + 1);
      b.commands().back().load_factor(nan);
      // The step the plant waits on: a NaN one and a hold (vehicle 2
      // controls), both invalid; neither may answer for it, however late its
      // real command comes (the test freezes agent 2 meanwhile).
      b.commands().emplace_back().id(2);
      b.commands().back().step(k);
      b.commands().back().load_factor(nan);
      b.commands().emplace_back().id(2);
      b.commands().back().step(k);
      b.commands().back().holds(true);
      b.commands().emplace_back().id(2);
      b.commands().back().step(k + far);
      if (k > 0) {
        // Stale: an earlier step. (Step 0 itself is no forgery of a stale
        // command while the plant is still at step 0: it is a valid command
        // for the open step, which the plant cannot tell from the real one
        // without DDS-Security, and it once came first.)
        b.commands().emplace_back().id(2);
        b.commands().back().step(k - 1);
      }
      w(commands_2, b);
      msg::CommandBatch full;
      for (uint32_t i = 0; i < 256; ++i) full.commands().emplace_back().id(1000 + i);
      w(commands_2, full);
    }
    // States for agent 2: a foreign vehicle's, a NaN one, one far ahead, and
    // a batch of 256 states of other vehicles.
    if (on("states")) {
      msg::StateBatch b;
      b.states().emplace_back().id(4);
      b.states().back().step(k + 1);
      b.states().emplace_back().id(2);
      b.states().back().step(k + 1);
      b.states().back().p_m().x(nan);
      b.states().emplace_back().id(2);
      b.states().back().step(k + far);
      w(states_2, b);
      msg::StateBatch full;
      for (uint32_t i = 0; i < 256; ++i) full.states().emplace_back().id(2000 + i);
      w(states_2, full);
    }
    // Errors for agents 2 and 3: NaN, a vehicle that is not of group 1, far
    // ahead, and 256 errors of unknown vehicles.
    if (on("errors")) {
      msg::ErrorBatch b;
      b.errors().emplace_back().id(1);
      b.errors().back().step(k + 1);
      b.errors().back().e_m().x(nan);
      b.errors().emplace_back().id(4);
      b.errors().back().step(k + 1);
      b.errors().emplace_back().id(1);
      b.errors().back().step(k + far);
      w(errors_1_2, b);
      w(errors_1_3, b);
      msg::ErrorBatch full;
      for (uint32_t i = 0; i < 256; ++i) full.errors().emplace_back().id(3000 + i);
      w(errors_1_3, full);
    }
    // The leader topic: empty, NaN, far ahead, 64 states far ahead.
    if (on("leader")) {
      w(leader, msg::LeaderBlock{});
      msg::LeaderBlock b;
      b.states().emplace_back().step(k + 2);
      b.states().back().p0_m().x(nan);
      w(leader, b);
      msg::LeaderBlock ahead;
      for (uint64_t i = 0; i < 64; ++i) ahead.states().emplace_back().step(k + far + i);
      w(leader, ahead);
    }
    // Telemetry and fleet for the monitor: wrong id, NaN record, past the
    // horizon, not whole steps.
    if (on("telemetry")) {
      msg::TelemetryBatch wrong;
      wrong.id(7);
      wrong.records().emplace_back().id(7);
      w(telemetry, wrong);
      msg::TelemetryBatch bad;
      bad.id(2);
      bad.records().emplace_back().id(2);
      bad.records().back().step(k + 3);
      bad.records().back().e_m().x(nan);
      bad.records().emplace_back().id(2);
      bad.records().back().step(k + far);
      w(telemetry, bad);
      msg::FleetState partial;
      partial.vehicles().resize(3);
      w(fleet, partial);
    }
    // The clock, for the leader: the last step's final sample long before
    // it, a step far ahead, NaN time.
    if (on("clock")) {
      msg::Clock c;
      c.step(k + 5);
      c.t_s(-1.0);
      c.final_step(true);
      w(clock, c);
      c.step(k + far);
      c.final_step(false);
      w(clock, c);
      c.step(k);
      c.t_s(-nan);
      w(clock, c);
    }
    // A status of another run saying the plant failed.
    if (on("status")) {
      msg::Status st;
      st.id(1000002);  // runtime::kPlantStatusId
      st.role(1);
      st.state(4);
      st.message("plant: forged failure");
      st.run_id("not-this-run");
      w(status, st);
    }
    // Replays: the run's own samples, 30 steps late.
    if (on("replay")) {
      std::lock_guard<std::mutex> lock(mu);
      while (replay_c < seen_commands.size() && !seen_commands[replay_c].commands().empty() &&
             seen_commands[replay_c].commands().front().step() + 30 <= k) {
        w(commands_1, seen_commands[replay_c++]);
        ++replayed;
      }
      while (replay_s < seen_states.size() && !seen_states[replay_s].states().empty() &&
             seen_states[replay_s].states().front().step() + 30 <= k) {
        w(states_1, seen_states[replay_s++]);
        ++replayed;
      }
      while (replay_e < seen_errors.size() && !seen_errors[replay_e].errors().empty() &&
             seen_errors[replay_e].errors().front().step() + 30 <= k) {
        w(errors_2_1, seen_errors[replay_e++]);
        ++replayed;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  std::printf("rogue_publisher flood: %llu samples written in %llu rounds (%llu of them replays), "
              "%d endpoints denied by its own permissions, %d matches at the end, clock at step %llu\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(rounds),
              static_cast<unsigned long long>(replayed), denied, count_matched(),
              static_cast<unsigned long long>(clock_step.load()));
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "hover") return Hover(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "probe") return Probe(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "flood") return Flood(argc, argv);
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
