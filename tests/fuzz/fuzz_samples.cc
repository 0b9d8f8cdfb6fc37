// Fuzz target: every DDS sample type a process receives, as it arrives off
// the wire (CDR, at most the type's maximum size, which Fast DDS enforces),
// through the checks and conversions of runtime/convert and into the pure
// step classes the processes feed (StepAssembler, CommandGate,
// RowAssembler). The first byte chooses the type (fuzz_samples.h). Whatever
// the bytes, nothing may crash or trip a sanitizer; a sample Fast CDR cannot
// decode is dropped, as Fast DDS drops it.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "agents/step_assembler.h"
#include "monitor/row_assembler.h"
#include "plant/command_gate.h"
#include "runtime/convert.h"
#include "swarm_topicsPubSubTypes.h"
#include "tests/fuzz/fuzz_samples.h"

namespace {

using namespace swarm;
using fuzz::SampleKind;

template <class PubSub, class T>
bool Decode(const uint8_t* data, size_t size, T* out) {
  PubSub type;
  if (size > type.m_typeSize) return false;  // Fast DDS never delivers more
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type.deserialize(&payload, out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

// An impaired network, so that the link code sees the samples too: 20 ms
// latency and some loss, neighbour 2 frozen for a while.
const core::NetworkSpec& Net() {
  static const core::NetworkSpec net = [] {
    core::NetworkSpec n;
    n.link.latency_s = 0.02;
    n.link.loss = 0.3;
    n.faults.push_back({core::Fault::Kind::kFreeze, 2, -1, 3, 6});
    return n;
  }();
  return net;
}

agents::StepAssembler Assembler(bool realtime) {
  return agents::StepAssembler(Net(), 0, {1, 2}, 0.01, agents::StepAssembler::Limits{100, 2, 24, realtime});
}

// What the agent does with what it took: both phases, as far as they go.
void Work(agents::StepAssembler& steps) {
  for (int k = 0; k < 4 && steps.Begin(); ++k) {
    if (steps.mode() == core::VehicleMode::kRunning) steps.SetTrack(core::TrackResult{});
    if (!steps.NeighboursReady()) return;
    steps.Live();
    steps.Complete();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto kind = static_cast<SampleKind>(data[0] % static_cast<uint8_t>(SampleKind::kCount));
  const bool realtime = (data[0] & 0x80) != 0;
  ++data;
  --size;
  switch (kind) {
    case SampleKind::kState: {
      msg::VehicleState m;
      if (!Decode<msg::VehicleStatePubSubType>(data, size, &m)) return 0;
      agents::StepAssembler steps = Assembler(realtime);
      steps.OfferState(m.step(), runtime::Finite(m), runtime::FromMsg(m));
      Work(steps);
      break;
    }
    case SampleKind::kLeader: {
      msg::LeaderBlock m;
      if (!Decode<msg::LeaderBlockPubSubType>(data, size, &m)) return 0;
      agents::StepAssembler steps = Assembler(realtime);
      for (const msg::LeaderState& s : m.states()) steps.OfferLeader(s.step(), runtime::Finite(s), runtime::FromMsg(s));
      Work(steps);
      break;
    }
    case SampleKind::kError: {
      msg::TrackingError m;
      if (!Decode<msg::TrackingErrorPubSubType>(data, size, &m)) return 0;
      agents::StepAssembler steps = Assembler(realtime);
      steps.OfferNeighbour(m.id() % 2, m.step(), runtime::Finite(m),
                           core::NeighbourMessage{runtime::FromMsg(m), runtime::FromMsg(m.p_m())});
      Work(steps);
      break;
    }
    case SampleKind::kCommand: {
      msg::Command m;
      if (!Decode<msg::CommandPubSubType>(data, size, &m)) return 0;
      plant::CommandGate gate(std::vector<core::AircraftInputs>(3));
      gate.Open();
      gate.Offer(m.id() % 3, m.id(), m.step(), runtime::Finite(m), runtime::InputsFromMsg(m), m.holds());
      break;
    }
    case SampleKind::kTelemetry: {
      msg::TelemetryBatch m;
      if (!Decode<msg::TelemetryBatchPubSubType>(data, size, &m)) return 0;
      monitor::RowAssembler rows(3, 100, Net(), 0.01);
      for (const msg::Telemetry& t : m.records()) {
        rows.Offer(m.id() % 3, t.id(), t.step(), runtime::Finite(t), t.t_s(), runtime::SampleOf(t), runtime::LinksOf(t, {2, 3}));
      }
      (void)rows.TakeFinal();
      break;
    }
    case SampleKind::kFleet: {
      msg::FleetState m;
      if (!Decode<msg::FleetStatePubSubType>(data, size, &m)) return 0;
      agents::StepAssembler steps = Assembler(realtime);
      for (const msg::VehicleState& s : m.vehicles()) steps.OfferState(s.step(), runtime::Finite(s), runtime::FromMsg(s));
      Work(steps);
      break;
    }
    case SampleKind::kCount:
      break;
  }
  return 0;
}
