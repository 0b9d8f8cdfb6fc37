#include "dds/participant.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#ifndef SWARM_DDS_DEFAULT_PROFILES_FILE
#error "SWARM_DDS_DEFAULT_PROFILES_FILE must be defined by dds/CMakeLists.txt"
#endif

namespace swarm {
namespace dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastdds::rtps::UDPv6TransportDescriptor;
using eprosima::fastrtps::types::ReturnCode_t;

std::string GetEnv(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::string(value) : std::string();
}

bool IsLoopbackIpv4String(const std::string& ip) {
  in_addr addr{};
  if (inet_pton(AF_INET, ip.c_str(), &addr) != 1) return false;
  return reinterpret_cast<const unsigned char*>(&addr.s_addr)[0] == 127;
}

bool IsLoopbackIpv6String(const std::string& ip) {
  in6_addr addr{};
  return inet_pton(AF_INET6, ip.c_str(), &addr) == 1 && IN6_IS_ADDR_LOOPBACK(&addr);
}

bool IsLoopbackLocator(const frtps::Locator_t& locator) {
  switch (locator.kind) {
    case LOCATOR_KIND_SHM:
      return true;
    case LOCATOR_KIND_UDPv4:
    case LOCATOR_KIND_TCPv4:
      return frtps::IPLocator::getIPv4(locator)[0] == 127;
    case LOCATOR_KIND_UDPv6:
    case LOCATOR_KIND_TCPv6: {
      static const unsigned char kLoopback6[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
      return std::memcmp(locator.address, kLoopback6, sizeof(kLoopback6)) == 0;
    }
    default:
      return false;
  }
}

std::string ToString(const frtps::Locator_t& locator) {
  std::ostringstream out;
  out << locator;
  return out.str();
}

// First non-loopback locator of `list`, as a reason, or "".
template <class List>
std::string CheckLocators(const List& list, const char* what) {
  for (const auto& locator : list) {
    if (!IsLoopbackLocator(locator)) return std::string(what) + " has " + ToString(locator);
  }
  return "";
}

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
    throw std::invalid_argument(std::string("Profile ") + kMulticastProfile +
                                " needs the IPv4 address of one interface: set Config::interface_ip"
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

// Inodes of the UDP sockets this process holds (from /proc/self/fd).
std::set<unsigned long> ProcessSocketInodes() {
  std::set<unsigned long> inodes;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return inodes;
  while (dirent* entry = readdir(dir)) {
    const std::string path = std::string("/proc/self/fd/") + entry->d_name;
    char target[128] = {};
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    unsigned long inode = 0;
    if (n > 0 && std::sscanf(target, "socket:[%lu]", &inode) == 1) inodes.insert(inode);
  }
  closedir(dir);
  return inodes;
}

// "<address>" of every socket in /proc/self/net/<table> whose inode is in
// `inodes` and whose local address is not loopback.
std::vector<std::string> NonLoopbackBindings(const char* table, bool ipv6,
                                             const std::set<unsigned long>& inodes) {
  std::vector<std::string> found;
  std::ifstream in(std::string("/proc/self/net/") + table);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout;
    unsigned long inode = 0;
    if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
          timeout >> inode)) {
      continue;
    }
    if (inodes.count(inode) == 0) continue;
    const std::string address = local.substr(0, local.find(':'));
    // The kernel prints each 32-bit word of the address in host order.
    unsigned char bytes[16] = {};
    const std::size_t words = ipv6 ? 4 : 1;
    if (address.size() != 8 * words) continue;
    for (std::size_t w = 0; w < words; ++w) {
      const uint32_t word = static_cast<uint32_t>(std::stoul(address.substr(8 * w, 8), nullptr, 16));
      std::memcpy(bytes + 4 * w, &word, 4);
    }
    bool loopback = false;
    char text[INET6_ADDRSTRLEN] = {};
    if (ipv6) {
      in6_addr a6{};
      std::memcpy(&a6, bytes, 16);
      loopback = IN6_IS_ADDR_LOOPBACK(&a6) ||
                 (IN6_IS_ADDR_V4MAPPED(&a6) && a6.s6_addr[12] == 127);
      inet_ntop(AF_INET6, &a6, text, sizeof(text));
    } else {
      loopback = bytes[0] == 127;
      inet_ntop(AF_INET, bytes, text, sizeof(text));
    }
    if (!loopback) found.push_back(std::string(table) + " " + text);
  }
  return found;
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("DDS: " + what);
}

}  // namespace

