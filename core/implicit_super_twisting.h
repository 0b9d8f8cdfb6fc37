// Super-twisting with the implicit (backward Euler) discretisation of
// Brogliato, Polyakov & Efimov (2020), "The implicit discretization of the
// super-twisting sliding-mode control algorithm", IEEE TAC 65(8), 3707-3713.
//
// The same law and gains as core/super_twisting.h, but evaluated at the
// predicted next surface value instead of the sampled one:
//   s^ = s[k] + g T u[k]     (the nominal step: s' = g (u + d), d unknown)
//   u[k]   = -k1 |s^|^(1/2) Sgn(s^) + v[k+1]
//   v[k+1] = v[k] - k2 T Sgn(s^)       (Sgn set-valued at 0: [-1, 1])
// g is the weight of the agent's own input in its coupled surface,
// h_ii = lambda_i + sum_j a_ij (Eq. 28 differentiated: s_i' = h_ii (u_i + d_i)
// - sum_j a_ij (u_j + d_j)). With sigma = s / g and k1' = k1 sqrt(g) the
// problem is the unit one, solved in closed form: w = sigma[k] + T v[k];
//   |w| <= k2 T^2:  s^ = 0, v[k+1] = u[k] = -sigma[k] / T
//   otherwise:      r = |s^ / g|^(1/2) = (-T k1' + sqrt(T^2 k1'^2 + 4 (|w| - k2 T^2))) / 2,
//                   v[k+1] = v[k] - k2 T sign(w), u[k] = -k1' r sign(w) + v[k+1].
// The explicit scheme chatters in an O(T^2) band of s because it applies the
// full gain to a surface that has already crossed zero; the implicit one
// takes the set-valued branch once s^ can reach zero within a period, so
// in steady state u follows -d (one period late) without the sampling
// chatter. The price is the model: g must be right (a wrong g, e.g. a
// neighbour's link lost, scales the in-band correction by h_ii / g).
#pragma once

#include "core/controller.h"

namespace swarm::core {

class ImplicitSuperTwisting final : public Controller {
 public:
  // input_gain: h_ii, > 0.
  ImplicitSuperTwisting(double slope, double k1, double k2, double period_s, double input_gain);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double slope_, k1_, k2_, period_s_, gain_;
};

}  // namespace swarm::core
