// DDS-Security (dds/security.h): key folders, and what Fast DDS's builtin
// plugins then enforce between real participants on loopback.
#include "dds/security.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/topics.h"
#include "dds/writer.h"
#include "engine/scenario/scenario_loader.h"
#include "runtime/layout.h"
#include "runtime/options.h"
#include "runtime/security_grants.h"
#include "runtime/status_board.h"
#include "swarm_topicsPubSubTypes.h"
#include "tests/dds/dds_test_util.h"

namespace swarm {
namespace dds {
namespace test {
namespace {

namespace fs = std::filesystem;
using security::Grant;
using security::KeySpec;
using std::chrono::milliseconds;
using ClockWriter = Writer<msg::Clock, msg::ClockPubSubType>;
using ClockReader = Reader<msg::Clock, msg::ClockPubSubType>;

// How long "never" is: secure discovery and matching on loopback take well
// under a second here; three seconds is several discovery periods.
constexpr milliseconds kNever{3000};
constexpr milliseconds kMatch{15000};

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

mode_t Mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = "/tmp/swarm_security_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    root_ = tmpl;
    topic_ = PrivateTopic("clock");
    other_topic_ = PrivateTopic("other");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  // "talker" may publish topic_, "listener" may read it, "other" may only
  // read other_topic_.
  KeySpec Spec() const {
    KeySpec spec;
    spec.grants = {Grant{"talker", {topic_}, {}}, Grant{"listener", {}, {topic_}},
                   Grant{"other", {}, {other_topic_}}};
    spec.domain_min = spec.domain_max = PrivateDomainId();
    spec.partition = "swarm.test.*";  // LoopbackConfig's partition
    return spec;
  }

  ParticipantConfig Secure(const fs::path& folder, const std::string& identity) const {
    ParticipantConfig c = LoopbackConfig("secure_" + identity);
    c.security_dir = folder.string();
    c.security_identity = identity;
    return c;
  }

  fs::path root_;
  std::string topic_;
  std::string other_topic_;
};

// GIVEN a key spec WHEN the folder is written THEN it holds exactly the CA,
// the governance and five files... per identity, the folder is 0700 and every
// file 0600, and the signed documents carry the XML.
TEST_F(SecurityTest, KeyFolderHoldsOwnerOnlyFiles) {
  const fs::path dir = root_ / "keys";
  security::WriteKeyFolder(dir.string(), Spec());
  EXPECT_EQ(Mode(dir), 0700u);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
    EXPECT_EQ(Mode(e.path()), 0600u) << e.path();
  }
  std::set<std::string> expected;
  for (const char* id : {"talker", "listener", "other"}) {
    for (const std::string& f : security::FolderFiles(id)) expected.insert(f);
  }
  EXPECT_EQ(names, expected);
  const std::string governance = ReadAll(dir / "governance.p7s");
  EXPECT_NE(governance.find("pkcs7-signature"), std::string::npos);
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  const std::string permissions = ReadAll(dir / "listener.permissions.p7s");
  EXPECT_NE(permissions.find("<subject_name>O=swarm,CN=listener</subject_name>"), std::string::npos);
  EXPECT_NE(permissions.find("<topic>" + topic_ + "</topic>"), std::string::npos);
  EXPECT_EQ(permissions.find("<publish>"), std::string::npos);  // nothing to publish: no rule
  EXPECT_NE(ReadAll(dir / "talker.key.pem").find("PRIVATE KEY"), std::string::npos);
  // No file of a generated CA's private key anywhere.
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("ca.", 0) == 0) {
      EXPECT_EQ(ReadAll(e.path()).find("PRIVATE KEY"), std::string::npos) << e.path();
    }
  }
}

// GIVEN bad specs or an existing folder WHEN writing THEN invalid_argument,
// and nothing is created or changed (no half-written folder, no temporary).
TEST_F(SecurityTest, BadSpecsLeaveNothingBehind) {
  const fs::path dir = root_ / "keys";
  KeySpec bad = Spec();
  bad.grants.push_back(Grant{"bad name", {topic_}, {}});
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), bad), std::invalid_argument);
  bad = Spec();
  bad.grants.push_back(Grant{"talker", {}, {}});
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), bad), std::invalid_argument);
  bad = Spec();
  bad.grants.push_back(Grant{"ca", {}, {}});
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), bad), std::invalid_argument);
  bad = Spec();
  bad.ca_cert_file = (root_ / "missing.pem").string();
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), bad), std::invalid_argument);
  bad.ca_key_file = (root_ / "missing.key").string();
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), bad), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(root_));

  fs::create_directory(dir);
  std::ofstream(dir / "mine.txt") << "user data";
  EXPECT_THROW(security::WriteKeyFolder(dir.string(), Spec()), std::invalid_argument);
  EXPECT_EQ(ReadAll(dir / "mine.txt"), "user data");
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 1);
}

