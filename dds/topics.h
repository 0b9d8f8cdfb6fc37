// Topic names of the swarm, all in one place (PX4 keeps its topics in msg/;
// the types are in idl/swarm_topics.idl, the names here).
//
//   topic                     type                       publisher   subscribers
//   swarm/clock               swarm::msg::Clock          plant       leader
//   swarm/leader              swarm::msg::LeaderBlock    leader      agents
//   swarm/states/<g>          swarm::msg::StateBatch     plant       agent process <g>
//   swarm/state/<id>          swarm::msg::VehicleState   plant       a leader following vehicle <id>
//   swarm/fleet               swarm::msg::FleetState     plant       monitor
//   swarm/errors/<a>/<b>      swarm::msg::ErrorBatch     process <a> process <b> (neighbours of a's vehicles)
//   swarm/commands/<g>        swarm::msg::CommandBatch   process <g> plant
//   swarm/telemetry/<g>       swarm::msg::TelemetryBatch process <g> monitor
//   swarm/status              swarm::msg::Status         everyone    everyone
//   swarm/status/<identity>   swarm::msg::Status         <identity>  everyone (with DDS-Security,
//                                                                    instead of swarm/status)
//
// <g>: an agent process's group of vehicles (runtime::Layout), named by its
// first vehicle id. A process subscribes only to the groups it needs, and
// every sample's vehicle ids are checked against its topic's group.
#ifndef SWARM_DDS_TOPICS_H_
#define SWARM_DDS_TOPICS_H_

#include <cstdint>
#include <string>

namespace swarm {
namespace dds {

// Batching (each at most the IDL's sequence bound, 64). On clock k the leader
// publishes blocks until step k + kLeaderMinLeadSteps is out, so the last
// block ends at most kLeaderBlockSteps - 1 further. An agent's current step
// is never behind the clock (the plant publishes clock k after every command
// of step k - 1), so in lockstep an agent sees leader states at most
// kLeaderLeadSteps beyond its current step and rejects anything further.
inline constexpr uint32_t kLeaderBlockSteps = 16;
inline constexpr uint32_t kLeaderMinLeadSteps = 1 + kLeaderBlockSteps / 2;
inline constexpr uint32_t kLeaderLeadSteps = kLeaderMinLeadSteps + kLeaderBlockSteps - 1;
static_assert(kLeaderBlockSteps <= 64, "swarm::msg::LeaderBlock holds at most 64 states");
inline constexpr uint32_t kTelemetryBatchSteps = 16;
// Group batches (StateBatch, CommandBatch, ErrorBatch, TelemetryBatch): the
// IDL's bound; more goes in several samples.
inline constexpr uint32_t kBatchMax = 256;
static_assert(kTelemetryBatchSteps <= kBatchMax, "swarm::msg::TelemetryBatch holds at most 256 records");
// swarm/fleet: as many whole steps as fit the IDL's 256 states, at most 16
// (5 vehicles: 16 steps a sample, 50 vehicles: 5, 129 or more: 1).
inline constexpr uint32_t kFleetStatesMax = 256;
inline constexpr uint32_t FleetBatchSteps(uint32_t vehicles) {
  const uint32_t fit = vehicles == 0 ? 1 : kFleetStatesMax / vehicles;
  return fit < 1 ? 1 : (fit > kTelemetryBatchSteps ? kTelemetryBatchSteps : fit);
}

inline constexpr const char* kClockTopic = "swarm/clock";
inline constexpr const char* kLeaderTopic = "swarm/leader";
inline constexpr const char* kStatusTopic = "swarm/status";
inline constexpr const char* kFleetTopic = "swarm/fleet";

inline constexpr const char* kStateTopicPrefix = "swarm/state/";
inline constexpr const char* kErrorTopicPrefix = "swarm/error/";
inline constexpr const char* kCommandTopicPrefix = "swarm/command/";
inline constexpr const char* kTelemetryTopicPrefix = "swarm/telemetry/";

inline std::string ClockTopic() { return kClockTopic; }
inline std::string LeaderTopic() { return kLeaderTopic; }
inline std::string StatusTopic() { return kStatusTopic; }
// With DDS-Security each process's status has a topic of its own, which only
// its identity ("plant", "agent-3") may write (runtime::RunGrants): on one
// shared topic any authenticated process could forge another's status.
inline std::string StatusTopic(const std::string& identity) { return std::string(kStatusTopic) + "/" + identity; }
inline std::string FleetTopic() { return kFleetTopic; }
// A vehicle's own state topic: what a following leader reads (--follow).
inline std::string StateTopic(uint32_t id) { return kStateTopicPrefix + std::to_string(id); }
// Per group (runtime::Layout; `group` is its name, its first vehicle id).
inline std::string StatesTopic(uint32_t group) { return "swarm/states/" + std::to_string(group); }
inline std::string CommandsTopic(uint32_t group) { return "swarm/commands/" + std::to_string(group); }
inline std::string ErrorsTopic(uint32_t from_group, uint32_t to_group) {
  return "swarm/errors/" + std::to_string(from_group) + "/" + std::to_string(to_group);
}
inline std::string TelemetryTopic(uint32_t group) { return kTelemetryTopicPrefix + std::to_string(group); }

}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_TOPICS_H_
