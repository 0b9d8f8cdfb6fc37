#include "core/disturbance.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {

Vec3 SinusoidalDisturbance::Evaluate(double t_s) const {
  if (common_) return a_ * std::cos(w_.x() * t_s + phi_.x());
  return Vec3(a_.x() * std::cos(w_.x() * t_s + phi_.x()), a_.y() * std::cos(w_.y() * t_s + phi_.y()),
              a_.z() * std::cos(w_.z() * t_s + phi_.z()));
}

BoundedRandomDisturbance::BoundedRandomDisturbance(const Vec3& bound, double knot_interval_s,
                                                   uint64_t seed)
    : bound_(bound), knot_s_(knot_interval_s), seed_(seed) {
  if (!(knot_interval_s > 0.0)) {
    throw std::invalid_argument("random disturbance: knot interval must be > 0, got " +
                                std::to_string(knot_interval_s));
  }
  if ((bound.array() < 0.0).any()) throw std::invalid_argument("random disturbance: bounds must be >= 0");
}

double BoundedRandomDisturbance::Knot(int axis, int64_t index) const {
  const uint64_t h = SplitMix64(SplitMix64(seed_ ^ (0xA24BAED4963EE407ull * (axis + 1))) +
                                static_cast<uint64_t>(index));
  const double unit = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return 2.0 * unit - 1.0;
}

Vec3 BoundedRandomDisturbance::Evaluate(double t_s) const {
  const double x = t_s / knot_s_;
  const double k = std::floor(x);
  const double u = x - k;
  const double s = u * u * u * (u * (6.0 * u - 15.0) + 10.0);  // quintic smoothstep
  const int64_t idx = static_cast<int64_t>(k);
  Vec3 b;
  for (int l = 0; l < 3; ++l) {
    const double v0 = Knot(l, idx), v1 = Knot(l, idx + 1);
    b[l] = bound_[l] * (v0 + (v1 - v0) * s);
  }
  return b;
}

Vec3 BoundedRandomDisturbance::DerivativeBound() const { return bound_ * (2.0 * 15.0 / 8.0 / knot_s_); }

}  // namespace swarm::core
