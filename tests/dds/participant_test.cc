// Participant: profile loading, the loopback guard, eth0 silence.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>
#include <stdexcept>
#include <string>
#include <thread>

#include <atomic>

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/utils/IPLocator.h>

#include "dds/loopback_guard.h"
#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/writer.h"
#include "swarm_topicsPubSubTypes.h"
#include "tests/dds/dds_test_util.h"

namespace swarm {
namespace dds {
namespace test {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using std::chrono::milliseconds;
using ClockWriter = Writer<msg::Clock, msg::ClockPubSubType>;
using ClockReader = Reader<msg::Clock, msg::ClockPubSubType>;

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) {
      old_ = old;
      had_ = true;
    }
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_.c_str(), old_.c_str(), 1);
    } else {
      unsetenv(name_.c_str());
    }
  }

 private:
  std::string name_;
  std::string old_;
  bool had_ = false;
};

// Writes an XML profiles file with one participant profile `name` whose
// <rtps> body is `rtps`; returns its path.
std::string WriteProfilesFile(const std::string& name, const std::string& rtps) {
  const std::string path =
      "/tmp/swarm_dds_test_" + std::to_string(getpid()) + "_" + name + ".xml";
  std::ofstream out(path);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
         "<transport_descriptors><transport_descriptor>\n"
         "  <transport_id>" << name << "_udp</transport_id><type>UDPv4</type>\n"
         "  <interfaceWhiteList><address>198.51.100.7</address></interfaceWhiteList>\n"
         "</transport_descriptor></transport_descriptors>\n"
         "<participant profile_name=\"" << name << "\"><rtps>" << rtps << "</rtps></participant>\n"
         "</profiles></dds>\n";
  return path;
}

bool AllLoopback(const eprosima::fastrtps::rtps::LocatorList_t& locators) {
  for (const auto& locator : locators) {
    const bool shm = locator.kind == LOCATOR_KIND_SHM;
    const bool udp_lo = locator.kind == LOCATOR_KIND_UDPv4 &&
                        eprosima::fastrtps::rtps::IPLocator::getIPv4(locator)[0] == 127;
    if (!shm && !udp_lo) return false;
  }
  return true;
}

// GIVEN the default loopback profile
// WHEN a participant with a writer and a reader is created
// THEN its QoS is loopback-only and every locator its endpoints use is SHM
//      or 127.0.0.0/8.
TEST(ParticipantTest, LoopbackProfileUsesOnlyLoopbackLocators) {
  Participant participant(LoopbackConfig("loopback_locators"));
  EXPECT_EQ(participant.profile(), kLoopbackProfile);
  EXPECT_TRUE(participant.loopback_only());
  EXPECT_EQ(NonLoopbackReason(participant.get()->get_qos()), "");
  EXPECT_FALSE(participant.get()->get_qos().transport().use_builtin_transports);

  ClockWriter writer(participant, PrivateTopic("clock"));
  ClockReader reader(participant, PrivateTopic("clock"), [](const msg::Clock&) {});
  eprosima::fastrtps::rtps::LocatorList_t sending;
  ASSERT_EQ(writer.get()->get_sending_locators(sending), ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(AllLoopback(sending)) << sending;
  eprosima::fastrtps::rtps::LocatorList_t listening;
  ASSERT_EQ(reader.get()->get_listening_locators(listening), ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(listening.empty());
  EXPECT_TRUE(AllLoopback(listening)) << listening;
}

// Intra-process delivery is off (swarm_profiles.xml): a sample written in one
// process reaches a reader of that process through the transport, on a
// receive thread, never by running the reader's listener inside write().
// swarm_agent with several controllers relies on it (no lock-order cycles).
TEST(ParticipantTest, SameProcessSamplesArriveOnAReceiveThreadNotInsideWrite) {
  Participant participant(LoopbackConfig("intraprocess"));
  std::mutex mu;
  std::condition_variable cv;
  std::thread::id callback_thread;
  bool got = false;
  ClockReader reader(participant, PrivateTopic("clock"), [&](const msg::Clock&) {
    std::lock_guard<std::mutex> lock(mu);
    callback_thread = std::this_thread::get_id();
    got = true;
    cv.notify_all();
  });
  ClockWriter writer(participant, PrivateTopic("clock"));
  ASSERT_TRUE(writer.WaitForMatched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(reader.WaitForMatched(1, std::chrono::seconds(10)));
  msg::Clock clock;
  clock.step(1);
  ASSERT_TRUE(writer.write(clock));
  std::unique_lock<std::mutex> lock(mu);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return got; }));
  EXPECT_NE(callback_thread, std::this_thread::get_id());
}