// GIVEN two identities of one folder WHEN the granted one writes THEN the
// granted one reads every sample, encrypted on the wire.
// GIVEN a key folder for payloads encrypted, and one for payloads signed,
// WHEN a granted talker writes samples of a padded type (Clock: 9 bytes of
// CDR, padded to 12) THEN the granted listener gets every one, in order.
// (Sign-only payload protection in Fast DDS 2.9 rejects padded payloads;
// GovernanceXml signs the submessage instead: this is its regression test.)
TEST_F(SecurityTest, GrantedParticipantsExchangeSamples) {
  for (const security::Protection protection : {security::Protection::kEncrypt, security::Protection::kSign}) {
    SCOPED_TRACE(security::ProtectionName(protection));
    const fs::path dir = root_ / (std::string("keys_") + security::ProtectionName(protection));
    KeySpec spec = Spec();
    spec.protection = protection;
    security::WriteKeyFolder(dir.string(), spec);
    Participant talker(Secure(dir, "talker"));
    Participant listener(Secure(dir, "listener"));
    EXPECT_EQ(talker.security_identity(), "talker");
    std::atomic<int> got{0};
    std::atomic<int> wrong{0};
    ClockReader reader(listener, topic_, [&](const msg::Clock& c) {
      if (c.step() == static_cast<uint64_t>(got.load()) && c.final_step() == (c.step() == 9)) {
        ++got;
      } else {
        ++wrong;
      }
    });
    ClockWriter writer(talker, topic_);
    ASSERT_TRUE(writer.WaitForMatched(1, kMatch));
    for (int i = 0; i < 10; ++i) {
      msg::Clock c;
      c.step(static_cast<uint64_t>(i));
      c.final_step(i == 9);
      ASSERT_TRUE(writer.WriteReliably(c));
    }
    EXPECT_TRUE(WaitUntil([&] { return got.load() == 10; }, kMatch)) << got.load();
    EXPECT_EQ(wrong.load(), 0);
  }
}

