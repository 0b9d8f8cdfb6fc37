// Wind-frame disturbances b_i(t) (Eqs. 5, 9, 65). Components are along the
// wind-frame axes x_w (thrust), y_w (right), z_w (down), entering Eq. (9) as
// p'' = R (Gamma + b) + g. Each model is a pure function of time, so any
// process evaluating it gets the same numbers.
#pragma once

#include <cstdint>
#include <memory>

#include "core/types.h"

namespace swarm::core {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual Vec3 Evaluate(double t_s) const = 0;
};

class ConstantDisturbance final : public Disturbance {
 public:
  explicit ConstantDisturbance(const Vec3& b) : b_(b) {}
  Vec3 Evaluate(double) const override { return b_; }

 private:
  Vec3 b_;
};

// b_l(t) = A_l cos(w_l t + phi_l). Eq. (65) is A = 0.2, w = 0.5 rad/s, phi = 0.
class SinusoidalDisturbance final : public Disturbance {
 public:
  SinusoidalDisturbance(const Vec3& amplitude, const Vec3& omega_radps, const Vec3& phase_rad)
      : a_(amplitude),
        w_(omega_radps),
        phi_(phase_rad),
        common_(w_.x() == w_.y() && w_.y() == w_.z() && phi_.x() == phi_.y() && phi_.y() == phi_.z()) {}
  Vec3 Evaluate(double t_s) const override;

 private:
  Vec3 a_, w_, phi_;
  bool common_;  // one frequency and phase on all axes (Eq. 65): one cosine
};

// Bounded random: independent uniform values in [-bound_l, bound_l] at knots
// every knot_interval_s, joined by the quintic smoothstep (C2). |b_l| <= bound_l
// and |b_l'| <= (15/8) * 2 bound_l / knot_interval_s. Knot values come from a
// counter-based hash of (seed, axis, knot index): reproducible, no state.
class BoundedRandomDisturbance final : public Disturbance {
 public:
  BoundedRandomDisturbance(const Vec3& bound, double knot_interval_s, uint64_t seed);
  Vec3 Evaluate(double t_s) const override;
  Vec3 DerivativeBound() const;

 private:
  double Knot(int axis, int64_t index) const;
  Vec3 bound_;
  double knot_s_;
  uint64_t seed_;
};

}  // namespace swarm::core
