#include "core/plant.h"

#include <algorithm>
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

PointMassPlant::PointMassPlant(std::shared_ptr<const Disturbance> disturbance, std::shared_ptr<const WindField> wind)
    : disturbance_(std::move(disturbance)), wind_(std::move(wind)) {
  SWARM_ASSERT(disturbance_ != nullptr);
}

PlantState PointMassPlant::Derivative(double t_s, const PlantState& x, const Vec3& gamma) const {
  return DerivativeIn(x, gamma, disturbance_->Evaluate(t_s));
}

Vec3 PointMassPlant::AirVelocity(const PlantState& x) const {
  return x[3] * WindFrame(x).col(0) - wind_->steady_mps;
}

double PointMassPlant::Airspeed(const PlantState& x) const {
  return wind_ == nullptr ? x[3] : AirVelocity(x).norm();
}

Vec3 PointMassPlant::AccelerationInWind(const PlantState& x, const Vec3& gamma, const Vec3& b) const {
  const Vec3 v_air = AirVelocity(x);
  const double airspeed = v_air.norm();
  // R_a: Eq. (2) with the angles of the air-relative velocity (Eq. 4).
  const Mat3 r_air = airspeed > 0.0 ? WindToNed(std::atan2(v_air.y(), v_air.x()),
                                              std::asin(std::clamp(-v_air.z() / airspeed, -1.0, 1.0)))
                                    : WindFrame(x);
  Vec3 b_all = b;
  if (!wind_->gusts.empty()) {
    // The gusts at the vehicle, along its air-relative wind axes, to
    // acceleration by the quasi-steady derivatives (core/wind.h).
    b_all += GustGains(wind_->response, airspeed).cwiseProduct(r_air.transpose() * wind_->GustAt(x.head<3>()));
  }
  return r_air * (gamma + b_all) + Vec3(0.0, 0.0, kGravity_mps2);
}

PlantState PointMassPlant::DerivativeIn(const PlantState& x, const Vec3& gamma, const Vec3& b) const {
  if (wind_ == nullptr) return DerivativeWith(x, gamma, b);
  // p'' in the ground-velocity frame R gives V', chi', gamma' (Eq. 1
  // differentiated): without wind this is DerivativeWith.
  const Mat3 r = WindFrame(x);
  const Vec3 a = r.transpose() * AccelerationInWind(x, gamma, b);
  const double v = x[3], cg = std::cos(x[5]);
  PlantState d;
  d << v * r.col(0), a.x(), a.y() / (v * cg), -a.z() / v;
  return d;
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
    const PlantState k1 = DerivativeIn(*x, gamma, b_start);
    const PlantState k2 = DerivativeIn(*x + (0.5 * h_s) * k1, gamma, b_mid);
    const PlantState k3 = DerivativeIn(*x + (0.5 * h_s) * k2, gamma, b_mid);
    const PlantState k4 = DerivativeIn(*x + h_s * k3, gamma, b_end);
    const PlantState next = *x + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (!InDomain(next)) return false;
    if (wind_ != nullptr && !(Airspeed(next) >= kMinAirspeed_mps)) return false;  // no air over the wings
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
  m.inputs_held = inputs;
  // Eq. (9): p'' = R (Gamma + b) + g; in the wind with R_a and the gusts.
  if (wind_ != nullptr) {
    m.a_mps2 = AccelerationInWind(x, GammaFromInputs(inputs), disturbance_->Evaluate(t_s));
  } else {
    m.a_mps2 = r * (GammaFromInputs(inputs) + disturbance_->Evaluate(t_s)) + Vec3(0.0, 0.0, kGravity_mps2);
  }
  return m;
}

AircraftInputs PointMassPlant::TrimInputs(const PlantState& x) {
  // Gamma = R^T (0 - g) gives p'' = 0 without disturbance.
  return InputsFromTau(WindFrame(x), Vec3::Zero());
}

}  // namespace swarm::core
