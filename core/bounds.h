// Disturbance bounds (Section 3.1, Eqs. 40-44) and the switching gain (Eq. 57).
#pragma once

#include <string>

#include "core/types.h"

namespace swarm::core {

struct WindFrameBounds {
  Vec3 delta = Vec3::Zero();      // |b_l| <= delta_l (Eq. 38), wind frame
  Vec3 delta_dot = Vec3::Zero();  // |b_l'| <= delta~_l (Eq. 39)
  double omega_radps = 0.0;       // Omega >= |omega_i| (angular rate of the wind frame)
};

struct ReferenceFrameBounds {
  double delta = 0.0;      // Delta_x = Delta_y = Delta_z, Eq. (41)
  double delta_dot = 0.0;  // Delta~, Eq. (44)
};

ReferenceFrameBounds ToReferenceFrame(const WindFrameBounds& b);

// Eq. (57): eta >= Delta~ + zeta Delta + epsilon (LPF-SMC).
double RequiredEtaLpfSmc(const ReferenceFrameBounds& b, double zeta, double epsilon);
// First-order surface (erratum 10): eta >= Delta + epsilon.
double RequiredEtaSmc(const ReferenceFrameBounds& b, double epsilon);
// Super-twisting on the first-order surface, s' = u + d with |d'| <= Delta~
// (Levant 1993: k2 > |d'|): k2 >= Delta~ + epsilon.
double RequiredK2SuperTwisting(const ReferenceFrameBounds& b, double epsilon);

// Empty when configured >= required; otherwise a warning naming the numbers.
std::string EtaWarning(const std::string& controller, double configured, double required,
                       const std::string& formula, const std::string& gain = "eta");

}  // namespace swarm::core
