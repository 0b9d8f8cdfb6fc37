#include "dds/participant.h"

#include <arpa/inet.h>

#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <fstream>
#include <set>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "dds/loopback_guard.h"
#include "dds/security.h"

#ifndef SWARM_DDS_DEFAULT_PROFILES_FILE
#error "SWARM_DDS_DEFAULT_PROFILES_FILE must be defined by dds/CMakeLists.txt"
#endif

namespace swarm {
namespace dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::types::ReturnCode_t;

std::string GetEnv(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::string(value) : std::string();
}

// $SWARM_DDS_TRACE: one stderr line per remote participant discovered, lost
// or (with DDS-Security) authenticated or refused, with the local
// participant's name and the wall-clock time.
class TraceListener : public fdds::DomainParticipantListener {
 public:
  explicit TraceListener(std::string name) : name_(std::move(name)) {}

  void on_participant_discovery(fdds::DomainParticipant*, frtps::ParticipantDiscoveryInfo&& info) override {
    const char* what = "?";
    switch (info.status) {
      case frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: what = "discovered"; break;
      case frtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: what = "changed"; break;
      case frtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT: what = "removed"; break;
      case frtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: what = "dropped (lease expired)"; break;
    }
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    Print(std::string(what) + " participant '" + info.info.m_participantName.to_string() + "' " + guid.str());
  }

  void on_subscriber_discovery(fdds::DomainParticipant*, frtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != frtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::ostringstream guid;
    guid << info.info.guid();
    Print("discovered reader " + guid.str() + " of '" + info.info.topicName().to_string() + "'");
  }

