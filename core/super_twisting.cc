#include "core/super_twisting.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {
namespace {

void RequirePositive(const char* what, double value) { RequirePositiveGain("super_twisting", what, value); }

}  // namespace

SuperTwisting::SuperTwisting(double slope, double k1, double k2, double period_s)
    : slope_(slope), k1_(k1), k2_(k2), period_s_(period_s) {
  RequirePositive("surface slope (lambda)", slope);
  RequirePositive("k1", k1);
  RequirePositive("k2", k2);
  RequirePositive("control period", period_s);
}

ControllerOutput SuperTwisting::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = FirstOrderSurface(in.coupled, slope_);
  out.tau_s_mps2 = in.desired.a_mps2 - slope_ * in.own.e_dot;
  out.next = state;
  for (int l = 0; l < 3; ++l) {
    const double sgn = Sign(out.s[l]);
    // The discontinuous term, v' = -k2 sign(s), is what u_mps2 reports.
    out.u_mps2[l] = -k2_ * sgn;
    out.tau_f_mps2[l] = -k1_ * std::sqrt(std::abs(out.s[l])) * sgn + state.sta_v_mps2[l];
    out.next.sta_v_mps2[l] = state.sta_v_mps2[l] + period_s_ * out.u_mps2[l];
  }
  out.tau_mps2 = out.tau_s_mps2 + out.tau_f_mps2;
  return out;
}

SuperTwistingGains LevantGains(double c) {
  if (!(c > 0.0) || !std::isfinite(c)) {
    throw std::invalid_argument("super_twisting: the bound C on d' must be finite and > 0, got " + std::to_string(c));
  }
  return {1.5 * std::sqrt(c), 1.1 * c};
}

}  // namespace swarm::core
