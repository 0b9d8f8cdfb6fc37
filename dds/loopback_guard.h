// The loopback guard: in the root network namespace no DDS participant may
// reach another address (DEVELOPERS.md's network rule). A participant's QoS
// is checked before it is created (NonLoopbackReason), and the UDP sockets
// it opened are checked after (NonLoopbackBindings), by dds::Participant.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace swarm {
namespace dds {

// Why `qos` is not loopback-only, or "" if it is: builtin transports
// disabled, every transport SHM or UDPv4 whitelisted to 127.0.0.0/8, every
// configured locator SHM or 127.0.0.0/8, no multicast locator, SIMPLE
// discovery, and ROS_DISCOVERY_SERVER unset (Fast DDS would otherwise turn
// the participant into a client of that server).
std::string NonLoopbackReason(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// Inodes of the UDP sockets this process holds (from /proc/self/fd).
std::set<unsigned long> ProcessSocketInodes();

// "<table> <address>" of every socket in /proc/self/net/<table> ("udp",
// "udp6") whose inode is in `inodes` and whose local address is not loopback.
std::vector<std::string> NonLoopbackBindings(const char* table, bool ipv6, const std::set<unsigned long>& inodes);

}  // namespace dds
}  // namespace swarm
