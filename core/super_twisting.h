// Super-twisting (second-order sliding mode) formation controller: the
// paper's stated future work (Section 5), on the baseline's first-order
// coupled surface (erratum 10).
//
//   s   = e^c' + lambda e^c                                   (as Smc)
//   tau = p^d'' - lambda e' + u
//   u   = -k1 |s|^(1/2) sign(s) + v,   v' = -k2 sign(s)       (per axis)
//
// Levant (1993), "Sliding order and sliding accuracy in sliding mode
// control", Int. J. Control 58(6); Levant (1998), Automatica 34(3): with
// s' = u + d and |d'| <= C the algorithm reaches s = s' = 0 in finite time
// for k2 > C and k1 large enough (Moreno & Osorio (2012), IEEE TAC 57(4),
// give a Lyapunov proof); Levant's practical choice is k1 = 1.5 sqrt(C),
// k2 = 1.1 C. The applied signal u is continuous: the discontinuity sits
// behind an integrator, so the control does not chatter the way Smc does,
// and no filter state is needed as in the LPF-SMC.
//
// Discretisation at the control period T, u held in between (erratum 9):
// u[k] = -k1 |s[k]|^(1/2) sign(s[k]) + v[k], v[k+1] = v[k] - k2 T sign(s[k])
// (the integral of v' = -k2 sign(s[k]) held over the period, exactly).
// In discrete time s converges to an O(T^2) band and s' to O(T) (Levant
// 2007, "Principles of 2-sliding mode design", Automatica 43(4)).
#pragma once

#include "core/controller.h"

namespace swarm::core {

class SuperTwisting final : public Controller {
 public:
  SuperTwisting(double slope, double k1, double k2, double period_s);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double slope_, k1_, k2_, period_s_;
};

// Levant's (1998) gains for |d'| <= c: k1 = 1.5 sqrt(c), k2 = 1.1 c.
struct SuperTwistingGains {
  double k1 = 0.0, k2 = 0.0;
};
SuperTwistingGains LevantGains(double c);

}  // namespace swarm::core