std::string NonLoopbackReason(const fdds::DomainParticipantQos& qos) {
  const auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    return "builtin transports are enabled (they use every interface)";
  }
  if (transport.user_transports.empty()) return "no user transport";
  for (const auto& descriptor : transport.user_transports) {
    if (std::dynamic_pointer_cast<SharedMemTransportDescriptor>(descriptor)) continue;
    if (auto udp4 = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(descriptor)) {
      if (udp4->interfaceWhiteList.empty()) return "a UDPv4 transport has no interfaceWhiteList";
      for (const auto& ip : udp4->interfaceWhiteList) {
        if (!IsLoopbackIpv4String(ip)) return "a UDPv4 transport whitelists " + ip;
      }
      continue;
    }
    if (auto udp6 = std::dynamic_pointer_cast<UDPv6TransportDescriptor>(descriptor)) {
      if (udp6->interfaceWhiteList.empty()) return "a UDPv6 transport has no interfaceWhiteList";
      for (const auto& ip : udp6->interfaceWhiteList) {
        if (!IsLoopbackIpv6String(ip)) return "a UDPv6 transport whitelists " + ip;
      }
      continue;
    }
    return "a transport that is neither SHM nor whitelisted UDP";
  }

  const auto& wire = qos.wire_protocol();
  const auto& builtin = wire.builtin;
  if (builtin.discovery_config.discoveryProtocol != frtps::DiscoveryProtocol_t::SIMPLE) {
    return "discovery protocol is not SIMPLE";
  }
  if (!GetEnv(eprosima::fastdds::rtps::DEFAULT_ROS2_MASTER_URI).empty()) {
    return std::string(eprosima::fastdds::rtps::DEFAULT_ROS2_MASTER_URI) +
           " is set (Fast DDS would make the participant a discovery client)";
  }
  if (!builtin.metatrafficMulticastLocatorList.empty()) return "metatraffic multicast locators";
  if (!wire.default_multicast_locator_list.empty()) return "default multicast locators";
  // An empty metatraffic unicast list or initial peers list makes Fast DDS add
  // its defaults, which include the 239.255.0.1 multicast group.
  if (builtin.metatrafficUnicastLocatorList.empty()) {
    return "no metatraffic unicast locator (Fast DDS would add multicast defaults)";
  }
  if (builtin.initialPeersList.empty()) {
    return "no initial peers (Fast DDS would use the multicast group)";
  }
  for (const std::string& reason :
       {CheckLocators(builtin.metatrafficUnicastLocatorList, "metatraffic unicast list"),
        CheckLocators(builtin.initialPeersList, "initial peers list"),
        CheckLocators(wire.default_unicast_locator_list, "default unicast list")}) {
    if (!reason.empty()) return reason;
  }
  for (const auto& server : builtin.discovery_config.m_DiscoveryServers) {
    const std::string reason = CheckLocators(server.metatrafficUnicastLocatorList, "discovery server");
    if (!reason.empty()) return reason;
  }
  return "";
}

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
  }

  // 4. Guard.
  const std::string reason = NonLoopbackReason(qos);
  loopback_only_ = reason.empty();
  const bool multi_host_profile = profile_ == kDiscoveryServerProfile || profile_ == kMulticastProfile;
  if (!loopback_only_ && !(multi_host_profile && profile_explicit)) {
    throw std::runtime_error("DDS profile '" + profile_ + "' is not loopback-only (" + reason +
                             "); refusing to create the participant. Only " +
                             kDiscoveryServerProfile + " or " + kMulticastProfile +
                             ", chosen explicitly (Config::profile or " + kEnvProfile +
                             "), may use other interfaces.");
  }

  // 5. Create. Sockets before/after tell what this participant opened.
  const std::set<unsigned long> sockets_before = ProcessSocketInodes();
  participant_ = factory->create_participant(domain_id_, qos);
  Check(participant_ != nullptr, "create_participant(domain " + std::to_string(domain_id_) +
                                     ", profile " + profile_ + ") failed");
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
  Check(topic != nullptr, "create_topic(" + name + ", " + type_name + ") failed");
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace dds
}  // namespace swarm
