// Topic names of the swarm, all in one place (PX4 keeps its topics in msg/;
// the types are in idl/swarm_topics.idl, the names here).
//
//   topic                     type                       publisher   subscribers
//   swarm/clock               swarm::msg::Clock          plant       leader
//   swarm/leader              swarm::msg::LeaderBlock    leader      agents
//   swarm/state/<id>          swarm::msg::VehicleState   plant       agent <id> (a following leader)
//   swarm/fleet               swarm::msg::FleetState     plant       monitor
//   swarm/error/<id>          swarm::msg::TrackingError  agent <id>  neighbours
//   swarm/command/<id>        swarm::msg::Command        agent <id>  plant
//   swarm/telemetry/<id>      swarm::msg::TelemetryBatch agent <id>  monitor
//   swarm/status              swarm::msg::Status         everyone    everyone
//
// Per-vehicle topics carry the vehicle id in the name (so that a process
// subscribes only to the vehicles it needs) and also as the @key field `id`.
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
static_assert(kTelemetryBatchSteps <= 64, "swarm::msg::TelemetryBatch holds at most 64 records");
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
inline std::string FleetTopic() { return kFleetTopic; }
inline std::string StateTopic(uint32_t id) { return kStateTopicPrefix + std::to_string(id); }
inline std::string ErrorTopic(uint32_t id) { return kErrorTopicPrefix + std::to_string(id); }
inline std::string CommandTopic(uint32_t id) { return kCommandTopicPrefix + std::to_string(id); }
inline std::string TelemetryTopic(uint32_t id) {
  return kTelemetryTopicPrefix + std::to_string(id);
}

}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_TOPICS_H_