// GIVEN a profile that keeps Fast DDS's builtin transports (UDPv4 on every
// interface plus multicast discovery)
// WHEN a Participant is asked for it
// THEN the guard throws before anything is created.
TEST(ParticipantTest, GuardRefusesBuiltinTransports) {
  ParticipantConfig config = LoopbackConfig("builtin");
  config.profile = "test_builtin_transports";
  config.profiles_file = WriteProfilesFile(config.profile, "<name>builtin</name>");
  try {
    Participant participant(config);
    FAIL() << "the guard let a builtin-transports profile through";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("builtin transports"), std::string::npos) << e.what();
  }
  std::remove(config.profiles_file.c_str());
}

// A UDPv4 transport whitelisting a non-loopback address is refused too,
// unless the profile is one of the two multi-host ones.
TEST(ParticipantTest, GuardRefusesNonLoopbackWhitelist) {
  ParticipantConfig config = LoopbackConfig("whitelist");
  config.profile = "test_eth0_whitelist";
  config.profiles_file = WriteProfilesFile(
      config.profile,
      "<useBuiltinTransports>false</useBuiltinTransports>"
      "<userTransports><transport_id>test_eth0_whitelist_udp</transport_id></userTransports>");
  EXPECT_THROW(Participant participant(config), std::runtime_error);
  std::remove(config.profiles_file.c_str());
}

// Fast DDS turns a SIMPLE participant into a discovery-server client when
// ROS_DISCOVERY_SERVER is set; the loopback profile must then refuse.
TEST(ParticipantTest, GuardRefusesRosDiscoveryServerEnv) {
  ScopedEnv env("ROS_DISCOVERY_SERVER", "192.0.2.1:11811");
  EXPECT_THROW(Participant participant(LoopbackConfig("ros_ds")), std::runtime_error);
}

