#include "engine/record.h"

#include <charconv>
#include <cstdio>

namespace swarm::engine {

VehicleSample SampleOf(const core::Measurement& own, const core::TrackResult& track, const core::ControlResult& c) {
  VehicleSample v;
  v.p_m = own.p_m;
  v.pd_m = track.desired.p_m;
  v.e_m = track.error.e;
  v.ec_m = c.coupled.e;
  v.s = c.out.s;
  v.tau_mps2 = c.out.tau_mps2;
  v.tau_s_mps2 = c.out.tau_s_mps2;
  v.tau_f_mps2 = c.out.tau_f_mps2;
  v.u_mps2 = c.out.u_mps2;
  return v;
}

void WriteCsvHeader(std::ostream& out, int vehicles) {
  out << "t";
  const char* axes[] = {"x", "y", "z"};
  for (int i = 1; i <= vehicles; ++i) {
    for (const SignalInfo& s : kSignals) {
      for (const char* a : axes) out << ',' << s.column << i << '_' << a;
    }
  }
  out << '\n';
}

void WriteCsvRow(std::ostream& out, const StepRecord& r) {
  // Shortest round-trip form (std::to_chars): strtod reads back the very
  // same double, in about a third of the bytes and a tenth of the time of
  // printf's %.17g.
  std::string line(r.vehicles.size() * kColumnsPerVehicle * 25 + 32, '\0');
  char* p = line.data();
  char* const end = line.data() + line.size();
  p = std::to_chars(p, end, r.t_s).ptr;
  for (const VehicleSample& v : r.vehicles) {
    for (const SignalInfo& s : kSignals) {
      const core::Vec3& x = v.*s.field;
      for (int a = 0; a < 3; ++a) {
        *p++ = ',';
        p = std::to_chars(p, end, x[a]).ptr;  // at most 24 characters
      }
    }
  }
  *p++ = '\n';
  out.write(line.data(), p - line.data());
}

}  // namespace swarm::engine
