// Wind fixed in the NED frame (beyond the paper, whose vehicles fly in still
// air or "mild wind", Section 2.1): a steady wind and discrete 1-cosine gusts
// that every vehicle crosses at its own place and time (docs/wind.md).
//
// Steady wind w (the air mass's velocity, NED): the forces act along the
// air-relative velocity v_a = v - w, so Eq. (9) becomes
//   p'' = R_a (Gamma + b) + g,   R_a the wind frame of v_a (Eq. 2 with the
// angles of v_a), while the state stays the ground velocity (V, chi, gamma
// of Eq. 4) and the sensors still read it. The controller, which inverts
// with the frame of the measured (ground) velocity (Eq. 13), meets the
// rotation from R to R_a (the crab angle) as a disturbance.
//
// Discrete gust: a plane front fixed in NED, with unit normal n and start s0.
// At a point p with x = n . p - s0 the gust velocity (NED) is
//   u(x) = A / 2 (1 - cos(pi x / H))  for 0 <= x <= 2 H, 0 elsewhere:
// it rises over the gradient distance H to the amplitude A and falls over
// the next H (the "1-cosine" gust of CS-25.341 and of MIL-F-8785C's discrete
// gust, whose first half it is; a gust held at A would be a change of the
// steady wind, which the quasi-steady conversion below cannot represent).
// Gusts are perturbations of the air mass: they reach the vehicle as
// wind-frame acceleration through the quasi-steady derivatives of the
// Dryden model (core/wind.h, GustGains at the current airspeed), after
// rotation into the vehicle's air-relative wind frame.
#pragma once

#include <vector>

#include "core/types.h"
#include "core/wind.h"

namespace swarm::core {

struct DiscreteGust {
  Vec3 normal = Vec3::UnitX();  // unit, NED: the direction in which x grows
  double start_m = 0.0;         // s0: where the gust begins along the normal
  double gradient_m = 30.0;     // H: rise (and fall) distance, > 0
  Vec3 amplitude_mps = Vec3::Zero();  // A, NED
  // u at p (NED, m/s).
  Vec3 At(const Vec3& p_m) const;
};

// A scenario without wind has none (a null pointer): still air, the paper.
struct WindField {
  Vec3 steady_mps = Vec3::Zero();
  std::vector<DiscreteGust> gusts;
  GustResponse response;  // the gusts' conversion to acceleration
  // The gusts' velocity at p (NED, m/s).
  Vec3 GustAt(const Vec3& p_m) const;
};

}  // namespace swarm::core
