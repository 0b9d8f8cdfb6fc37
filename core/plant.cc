#include "core/plant.h"

#include <cmath>

#include "core/formation.h"

namespace swarm::core {

PlantState StateFromPositionVelocity(const Vec3& p, const Vec3& v) {
  PlantState x;
  const double speed = v.norm();
  x << p.x(), p.y(), p.z(), speed, std::atan2(v.y(), v.x()),
      std::asin(speed > 0.0 ? -v.z() / speed : 0.0);  // Eq. (4)
  return x;
}

Mat3 WindFrame(const PlantState& x) { return WindToNed(x[4], x[5]); }

PointMassPlant::PointMassPlant(std::shared_ptr<const Disturbance> disturbance)
    : disturbance_(std::move(disturbance)) {
  SWARM_ASSERT(disturbance_ != nullptr);
}

PlantState PointMassPlant::Derivative(double t_s, const PlantState& x, const Vec3& gamma) const {
  return DerivativeWith(x, gamma, disturbance_->Evaluate(t_s));
}

PlantState PointMassPlant::DerivativeWith(const PlantState& x, const Vec3& gamma, const Vec3& b) {
  const double v = x[3], cc = std::cos(x[4]), sc = std::sin(x[4]);
  const double cg = std::cos(x[5]), sg = std::sin(x[5]);
  PlantState d;
  d << v * cg * cc, v * cg * sc, -v * sg,                 // Eq. (1)
      gamma.x() + b.x() - kGravity_mps2 * sg,             // V'
      (gamma.y() + b.y()) / (v * cg),                     // chi'
      -(gamma.z() + b.z() + kGravity_mps2 * cg) / v;      // gamma'
  return d;
}

bool PointMassPlant::InDomain(const PlantState& x) {
  constexpr double kHalfPi = 1.57079632679489661923;
  return x.allFinite() && x[3] > 0.0 && std::abs(x[5]) < kHalfPi;
}

bool PointMassPlant::Advance(double t_s, double h_s, int steps, const AircraftInputs& inputs,
                             PlantState* x) const {
  // Classic RK4 (core/rk4.h) written out so that b(t) is evaluated once per
  // distinct time: k2 and k3 share t + h/2, and k4's b(t + h) is the next
  // step's k1 value. b is a pure function of time, so this only saves work.
  const Vec3 gamma = GammaFromInputs(inputs);
  Vec3 b_start = disturbance_->Evaluate(t_s);
  for (int i = 0; i < steps; ++i) {
    const double t = t_s + i * h_s;
    const Vec3 b_mid = disturbance_->Evaluate(t + 0.5 * h_s);
    const Vec3 b_end = disturbance_->Evaluate(t + h_s);
    const PlantState k1 = DerivativeWith(*x, gamma, b_start);
    const PlantState k2 = DerivativeWith(*x + (0.5 * h_s) * k1, gamma, b_mid);
    const PlantState k3 = DerivativeWith(*x + (0.5 * h_s) * k2, gamma, b_mid);
    const PlantState k4 = DerivativeWith(*x + h_s * k3, gamma, b_end);
    const PlantState next = *x + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (!InDomain(next)) return false;
    *x = next;
    b_start = b_end;
  }
  return true;
}

Measurement PointMassPlant::Measure(double t_s, const PlantState& x, const AircraftInputs& inputs) const {
  Measurement m;
  const Mat3 r = WindFrame(x);
  m.p_m = x.head<3>();
  m.speed_mps = x[3];
  m.chi_rad = x[4];
  m.gamma_rad = x[5];
  m.v_mps = x[3] * r.col(0);
  // Eq. (9): p'' = R (Gamma + b) + g.
  m.a_mps2 = r * (GammaFromInputs(inputs) + disturbance_->Evaluate(t_s)) + Vec3(0.0, 0.0, kGravity_mps2);
  return m;
}

AircraftInputs PointMassPlant::TrimInputs(const PlantState& x) {
  // Gamma = R^T (0 - g) gives p'' = 0 without disturbance.
  return InputsFromTau(WindFrame(x), Vec3::Zero());
}

}  // namespace swarm::core