  void on_publisher_discovery(fdds::DomainParticipant*, frtps::WriterDiscoveryInfo&& info) override {
    if (info.status != frtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::ostringstream guid;
    guid << info.info.guid();
    Print("discovered writer " + guid.str() + " of '" + info.info.topicName().to_string() + "'");
  }

#if HAVE_SECURITY
  void onParticipantAuthentication(fdds::DomainParticipant*, frtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid.guidPrefix;
    Print(std::string(info.status == frtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT ? "authenticated"
                                                                                                 : "REFUSED") +
          " participant " + guid.str());
  }
#endif

 private:
  void Print(const std::string& line) const {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const double t = std::chrono::duration<double>(now).count();
    std::ostringstream out;
    out << std::fixed << std::setprecision(3) << t << " dds-trace [" << name_ << "] " << line << "\n";
    std::cerr << out.str() << std::flush;
  }
  std::string name_;
};

// Parses "<ipv4>[:<port>]" into a UDPv4 locator.
frtps::Locator_t ParseServerAddress(const std::string& text) {
  std::string ip = text;
  unsigned long port = kDefaultDiscoveryServerPort;
  const std::size_t colon = text.rfind(':');
  if (colon != std::string::npos) {
    ip = text.substr(0, colon);
    const std::string port_text = text.substr(colon + 1);
    char* end = nullptr;
    port = std::strtoul(port_text.c_str(), &end, 10);
    if (port_text.empty() || *end != '\0' || port == 0 || port > 65535) {
      throw std::invalid_argument("Discovery server port must be 1..65535: '" + text + "'");
    }
  }
  in_addr addr{};
  if (inet_pton(AF_INET, ip.c_str(), &addr) != 1) {
    throw std::invalid_argument("Discovery server must be '<ipv4>[:<port>]': '" + text + "'");
  }
  frtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  frtps::IPLocator::setIPv4(locator, ip);
  frtps::IPLocator::setPhysicalPort(locator, static_cast<uint16_t>(port));
  return locator;
}

void SetDiscoveryServer(fdds::DomainParticipantQos& qos, const std::string& address) {
  if (address.empty()) {
    throw std::invalid_argument(std::string("Profile ") + kDiscoveryServerProfile +
                                " needs the discovery server address: set Config::discovery_server"
                                " or " + kEnvDiscoveryServer + "=<ipv4>[:<port>]");
  }
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  if (!server.ReadguidPrefix(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX)) {
    throw std::runtime_error("Cannot parse the default discovery server GUID prefix");
  }
  server.metatrafficUnicastLocatorList.push_back(ParseServerAddress(address));
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
}

// Whitelists `ip` on every UDPv4 transport. The descriptors are COPIED first:
// the ones in the QoS are shared with Fast DDS's XML profile manager, so
// editing them in place would change the profile for every later participant.
void SetInterface(fdds::DomainParticipantQos& qos, const std::string& ip) {
  in_addr addr{};
  if (ip.empty() || inet_pton(AF_INET, ip.c_str(), &addr) != 1) {
    throw std::invalid_argument(std::string("Profiles ") + kMulticastProfile + " and " + kUnicastProfile +
                                " need the IPv4 address of one interface: set Config::interface_ip"
                                " or " + kEnvInterface + " (got '" + ip + "')");
  }
  for (auto& transport : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(transport)) {
      auto copy = std::make_shared<UDPv4TransportDescriptor>(*udp);
      copy->interfaceWhiteList = {ip};
      transport = copy;
    }
  }
}

frtps::Locator_t Udpv4Locator(const std::string& ip) {
  frtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  frtps::IPLocator::setIPv4(locator, ip);
  return locator;  // port 0: Fast DDS fills in the domain's well-known ports
}

// swarm_unicast: metatraffic announced on the one interface, and the peer
// hosts as initial peers (no multicast locator: a non-empty unicast list keeps
// Fast DDS from adding its 239.255.0.1 default).
void SetUnicastDiscovery(fdds::DomainParticipantQos& qos, const std::string& ip, const std::string& peers) {
  SetInterface(qos, ip);
  std::vector<std::string> hosts;
  std::string item;
  for (const char c : peers + ",") {
    if (c == ',' || c == ' ') {
      if (!item.empty()) hosts.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  if (hosts.empty()) {
    throw std::invalid_argument(std::string("Profile ") + kUnicastProfile +
                                " needs the peer hosts: set Config::peers or " + kEnvPeers +
                                "=<ipv4>,<ipv4>...");
  }
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(Udpv4Locator(ip));
  for (const std::string& host : hosts) {
    in_addr addr{};
    if (inet_pton(AF_INET, host.c_str(), &addr) != 1) {
      throw std::invalid_argument(std::string("Profile ") + kUnicastProfile + ": " + kEnvPeers +
                                  " must list IPv4 addresses, got '" + host + "' in '" + peers + "'");
    }
    builtin.initialPeersList.push_back(Udpv4Locator(host));
  }
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("DDS: " + what);
}

}  // namespace

Participant::Participant(const Config& config) : domain_id_(config.domain_id) {
  // Resolve the configuration: Config field, else env var, else default.
  const std::string env_profile = GetEnv(kEnvProfile);
  const bool profile_explicit = !config.profile.empty() || !env_profile.empty();
  profile_ = !config.profile.empty() ? config.profile
             : !env_profile.empty()  ? env_profile
                                     : std::string(kLoopbackProfile);
  profiles_file_ = !config.profiles_file.empty() ? config.profiles_file
                                                 : GetEnv(kEnvProfilesFile);
  if (profiles_file_.empty()) profiles_file_ = SWARM_DDS_DEFAULT_PROFILES_FILE;
  if (!std::ifstream(profiles_file_).good()) {
    throw std::invalid_argument("DDS profiles file cannot be read: '" + profiles_file_ + "'");
  }
  if (domain_id_ > 232) {
    // RTPS port = 7400 + 250 * domain + ...: above 232 it exceeds 65535.
    throw std::invalid_argument("DDS domain id must be 0..232: " + std::to_string(domain_id_));
  }

  // 1. XML first: nothing QoS-related may be read before this.
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  Check(factory != nullptr, "no DomainParticipantFactory");
  Check(factory->load_profiles() == ReturnCode_t::RETCODE_OK, "load_profiles() failed");
  if (factory->load_XML_profiles_file(profiles_file_) != ReturnCode_t::RETCODE_OK) {
    throw std::invalid_argument("DDS profiles file does not parse: '" + profiles_file_ + "'");
  }

  // 2. QoS of the named profile.
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::invalid_argument("No DDS participant profile '" + profile_ + "' in '" +
                                profiles_file_ + "'");
  }

  // 3. Overrides in code, after the load.
  qos.name(config.name);
  if (profile_ == kDiscoveryServerProfile) {
    SetDiscoveryServer(qos, !config.discovery_server.empty() ? config.discovery_server
                                                             : GetEnv(kEnvDiscoveryServer));
  } else if (profile_ == kMulticastProfile) {
    SetInterface(qos, !config.interface_ip.empty() ? config.interface_ip : GetEnv(kEnvInterface));
  } else if (profile_ == kUnicastProfile) {
    SetUnicastDiscovery(qos, !config.interface_ip.empty() ? config.interface_ip : GetEnv(kEnvInterface),
                        !config.peers.empty() ? config.peers : GetEnv(kEnvPeers));
  }
  if (const std::string id = GetEnv(kEnvParticipantId); !id.empty()) {
    char* end = nullptr;
    const long v = std::strtol(id.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > 119) {
      throw std::invalid_argument(std::string("$") + kEnvParticipantId + ": expected a participant id 0..119, got '" +
                                  id + "'");
    }
    qos.wire_protocol().participant_id = static_cast<int32_t>(v);
  }
  const std::string security_dir = !config.security_dir.empty() ? config.security_dir : GetEnv(kEnvSecurity);
  if (!security_dir.empty()) {
    if (config.security_identity.empty()) {
      throw std::invalid_argument("DDS security folder '" + security_dir +
                                  "' given without this participant's identity");
    }
    security::AddSecurityProperties(qos, security_dir, config.security_identity);
    security_identity_ = config.security_identity;
  }

  // 4. Guard.
  const std::string reason = NonLoopbackReason(qos);
  loopback_only_ = reason.empty();
  const bool multi_host_profile =
      profile_ == kDiscoveryServerProfile || profile_ == kMulticastProfile || profile_ == kUnicastProfile;
  if (!loopback_only_ && !(multi_host_profile && profile_explicit)) {
    throw std::runtime_error("DDS profile '" + profile_ + "' is not loopback-only (" + reason +
                             "); refusing to create the participant. Only " +
                             kDiscoveryServerProfile + ", " + kMulticastProfile + " or " + kUnicastProfile +
                             ", chosen explicitly (Config::profile or " + kEnvProfile +
                             "), may use other interfaces.");
  }

  // 5. Create. Sockets before/after tell what this participant opened.
  const std::set<unsigned long> sockets_before = ProcessSocketInodes();
  if (!GetEnv(kEnvTrace).empty()) {
    trace_ = std::make_unique<TraceListener>(config.name);
    fdds::Log::SetVerbosity(fdds::Log::Warning);
  }
  participant_ = factory->create_participant(domain_id_, qos, trace_.get(),
                                             trace_ ? fdds::StatusMask::none() : fdds::StatusMask::all());
  Check(participant_ != nullptr,
        "create_participant(domain " + std::to_string(domain_id_) + ", profile " + profile_ + ") failed" +
            (security_identity_.empty()
                 ? std::string()
                 : " (DDS-Security identity '" + security_identity_ + "' of '" + security_dir +
                       "': a certificate, governance or permissions file that does not verify against"
                       " the folder's CA, has expired, or does not grant this domain)"));
  alive_ = std::make_shared<int>(0);

  // 6. Verify the loopback promise on the real sockets.
  if (loopback_only_) {
    std::set<unsigned long> opened;
    for (unsigned long inode : ProcessSocketInodes()) {
      if (sockets_before.count(inode) == 0) opened.insert(inode);
    }
    std::vector<std::string> bad = NonLoopbackBindings("udp", false, opened);
    const std::vector<std::string> bad6 = NonLoopbackBindings("udp6", true, opened);
    bad.insert(bad.end(), bad6.begin(), bad6.end());
    if (!bad.empty()) {
      Destroy();
      std::string list;
      for (const auto& b : bad) list += " " + b;
      throw std::runtime_error("DDS profile '" + profile_ +
                               "' opened sockets on non-loopback addresses:" + list);
    }
  }

  // 7. One publisher and one subscriber per participant, both in the
  //    configured partition (a run's own: its samples never reach another
  //    run's readers, even on the same domain).
  try {
    fdds::PublisherQos pub_qos = participant_->get_default_publisher_qos();
    fdds::SubscriberQos sub_qos = participant_->get_default_subscriber_qos();
    if (!config.partition.empty()) {
      pub_qos.partition().clear();
      pub_qos.partition().push_back(config.partition.c_str());
      sub_qos.partition().clear();
      sub_qos.partition().push_back(config.partition.c_str());
    }
    partition_ = config.partition;
    publisher_ = participant_->create_publisher(pub_qos);
    Check(publisher_ != nullptr, "create_publisher failed");
    subscriber_ = participant_->create_subscriber(sub_qos);
    Check(subscriber_ != nullptr, "create_subscriber failed");
  } catch (...) {
    Destroy();
    throw;
  }
}

Participant::~Participant() { Destroy(); }

void Participant::Destroy() {
  alive_.reset();  // Writers and Readers stop touching their entities.
  if (participant_ == nullptr) return;
  // Failures cannot be reported from a destructor; the entities go anyway
  // when the process ends.
  (void)participant_->delete_contained_entities();
  (void)fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

fdds::Topic* Participant::GetTopicImpl(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  Check(participant_ != nullptr, "participant already destroyed");
  const std::string type_name = type.get_type_name();
  const auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw std::invalid_argument("Topic '" + name + "' has type " + it->second->get_type_name() +
                                  ", not " + type_name);
    }
    return it->second;
  }
  if (participant_->find_type(type_name).empty()) {
    Check(type.register_type(participant_) == ReturnCode_t::RETCODE_OK,
          "register_type(" + type_name + ") failed");
  }
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  Check(topic != nullptr, "create_topic(" + name + ", " + type_name + ") failed" +
                              (security_identity_.empty()
                                   ? std::string()
                                   : " (denied by the permissions of identity '" + security_identity_ + "'?)"));
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace dds
}  // namespace swarm
