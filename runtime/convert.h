// Conversions between the DDS topic types (idl/swarm_topics.idl) and core's
// types, and the validity checks every received sample goes through.
// Doubles are copied bit for bit, so a process that receives a sample
// computes exactly what the in-process engine computes.
#pragma once

#include "core/agent.h"
#include "core/controller.h"
#include "core/errors.h"
#include "core/nldi.h"
#include "core/plant.h"
#include "engine/outputs/record.h"
#include "swarm_topics.h"

namespace swarm::runtime {

msg::Vec3 ToMsg(const core::Vec3& v);
core::Vec3 FromMsg(const msg::Vec3& v);

msg::LeaderState ToMsg(uint64_t step, const core::LeaderBroadcast& b);
core::LeaderBroadcast FromMsg(const msg::LeaderState& m);

msg::VehicleState ToMsg(uint32_t id, uint64_t step, double t_s, const core::Measurement& m);
core::Measurement FromMsg(const msg::VehicleState& m);

msg::TrackingError ToMsg(uint32_t id, uint64_t step, double t_s, const core::ErrorTriple& e, const core::Vec3& p_m);
core::ErrorTriple FromMsg(const msg::TrackingError& m);

msg::Command ToMsg(uint32_t id, uint64_t step, double t_s, const core::AircraftInputs& in, const core::Vec3& tau);
core::AircraftInputs InputsFromMsg(const msg::Command& m);
// The answer of a vehicle that does not control at `step`: hold my inputs.
msg::Command HoldMsg(uint32_t id, uint64_t step, double t_s);

// True when every floating-point field is finite.
bool Finite(const msg::LeaderState& m);
bool Finite(const msg::VehicleState& m);
bool Finite(const msg::TrackingError& m);
bool Finite(const msg::Command& m);
bool Finite(const msg::Telemetry& m);

// The recorded signals (engine/outputs/signals.h) of a Telemetry sample, both ways.
engine::VehicleSample SampleOf(const msg::Telemetry& m);
void SetSignals(const engine::VehicleSample& v, msg::Telemetry* m);
// The links of a Telemetry sample (a running vehicle's), both ways;
// `neighbours`: the vehicle's neighbour ids, ascending (the mask's order).
// LinksOf ignores bits past the last neighbour; SetLinks takes only ids of
// `neighbours` (at most 256).
engine::VehicleLinks LinksOf(const msg::Telemetry& m, const std::vector<uint32_t>& neighbours);
void SetLinks(const engine::VehicleLinks& l, const std::vector<uint32_t>& neighbours, msg::Telemetry* m);

}  // namespace swarm::runtime
