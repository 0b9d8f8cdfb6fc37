#include "core/bounds.h"

#include <cstdio>

namespace swarm::core {

ReferenceFrameBounds ToReferenceFrame(const WindFrameBounds& b) {
  ReferenceFrameBounds r;
  r.delta = b.delta.norm();                                    // Eqs. (40), (41)
  r.delta_dot = b.delta_dot.norm() + b.omega_radps * r.delta;  // Eqs. (43), (44)
  return r;
}

double RequiredEtaLpfSmc(const ReferenceFrameBounds& b, double zeta, double epsilon) {
  return b.delta_dot + zeta * b.delta + epsilon;
}

double RequiredEtaSmc(const ReferenceFrameBounds& b, double epsilon) { return b.delta + epsilon; }

double RequiredK2SuperTwisting(const ReferenceFrameBounds& b, double epsilon) { return b.delta_dot + epsilon; }

std::string EtaWarning(const std::string& controller, double configured, double required,
                       const std::string& formula, const std::string& gain) {
  if (configured >= required) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: configured %s = %.6g is below the bound %.6g (%s)",
                controller.c_str(), gain.c_str(), configured, required, formula.c_str());
  return buf;
}

}  // namespace swarm::core
