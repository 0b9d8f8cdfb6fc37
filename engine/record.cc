#include "engine/record.h"

#include <charconv>
#include <cstdio>

namespace swarm::engine {

const std::vector<std::string>& SignalNames() {
  static const std::vector<std::string> names{"p", "pd", "e", "ec", "s", "tau", "tau_s", "tau_f", "u"};
  return names;
}

const core::Vec3& SignalOf(const VehicleSample& v, size_t k) {
  const core::Vec3* all[] = {&v.p, &v.pd, &v.e, &v.ec, &v.s, &v.tau, &v.tau_s, &v.tau_f, &v.u};
  return *all[k];
}

void WriteCsvHeader(std::ostream& out, int vehicles) {
  out << "t";
  const char* axes[] = {"x", "y", "z"};
  for (int i = 1; i <= vehicles; ++i) {
    for (const std::string& s : SignalNames()) {
      for (const char* a : axes) out << ',' << s << i << '_' << a;
    }
  }
  out << '\n';
}

void WriteCsvRow(std::ostream& out, const StepRecord& r) {
  // Shortest round-trip form (std::to_chars): strtod reads back the very
  // same double, in about a third of the bytes and a tenth of the time of
  // printf's %.17g.
  std::string line(r.vehicles.size() * 27 * 25 + 32, '\0');
  char* p = line.data();
  char* const end = line.data() + line.size();
  p = std::to_chars(p, end, r.t_s).ptr;
  for (const VehicleSample& v : r.vehicles) {
    for (size_t k = 0; k < SignalNames().size(); ++k) {
      const core::Vec3& x = SignalOf(v, k);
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
