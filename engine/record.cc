#include "engine/record.h"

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
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", r.t_s);
  std::string line = buf;
  line.reserve(r.vehicles.size() * 27 * 24 + 32);
  for (const VehicleSample& v : r.vehicles) {
    for (size_t k = 0; k < SignalNames().size(); ++k) {
      const core::Vec3& x = SignalOf(v, k);
      for (int a = 0; a < 3; ++a) {
        std::snprintf(buf, sizeof buf, ",%.17g", x[a]);
        line += buf;
      }
    }
  }
  line += '\n';
  out << line;
}

}  // namespace swarm::engine