// GIVEN a secure talker WHEN a participant without security (or one of
// another CA, with the same identity names) joins the same domain and
// partition THEN it never matches: it receives nothing and what it writes
// never arrives.
TEST_F(SecurityTest, UnauthenticatedOrForeignParticipantsNeverMatch) {
  const fs::path dir = root_ / "keys";
  const fs::path foreign = root_ / "foreign";
  security::WriteKeyFolder(dir.string(), Spec());
  security::WriteKeyFolder(foreign.string(), Spec());  // same grants, another CA
  Participant talker(Secure(dir, "talker"));
  Participant listener(Secure(dir, "listener"));
  std::atomic<int> secure_got{0};
  ClockReader secure_reader(listener, topic_, [&](const msg::Clock&) { ++secure_got; });
  ClockWriter writer(talker, topic_);

  Participant plain(LoopbackConfig("plain"));
  Participant stranger(Secure(foreign, "listener"));
  Participant stranger_talker(Secure(foreign, "talker"));
  std::atomic<int> plain_got{0};
  std::atomic<int> stranger_got{0};
  ClockReader plain_reader(plain, topic_, [&](const msg::Clock&) { ++plain_got; });
  ClockReader stranger_reader(stranger, topic_, [&](const msg::Clock&) { ++stranger_got; });
  ClockWriter plain_writer(plain, topic_);
  ClockWriter stranger_writer(stranger_talker, topic_);

  // The stranger's own pair matches (its CA is consistent): the test would
  // see a broken folder, not a refusal, if it did not.
  ASSERT_TRUE(stranger_writer.WaitForMatched(1, kMatch));
  ASSERT_TRUE(writer.WaitForMatched(1, kMatch));
  const auto until = std::chrono::steady_clock::now() + kNever;
  uint64_t step = 1000;
  while (std::chrono::steady_clock::now() < until) {
    msg::Clock c;
    c.step(step++);
    writer.write(c);
    plain_writer.write(c);
    stranger_writer.write(c);
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_EQ(writer.matched(), 1);  // the granted listener only
  EXPECT_EQ(plain_writer.matched(), 1);  // its own reader only
  EXPECT_EQ(stranger_writer.matched(), 1);  // its own reader only
  EXPECT_EQ(plain_reader.matched(), 1);
  EXPECT_EQ(stranger_reader.matched(), 1);
  EXPECT_EQ(secure_reader.matched(), 1);
  EXPECT_GT(secure_got.load(), 0);
  // Each foreign reader got only its own side's samples: as many as its own
  // writer sent, never the secure talker's on top.
  EXPECT_LE(plain_got.load(), static_cast<int>(plain_writer.written()));
  EXPECT_LE(stranger_got.load(), static_cast<int>(stranger_writer.written()));
  EXPECT_LE(secure_got.load(), static_cast<int>(writer.written()));
}

// GIVEN identity "other" (may read other_topic_ only) WHEN it tries to read
// the talker's topic or to publish on it THEN the create call throws, and
// nothing it could have read arrives elsewhere.
TEST_F(SecurityTest, CreatingANotGrantedEndpointFails) {
  const fs::path dir = root_ / "keys";
  security::WriteKeyFolder(dir.string(), Spec());
  Participant other(Secure(dir, "other"));
  EXPECT_THROW(ClockReader(other, topic_, [](const msg::Clock&) {}), std::runtime_error);
  EXPECT_THROW(ClockWriter(other, topic_), std::runtime_error);
  EXPECT_THROW(ClockWriter(other, other_topic_), std::runtime_error);  // read-only grant
  ClockReader allowed(other, other_topic_, [](const msg::Clock&) {});
  // The listener may read but not write its topic.
  Participant listener(Secure(dir, "listener"));
  EXPECT_THROW(ClockWriter(listener, topic_), std::runtime_error);
  try {
    ClockWriter w(listener, topic_);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("permissions of identity 'listener'"), std::string::npos) << e.what();
  }
}

// GIVEN a folder WHEN one byte of a permissions document (or of the
// governance) is changed THEN the participant is refused at creation.
TEST_F(SecurityTest, TamperedDocumentsAreRefused) {
  const fs::path dir = root_ / "keys";
  security::WriteKeyFolder(dir.string(), Spec());
  auto tamper = [&](const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = ReadAll(file);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  };
  // "other" grants itself the talker's topic.
  tamper(dir / "other.permissions.p7s", "<topic>" + other_topic_, "<topic>*");
  EXPECT_THROW(Participant(Secure(dir, "other")), std::runtime_error);
  // Unauthenticated participants allowed.
  tamper(dir / "governance.p7s", "<allow_unauthenticated_participants>false",
         "<allow_unauthenticated_participants>true");
  EXPECT_THROW(Participant(Secure(dir, "talker")), std::runtime_error);
}

