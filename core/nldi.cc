#include "core/nldi.h"

#include <cmath>

namespace swarm::core {

Vec3 GammaFromInputs(const AircraftInputs& in) {
  const double gn = kGravity_mps2 * in.load_factor;
  return Vec3(in.thrust_minus_drag_per_mass_mps2, gn * std::sin(in.bank_rad),
              -gn * std::cos(in.bank_rad));
}

AircraftInputs InputsFromGamma(const Vec3& gamma) {
  AircraftInputs in;
  in.thrust_minus_drag_per_mass_mps2 = gamma.x();
  const double lift_per_mass = std::hypot(gamma.y(), gamma.z());
  in.load_factor = lift_per_mass / kGravity_mps2;
  in.bank_rad = lift_per_mass > 0.0 ? std::atan2(gamma.y(), -gamma.z()) : 0.0;
  return in;
}

Vec3 GammaFromTau(const Mat3& r, const Vec3& tau) {
  return r.transpose() * (tau - Vec3(0.0, 0.0, kGravity_mps2));
}

Vec3 TauFromGamma(const Mat3& r, const Vec3& gamma) {
  return r * gamma + Vec3(0.0, 0.0, kGravity_mps2);
}

}  // namespace swarm::core
