#include "core/wind_field.h"

#include <cmath>

namespace swarm::core {

Vec3 DiscreteGust::At(const Vec3& p_m) const {
  constexpr double kPi = 3.14159265358979323846;
  const double x = normal.dot(p_m) - start_m;
  if (!(x > 0.0) || !(x < 2.0 * gradient_m)) return Vec3::Zero();
  return (0.5 * (1.0 - std::cos(kPi * x / gradient_m))) * amplitude_mps;
}

Vec3 WindField::GustAt(const Vec3& p_m) const {
  Vec3 u = Vec3::Zero();
  for (const DiscreteGust& g : gusts) u += g.At(p_m);
  return u;
}

}  // namespace swarm::core
