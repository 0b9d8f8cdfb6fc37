#include "core/implicit_super_twisting.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {
namespace {

void RequirePositive(const char* what, double value) { RequirePositiveGain("implicit_super_twisting", what, value); }

}  // namespace

ImplicitSuperTwisting::ImplicitSuperTwisting(double slope, double k1, double k2, double period_s, double input_gain)
    : slope_(slope), k1_(k1), k2_(k2), period_s_(period_s), gain_(input_gain) {
  RequirePositive("surface slope (lambda)", slope);
  RequirePositive("k1", k1);
  RequirePositive("k2", k2);
  RequirePositive("control period", period_s);
  RequirePositive("input gain h_ii", input_gain);
}

ControllerOutput ImplicitSuperTwisting::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = FirstOrderSurface(in.coupled, slope_);
  out.tau_s_mps2 = in.desired.a_mps2 - slope_ * in.own.e_dot;
  out.next = state;
  const double t = period_s_;
  const double k1 = k1_ * std::sqrt(gain_);  // k1' for sigma = s / g
  for (int l = 0; l < 3; ++l) {
    const double sigma = out.s[l] / gain_;
    const double v = state.sta_v_mps2[l];
    const double w = sigma + t * v;
    double v_next, u, sgn;
    if (std::abs(w) <= k2_ * t * t) {
      sgn = w / (k2_ * t * t);  // the selection of Sgn(0) in [-1, 1]
      v_next = -sigma / t;
      u = v_next;
    } else {
      sgn = Sign(w);
      const double r = 0.5 * (-t * k1 + std::sqrt(t * t * k1 * k1 + 4.0 * (std::abs(w) - k2_ * t * t)));
      v_next = v - k2_ * t * sgn;
      u = -k1 * r * sgn + v_next;
    }
    out.u_mps2[l] = -k2_ * sgn;  // v' over the period, as for the explicit scheme
    out.tau_f_mps2[l] = u;
    out.next.sta_v_mps2[l] = v_next;
  }
  out.tau_mps2 = out.tau_s_mps2 + out.tau_f_mps2;
  return out;
}

}  // namespace swarm::core