// The multi-host profiles are not loopback-only (so they need the explicit
// choice) and refuse to start without their address; no participant is
// created here, so nothing reaches eth0.
TEST(ParticipantTest, MultiHostProfilesNeedTheirAddress) {
  ScopedEnv no_interface(kEnvInterface, nullptr);
  ScopedEnv no_server(kEnvDiscoveryServer, nullptr);
  ParticipantConfig config = LoopbackConfig("multicast");
  config.profile = kMulticastProfile;
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  config.interface_ip = "not-an-ip";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);

  config = LoopbackConfig("discovery_server");
  config.profile = kDiscoveryServerProfile;
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  config.discovery_server = "127.0.0.1:70000";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);

  fdds::DomainParticipantQos qos;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->get_participant_qos_from_profile(kMulticastProfile, qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_NE(NonLoopbackReason(qos), "");
  ASSERT_EQ(factory->get_participant_qos_from_profile(kDiscoveryServerProfile, qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_NE(NonLoopbackReason(qos), "");
  ASSERT_EQ(factory->get_participant_qos_from_profile(kLoopbackProfile, qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(NonLoopbackReason(qos), "");
}

// swarm_unicast needs its interface and its peer hosts, and refuses a peer
// that is not an IPv4 address. Nothing is created.
TEST(ParticipantTest, UnicastProfileNeedsItsPeers) {
  ScopedEnv no_interface(kEnvInterface, nullptr);
  ScopedEnv no_peers(kEnvPeers, nullptr);
  ParticipantConfig config = LoopbackConfig("unicast_bad");
  config.profile = kUnicastProfile;
  config.peers = "127.0.0.1";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);  // no interface
  config.interface_ip = "127.0.0.1";
  config.peers = "";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);  // no peers
  config.peers = " , ";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  config.peers = "127.0.0.1,host-2";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  fdds::DomainParticipantQos qos;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->get_participant_qos_from_profile(kUnicastProfile, qos), ReturnCode_t::RETCODE_OK);
  EXPECT_NE(NonLoopbackReason(qos), "");  // no whitelist in the XML: only the code's makes it safe
}

// GIVEN two participants of swarm_unicast on the loopback interface, each
//       given the peer list "127.0.0.1" (as hosts are given each other's
//       addresses)
// THEN they discover each other without any multicast locator, announce
//      their metatraffic on that interface only, and a sample goes across.
TEST(ParticipantTest, UnicastProfileDiscoversItsPeersWithoutMulticast) {
  ParticipantConfig config = LoopbackConfig("unicast_a");
  config.profile = kUnicastProfile;
  config.interface_ip = "127.0.0.1";
  config.peers = "127.0.0.1";
  Participant a(config);
  config.name = "unicast_b";
  config.peers = " 127.0.0.1 ,";
  Participant b(config);
  EXPECT_TRUE(a.loopback_only());
  const auto& builtin = a.get()->get_qos().wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  ASSERT_EQ(builtin.initialPeersList.size(), 1u);
  EXPECT_TRUE(AllLoopback(builtin.metatrafficUnicastLocatorList));
  std::atomic<uint64_t> last{0};
  ClockWriter writer(a, PrivateTopic("clock"));
  ClockReader reader(b, PrivateTopic("clock"), [&](const msg::Clock& c) { last = c.step(); });
  ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
  ASSERT_TRUE(WaitUntil([&] { return reader.matched() >= 1; }, milliseconds(10000)));
  msg::Clock clock;
  clock.step(7);
  ASSERT_TRUE(writer.write(clock));
  EXPECT_TRUE(WaitUntil([&] { return last.load() == 7; }, milliseconds(5000)));
}

TEST(ParticipantTest, BadConfigurationThrowsInvalidArgument) {
  ParticipantConfig config = LoopbackConfig("bad");
  config.profile = "no_such_profile";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  config = LoopbackConfig("bad");
  config.profiles_file = "/nonexistent/swarm_profiles.xml";
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
  config = LoopbackConfig("bad");
  config.domain_id = 233;
  EXPECT_THROW(Participant participant(config), std::invalid_argument);
}

TEST(ParticipantTest, ProfileFromEnvironment) {
  ScopedEnv env(kEnvProfile, kLoopbackProfile);
  ParticipantConfig config = LoopbackConfig("env");
  config.profile.clear();
  Participant participant(config);
  EXPECT_EQ(participant.profile(), kLoopbackProfile);
  EXPECT_TRUE(participant.loopback_only());
}

// The local addresses of this process's own UDP sockets, as /proc/net/udp
// and /proc/net/udp6 print them (hex, e.g. "0100007F" is 127.0.0.1), found
// through the socket inodes of /proc/self/fd.
std::vector<std::string> OwnUdpAddresses(bool v6) {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> out;
  std::ifstream in(v6 ? "/proc/net/udp6" : "/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (inodes.count(inode)) out.push_back(local.substr(0, local.find(':')));
  }
  return out;
}

// GIVEN two loopback participants that discover each other and exchange
// samples THEN every UDP socket of this process is bound to 127.0.0.1, and
// none is IPv6: a packet from 127.0.0.1 cannot leave by another interface.
// (This process's own sockets, not the host's eth0 counter: other traffic
// on the machine cannot fail it. The integration tests count DDS packets out
// of eth0 with nftables, tests/integration/eth0_watch.sh.)
TEST(ParticipantTest, LoopbackProfileSendsNothingOnEth0) {
  {
    Participant a(LoopbackConfig("eth0_a"));
    Participant b(LoopbackConfig("eth0_b"));
    ClockWriter writer(a, PrivateTopic("clock"));
    std::atomic<int> received{0};
    std::atomic<uint64_t> last{0};
    ClockReader reader(b, PrivateTopic("clock"), [&](const msg::Clock& c) {
      ++received;
      last = c.step();
    });
    ASSERT_TRUE(writer.WaitForMatched(1, milliseconds(10000)));
    // Both sides matched: a reader that has not yet discovered the writer drops its samples.
    ASSERT_TRUE(WaitUntil([&] { return reader.matched() >= 1; }, milliseconds(10000)));
    msg::Clock clock;
    for (uint64_t step = 0; step < 100; ++step) {
      clock.step(step);
      ASSERT_TRUE(writer.write(clock));
    }
    EXPECT_TRUE(writer.WaitForAcknowledgments(milliseconds(5000)));
    // The samples did travel (over loopback or shared memory), so an
    // unmoved eth0 counter means something. (KEEP_LAST: the newest always
    // arrives; a slow listener may see fewer than all 100.)
    EXPECT_TRUE(WaitUntil([&] { return last.load() == 99; }, milliseconds(5000))) << received.load();
    EXPECT_GE(received.load(), 32);
    const std::vector<std::string> v4 = OwnUdpAddresses(false), v6 = OwnUdpAddresses(true);
    ASSERT_GE(v4.size(), 2u) << "the participants' UDP sockets were not found";
    for (const std::string& a : v4) EXPECT_EQ(a, "0100007F") << "a UDP socket bound elsewhere than 127.0.0.1";
    EXPECT_TRUE(v6.empty()) << v6.size() << " IPv6 UDP sockets";
  }
}

}  // namespace
}  // namespace test
}  // namespace dds
}  // namespace swarm