// GIVEN a private key readable by others, or a missing identity THEN the
// participant is refused before Fast DDS sees it, naming the file.
TEST_F(SecurityTest, LooseKeyModesAndMissingFilesAreRefused) {
  const fs::path dir = root_ / "keys";
  security::WriteKeyFolder(dir.string(), Spec());
  ::chmod((dir / "talker.key.pem").c_str(), 0644);
  try {
    Participant p(Secure(dir, "talker"));
    FAIL() << "a world-readable key was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("talker.key.pem"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Participant(Secure(dir, "nobody")), std::invalid_argument);
  ParticipantConfig no_identity = Secure(dir, "talker");
  no_identity.security_identity.clear();
  EXPECT_THROW(Participant{no_identity}, std::invalid_argument);
}

// GIVEN the user's own CA (made with the openssl tool) WHEN two folders are
// made from it (two machines, each with its own processes) THEN their
// participants authenticate each other and exchange samples, and the CA's
// key is never copied into a folder.
TEST_F(SecurityTest, FoldersOfTheUsersCaWorkTogether) {
  const fs::path key = root_ / "myca.key.pem";
  const fs::path cert = root_ / "myca.cert.pem";
  const std::string cmd = "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -sha256 -days 2"
                          " -subj '/O=lab/CN=lab CA' -keyout " + key.string() + " -out " + cert.string() +
                          " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  KeySpec a = Spec();
  a.ca_cert_file = cert.string();
  a.ca_key_file = key.string();
  a.grants = {Spec().grants[0]};
  KeySpec b = a;
  b.grants = {Spec().grants[1]};
  security::WriteKeyFolder((root_ / "host_a").string(), a);
  security::WriteKeyFolder((root_ / "host_b").string(), b);
  EXPECT_EQ(ReadAll(root_ / "host_a" / "ca.cert.pem"), ReadAll(cert));
  for (const auto& e : fs::directory_iterator(root_ / "host_a")) {
    if (e.path().filename().string().rfind("ca.", 0) == 0) {
      EXPECT_EQ(ReadAll(e.path()).find("PRIVATE KEY"), std::string::npos) << e.path();
    }
  }
  Participant talker(Secure(root_ / "host_a", "talker"));
  Participant listener(Secure(root_ / "host_b", "listener"));
  std::atomic<int> got{0};
  ClockReader reader(listener, topic_, [&](const msg::Clock&) { ++got; });
  ClockWriter writer(talker, topic_);
  ASSERT_TRUE(writer.WaitForMatched(1, kMatch));
  msg::Clock c;
  ASSERT_TRUE(writer.WriteReliably(c));
  EXPECT_TRUE(WaitUntil([&] { return got.load() == 1; }, kMatch));

  // A key that does not belong to the certificate is refused.
  const fs::path other_key = root_ / "other.key.pem";
  ASSERT_EQ(std::system(("openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out " +
                         other_key.string() + " 2>/dev/null").c_str()),
            0);
  a.ca_key_file = other_key.string();
  EXPECT_THROW(security::WriteKeyFolder((root_ / "host_c").string(), a), std::invalid_argument);
  EXPECT_FALSE(fs::exists(root_ / "host_c"));
}


// GIVEN the paper scenario's graph (one agent process per vehicle) and its
// run grants WHEN each process tries the topics of others THEN only its own
// are created: an agent reads the errors of its graph neighbours only and
// writes only its own commands; nobody but the plant writes a state and
// nobody but the agents writes a command.
TEST_F(SecurityTest, RunGrantsEnforceTheFormationGraph) {
  const engine::LoadedScenario s = engine::LoadScenarioFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  const core::Graph& graph = *s.scenario.graph;
  const uint32_t n = static_cast<uint32_t>(s.scenario.vehicles.size());
  const runtime::Layout layout(n);
  KeySpec spec = runtime::RunKeySpec(graph, layout, "", static_cast<int>(PrivateDomainId()), "");
  const fs::path dir = root_ / "run_keys";
  security::WriteKeyFolder(dir.string(), spec);
  ASSERT_EQ(spec.grants.size(), 3u + n);
  auto config = [&](const std::string& identity) {
    ParticipantConfig c = Secure(dir, identity);
    c.partition = runtime::RunPartition("t" + std::to_string(getpid()));
    return c;
  };
  using ErrorsReader = Reader<msg::ErrorBatch, msg::ErrorBatchPubSubType>;
  using ErrorsWriter = Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType>;
  using CommandsWriter = Writer<msg::CommandBatch, msg::CommandBatchPubSubType>;
  using StatesReader = Reader<msg::StateBatch, msg::StateBatchPubSubType>;
  using StatesWriter = Writer<msg::StateBatch, msg::StateBatchPubSubType>;
  using TelemetryReader = Reader<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>;
  int neighbour_pairs = 0, other_pairs = 0;
  for (uint32_t v = 1; v <= n; ++v) {
    Participant agent(config(runtime::AgentIdentity(v)));
    const std::vector<int>& nb = graph.neighbours(static_cast<int>(v) - 1);
    for (uint32_t u = 1; u <= n; ++u) {
      if (u == v) continue;
      const bool neighbour = std::find(nb.begin(), nb.end(), static_cast<int>(u) - 1) != nb.end();
      if (neighbour) {
        ++neighbour_pairs;
        EXPECT_NO_THROW(ErrorsReader(agent, ErrorsTopic(u, v), [](const msg::ErrorBatch&) {})) << v << " <- " << u;
        EXPECT_NO_THROW(ErrorsWriter(agent, ErrorsTopic(v, u))) << v << " -> " << u;
      } else {
        ++other_pairs;
        EXPECT_THROW(ErrorsReader(agent, ErrorsTopic(u, v), [](const msg::ErrorBatch&) {}), std::runtime_error)
            << v << " <- " << u;
        EXPECT_THROW(ErrorsWriter(agent, ErrorsTopic(v, u)), std::runtime_error) << v << " -> " << u;
      }
      EXPECT_THROW(ErrorsWriter(agent, ErrorsTopic(u, v)), std::runtime_error);  // posing as u
      EXPECT_THROW(CommandsWriter(agent, CommandsTopic(u)), std::runtime_error);
      EXPECT_THROW(StatesReader(agent, StatesTopic(u), [](const msg::StateBatch&) {}), std::runtime_error);
      EXPECT_THROW(TelemetryReader(agent, TelemetryTopic(u), [](const msg::TelemetryBatch&) {}), std::runtime_error);
    }
    EXPECT_NO_THROW(CommandsWriter(agent, CommandsTopic(v)));
    EXPECT_NO_THROW(StatesReader(agent, StatesTopic(v), [](const msg::StateBatch&) {}));
    EXPECT_THROW(StatesWriter(agent, StatesTopic(v)), std::runtime_error);
  }
  EXPECT_GT(neighbour_pairs, 0);
  EXPECT_GT(other_pairs, 0);  // the paper's graph is not complete
  Participant plant(config(runtime::kPlantIdentity));
  EXPECT_NO_THROW(StatesWriter(plant, StatesTopic(1)));
  EXPECT_THROW(CommandsWriter(plant, CommandsTopic(1)), std::runtime_error);
  EXPECT_THROW(ErrorsWriter(plant, ErrorsTopic(1, 2)), std::runtime_error);
  Participant leader(config(runtime::kLeaderIdentity));
  EXPECT_THROW(StatesWriter(leader, StatesTopic(1)), std::runtime_error);
  EXPECT_THROW(CommandsWriter(leader, CommandsTopic(1)), std::runtime_error);
  Participant monitor(config(runtime::kMonitorIdentity));
  EXPECT_NO_THROW(TelemetryReader(monitor, TelemetryTopic(3), [](const msg::TelemetryBatch&) {}));
  EXPECT_THROW(CommandsWriter(monitor, CommandsTopic(1)), std::runtime_error);
  EXPECT_THROW(StatesReader(monitor, StatesTopic(1), [](const msg::StateBatch&) {}), std::runtime_error);
}

// GIVEN a secure run's keys, the monitor's and the plant's status boards
// WHEN an authenticated process (agent 1's identity) tries to pose as the
//      plant: a writer on the plant's status topic, on the shared plain
//      topic, and, on its own status topic, a status with the plant's id
//      that says the plant failed
// THEN both writers are denied, the forged status is dropped and counted, and
//      the monitor still has the plant's own word only (running, not failed).
TEST_F(SecurityTest, NoIdentityCanWriteAnothersStatus) {
  const engine::LoadedScenario s = engine::LoadScenarioFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  const runtime::Layout layout(static_cast<uint32_t>(s.scenario.vehicles.size()));
  const fs::path dir = root_ / "run_keys";
  security::WriteKeyFolder(
      dir.string(), runtime::RunKeySpec(*s.scenario.graph, layout, "", static_cast<int>(PrivateDomainId()), ""));
  const std::string run_id = "t" + std::to_string(getpid());
  auto config = [&](const std::string& identity) {
    ParticipantConfig c = Secure(dir, identity);
    c.partition = runtime::RunPartition(run_id);
    return c;
  };
  runtime::Identity id;
  id.run_id = run_id;
  id.scenario_hash = "0123456789abcdef";
  id.version = "test";
  id.agent_status_ids = {1, 2, 3, 4, 5};
  Participant monitor_side(config(runtime::kMonitorIdentity));
  Participant plant_side(config(runtime::kPlantIdentity));
  Participant forger(config(runtime::AgentIdentity(1)));
  runtime::StatusBoard monitor(monitor_side, runtime::kMonitorStatusId, runtime::Role::kMonitor, id);
  runtime::StatusBoard plant(plant_side, runtime::kPlantStatusId, runtime::Role::kPlant, id);
  plant.Publish(runtime::RunState::kRunning);
  ASSERT_TRUE(WaitUntil([&] { return monitor.Seen(runtime::kPlantStatusId, runtime::RunState::kRunning); },
                        milliseconds(20000)));

  using StatusWriter = Writer<msg::Status, msg::StatusPubSubType>;
  EXPECT_THROW(StatusWriter(forger, StatusTopic(runtime::kPlantIdentity), kStatusWriterProfile), std::runtime_error);
  EXPECT_THROW(StatusWriter(forger, StatusTopic(), kStatusWriterProfile), std::runtime_error);
  StatusWriter own(forger, StatusTopic(runtime::AgentIdentity(1)), kStatusWriterProfile);
  ASSERT_TRUE(own.WaitForMatched(1, milliseconds(20000)));
  msg::Status forged;
  forged.id(runtime::kPlantStatusId);
  forged.role(static_cast<uint32_t>(runtime::Role::kPlant));
  forged.state(static_cast<uint32_t>(runtime::RunState::kFailed));
  forged.run_id(run_id);
  forged.scenario_hash(id.scenario_hash);
  forged.version(id.version);
  forged.message("plant: forged failure");
  ASSERT_TRUE(own.write(forged));
  forged.id(1);  // agent 1's id with the plant's role
  ASSERT_TRUE(own.write(forged));
  EXPECT_TRUE(WaitUntil([&] { return monitor.foreign() >= 2; }, milliseconds(10000))) << monitor.foreign();
  EXPECT_FALSE(monitor.Failed(runtime::kPlantStatusId));
  EXPECT_FALSE(monitor.Failed(1));
  EXPECT_EQ(monitor.OtherFailure(), "");
  EXPECT_TRUE(monitor.Seen(runtime::kPlantStatusId, runtime::RunState::kRunning));
}

// Groups: with agents 1-3 and 4-5 in two processes the grants follow the
// groups (runtime::NeighbourGroups), as GroupLink opens them.
TEST(SecurityGrantsTest, GroupsGetTheirNeighbourGroupsOnly) {
  const engine::LoadedScenario s = engine::LoadScenarioFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  const runtime::Layout layout = runtime::Layout::Parse("--layout", "1-3/4-5", 5);
  const std::vector<Grant> grants = runtime::RunGrants(*s.scenario.graph, layout);
  ASSERT_EQ(grants.size(), 5u);
  EXPECT_EQ(grants[3].identity, "agent-1");
  EXPECT_EQ(grants[4].identity, "agent-4");
  const std::vector<size_t> h = runtime::NeighbourGroups(layout, *s.scenario.graph, 0);
  auto has = [](const std::vector<std::string>& v, const std::string& t) {
    return std::find(v.begin(), v.end(), t) != v.end();
  };
  // Whether the two groups are neighbours decides both directions at once.
  const bool linked = !h.empty();
  EXPECT_EQ(has(grants[3].publish, ErrorsTopic(1, 4)), linked);
  EXPECT_EQ(has(grants[3].subscribe, ErrorsTopic(4, 1)), linked);
  EXPECT_EQ(has(grants[4].publish, ErrorsTopic(4, 1)), linked);
  EXPECT_FALSE(has(grants[3].publish, CommandsTopic(4)));
  EXPECT_TRUE(has(grants[0].subscribe, CommandsTopic(4)));  // the plant reads both groups
  EXPECT_TRUE(has(grants[0].publish, StatesTopic(1)));
  EXPECT_FALSE(has(grants[0].publish, StatesTopic(2)));     // 2 is in group 1
  // Statuses: each identity writes its own topic only, everyone reads all five.
  EXPECT_EQ(layout.Names(), (std::vector<uint32_t>{1, 4}));
  const std::vector<std::string> identities = runtime::RunIdentities({1, 4});
  ASSERT_EQ(identities.size(), grants.size());
  for (const Grant& g : grants) {
    EXPECT_FALSE(has(g.publish, StatusTopic())) << g.identity;
    EXPECT_FALSE(has(g.subscribe, StatusTopic())) << g.identity;
    for (const std::string& identity : identities) {
      EXPECT_EQ(has(g.publish, StatusTopic(identity)), identity == g.identity) << g.identity << " " << identity;
      EXPECT_TRUE(has(g.subscribe, StatusTopic(identity))) << g.identity << " " << identity;
    }
  }
  EXPECT_EQ(runtime::StatusIdentity(runtime::kPlantStatusId), "plant");
  EXPECT_EQ(runtime::StatusIdentity(4), "agent-4");
}

}  // namespace
}  // namespace test
}  // namespace dds
}  // namespace swarm
