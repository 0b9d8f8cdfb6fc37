// Writes the seed inputs of fuzz_samples (one valid sample of each type, CDR
// as Fast DDS sends it, behind its selector byte) into DIR. The other
// targets' seeds are files of the repository (tests/fuzz/corpus/).
// usage: fuzz_seeds DIR
#include <cstdio>
#include <fstream>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "swarm_topicsPubSubTypes.h"
#include "tests/fuzz/fuzz_samples.h"

namespace {

using namespace swarm;

template <class PubSub, class T>
void Write(const std::string& dir, fuzz::SampleKind kind, T sample, const char* name) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&sample, &payload)) {
    std::fprintf(stderr, "fuzz_seeds: cannot serialize %s\n", name);
    std::exit(1);
  }
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

msg::Vec3 V(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  msg::VehicleState s;
  s.id(1);
  s.step(0);
  s.p_m(V(60, 0, -100));
  s.v_mps(V(45, 0, 0));
  s.speed_mps(45);
  Write<msg::VehicleStatePubSubType>(dir, fuzz::SampleKind::kState, s, "state");
  msg::LeaderBlock b;
  msg::LeaderState l;
  l.step(0);
  l.p0_m(V(80, 0, -100));
  b.states({l, l});
  b.states()[1].step(1);
  Write<msg::LeaderBlockPubSubType>(dir, fuzz::SampleKind::kLeader, b, "leader");
  msg::TrackingError e;
  e.id(2);
  e.e_m(V(-20, -20, 0));
  e.p_m(V(20, -30, -100));
  Write<msg::TrackingErrorPubSubType>(dir, fuzz::SampleKind::kError, e, "error");
  msg::Command c;
  c.id(1);
  c.load_factor(1);
  Write<msg::CommandPubSubType>(dir, fuzz::SampleKind::kCommand, c, "command");
  msg::Command hold;
  hold.id(2);
  hold.holds(true);
  Write<msg::CommandPubSubType>(dir, fuzz::SampleKind::kCommand, hold, "hold");
  msg::TelemetryBatch t;
  t.id(1);
  msg::Telemetry r;
  r.id(1);
  r.p_m(V(60, 0, -100));
  r.dropped_mask({3});
  r.leader_age_steps(4);
  r.messages_delivered(10);
  t.records({r});
  Write<msg::TelemetryBatchPubSubType>(dir, fuzz::SampleKind::kTelemetry, t, "telemetry");
  msg::FleetState f;
  f.vehicles({s, s});
  Write<msg::FleetStatePubSubType>(dir, fuzz::SampleKind::kFleet, f, "fleet");
  return 0;
}
