#include "dds/loopback_guard.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace swarm {
namespace dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastdds::rtps::UDPv6TransportDescriptor;

std::string GetEnv(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? "" : v;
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

}  // namespace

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

}  // namespace dds
}  // namespace swarm
