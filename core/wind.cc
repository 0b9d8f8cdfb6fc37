#include "core/wind.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {

namespace {

constexpr double kFeetPerMetre = 1.0 / 0.3048;
constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
constexpr size_t kKeptSamples = 256;

Eigen::Matrix2d LowerCholesky(const Eigen::Matrix2d& m, const char* what) {
  const Eigen::LLT<Eigen::Matrix2d> llt(m);
  if (llt.info() != Eigen::Success) throw std::invalid_argument(std::string("Dryden filter: ") + what + " is not positive definite");
  return llt.matrixL();
}

}  // namespace

DrydenParameters LowAltitudeDryden(double altitude_m, TurbulenceLevel level) {
  if (!(altitude_m > kDrydenLowAltitudeMin_m && altitude_m < kDrydenLowAltitudeMax_m)) {
    throw std::invalid_argument("Dryden low-altitude model: altitude " + std::to_string(altitude_m) +
                                " m is outside 3.048-304.8 m (10-1000 ft); give sigma_mps and scale_length_m");
  }
  const double h = altitude_m * kFeetPerMetre;
  const double w20_knots = level == TurbulenceLevel::kLight ? 15.0 : (level == TurbulenceLevel::kModerate ? 30.0 : 45.0);
  const double sigma_w = 0.1 * w20_knots * kMetresPerSecondPerKnot;
  const double f = 0.177 + 0.000823 * h;
  const double sigma_uv = sigma_w / std::pow(f, 0.4);
  const double l_uv_ft = h / std::pow(f, 1.2);
  DrydenParameters p;
  p.sigma_mps = Vec3(sigma_uv, sigma_uv, sigma_w);
  p.scale_m = Vec3(l_uv_ft, l_uv_ft, h) / kFeetPerMetre;
  return p;
}

namespace {

// MIL-F-8785C, Fig. 7 (p. 49): the medium/high-altitude intensity (ft/s)
// against altitude (ft) for the probabilities of exceedance of light
// (10^-2), moderate (10^-3) and severe (10^-5) turbulence (as tabulated
// by JSBSim's and MATLAB's implementations of the specification too).
constexpr double kPoeAltitude_ft[12] = {500,   1750,  3750,  7500,  15000, 25000,
                                        35000, 45000, 55000, 65000, 75000, 80000};
constexpr double kPoeSigma_ftps[3][12] = {
    {6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0},          // light, 10^-2
    {8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0},        // moderate, 10^-3
    {15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1},  // severe, 10^-5
};

// The table's intensity at h (ft), linear between its altitudes.
double PoeSigma_ftps(TurbulenceLevel level, double h_ft) {
  const double* row = kPoeSigma_ftps[level == TurbulenceLevel::kLight ? 0 : level == TurbulenceLevel::kModerate ? 1 : 2];
  if (h_ft <= kPoeAltitude_ft[0]) return row[0];
  for (int k = 1; k < 12; ++k) {
    if (h_ft <= kPoeAltitude_ft[k]) {
      const double f = (h_ft - kPoeAltitude_ft[k - 1]) / (kPoeAltitude_ft[k] - kPoeAltitude_ft[k - 1]);
      return row[k - 1] + f * (row[k] - row[k - 1]);
    }
  }
  return row[11];
}

}  // namespace

DrydenParameters DrydenAtAltitude(double altitude_m, TurbulenceLevel level) {
  if (altitude_m < kDrydenLowAltitudeMax_m) return LowAltitudeDryden(altitude_m, level);
  if (!(altitude_m <= kDrydenMaxAltitude_m)) {
    throw std::invalid_argument("Dryden model: altitude " + std::to_string(altitude_m) +
                                " m is above the specification's 24384 m (80000 ft)");
  }
  const double h = altitude_m * kFeetPerMetre;
  const double poe = PoeSigma_ftps(level, h);
  double sigma_ftps, scale_ft;
  if (h <= 2000.0) {
    // Between the models, linear from the low-altitude one at 1000 ft
    // (sigma 0.1 W20 on every axis, L = 1000 ft) to the other at 2000 ft.
    const double w20_ftps =
        (level == TurbulenceLevel::kLight ? 15.0 : (level == TurbulenceLevel::kModerate ? 30.0 : 45.0)) *
        kMetresPerSecondPerKnot * kFeetPerMetre;
    const double f = (h - 1000.0) / 1000.0;
    sigma_ftps = 0.1 * w20_ftps + f * (poe - 0.1 * w20_ftps);
    scale_ft = 1000.0 + f * 750.0;
  } else {
    sigma_ftps = poe;
    scale_ft = 1750.0;  // isotropic: L_u = L_v = L_w (MIL-F-8785C, 3.7.2.1)
  }
  DrydenParameters p;
  p.sigma_mps = Vec3::Constant(sigma_ftps / kFeetPerMetre);
  p.scale_m = Vec3::Constant(scale_ft / kFeetPerMetre);
  return p;
}

Vec3 GustGains(const GustResponse& r, double airspeed_mps) {
  const double k = r.air_density_kgpm3 * airspeed_mps * r.wing_area_m2 / r.mass_kg;
  return Vec3(k * r.drag_coefficient, -0.5 * k * r.side_force_slope_per_rad, 0.5 * k * r.lift_slope_per_rad);
}

DrydenAxisFilter MakeDrydenFilter(int order, double sigma_mps, double scale_m, double airspeed_mps,
                                  double interval_s) {
  if (!(scale_m > 0.0) || !(airspeed_mps > 0.0) || !(interval_s > 0.0) || !(sigma_mps >= 0.0)) {
    throw std::invalid_argument("Dryden filter: expected sigma >= 0 and L, V, interval > 0");
  }
  const double a = airspeed_mps / scale_m;  // the filter's pole, V / L (rad/s)
  const double decay = std::exp(-a * interval_s);
  DrydenAxisFilter f;
  f.order = order;
  if (order == 1) {
    // x' = -a x + n (unit white noise): stationary variance 1 / (2a).
    const double p = 1.0 / (2.0 * a);
    f.phi(0, 0) = decay;
    f.noise(0, 0) = std::sqrt(p * (1.0 - decay * decay));
    f.start(0, 0) = std::sqrt(p);
    f.out(0) = sigma_mps / std::sqrt(p);
    if (!std::isfinite(f.noise(0, 0)) || !std::isfinite(f.start(0, 0)) || !std::isfinite(f.out(0))) {
      throw std::invalid_argument("Dryden filter: V / L = " + std::to_string(a) + " rad/s is out of what doubles resolve");
    }
    return f;
  }
  if (order != 2) throw std::invalid_argument("Dryden filter: order must be 1 or 2");
  // x1' = -a x1 + x2, x2' = -a x2 + n: X1 = N / (s + a)^2, X2 = N / (s + a),
  // and (1 - sqrt 3) x1 + (sqrt 3 / a) x2 = (1 + sqrt(3) s / a) N / (s + a)^2,
  // the Dryden v/w form. Lyapunov A P + P A^T + B B^T = 0 for this A, B:
  // p22 = 1 / (2a), p12 = 1 / (4a^2), p11 = 1 / (4a^3).
  Eigen::Matrix2d p;
  p << 1.0 / (4.0 * a * a * a), 1.0 / (4.0 * a * a), 1.0 / (4.0 * a * a), 1.0 / (2.0 * a);
  f.phi << decay, decay * interval_s, 0.0, decay;  // exp(A dt) = exp(-a dt) (I + [0 1; 0 0] dt)
  f.noise = LowerCholesky(p - f.phi * p * f.phi.transpose(), "the step noise covariance");
  f.start = LowerCholesky(p, "the stationary covariance");
  const Eigen::RowVector2d shape(1.0 - std::sqrt(3.0), std::sqrt(3.0) / a);
  f.out = shape * (sigma_mps / std::sqrt(shape * p * shape.transpose()));
  if (!f.phi.allFinite() || !f.noise.allFinite() || !f.start.allFinite() || !f.out.allFinite()) {
    throw std::invalid_argument("Dryden filter: V / L = " + std::to_string(a) + " rad/s over " +
                                std::to_string(interval_s) + " s is out of what doubles resolve");
  }
  return f;
}

DrydenTurbulence::DrydenTurbulence(const DrydenParameters& p, double airspeed_mps, const GustResponse& response,
                                   double interval_s, uint64_t seed)
    : gains_(GustGains(response, airspeed_mps)), interval_s_(interval_s), seed_(seed) {
  for (int axis = 0; axis < 3; ++axis) {
    filter_[axis] = MakeDrydenFilter(axis == 0 ? 1 : 2, p.sigma_mps[axis], p.scale_m[axis], airspeed_mps, interval_s);
    state_[axis].setZero();
  }
}

double DrydenTurbulence::Normal(int axis, int component, long k) const {
  // A draw of (seed, axis, component, k) only.
  const uint64_t key = static_cast<uint64_t>(k) * 8u + static_cast<uint64_t>(axis) * 2u + static_cast<uint64_t>(component);
  return NormalDraw(seed_, key);
}

Vec3 DrydenTurbulence::Sample(long k) const {
  const long oldest = next_ - static_cast<long>(recent_.size());
  if (k < oldest) {  // before what is kept: start over (the same numbers again)
    next_ = 0;
    recent_.clear();
  }
  while (next_ <= k) {
    Vec3 y;
    for (int axis = 0; axis < 3; ++axis) {
      const DrydenAxisFilter& f = filter_[axis];
      const Eigen::Vector2d z(Normal(axis, 0, next_), f.order == 2 ? Normal(axis, 1, next_) : 0.0);
      state_[axis] = next_ == 0 ? Eigen::Vector2d(f.start * z) : Eigen::Vector2d(f.phi * state_[axis] + f.noise * z);
      y[axis] = f.out * state_[axis];
    }
    recent_.push_back(y);
    if (recent_.size() > 2 * kKeptSamples) recent_.erase(recent_.begin(), recent_.begin() + kKeptSamples);
    ++next_;
  }
  return recent_[recent_.size() - static_cast<size_t>(next_ - k)];
}

Vec3 DrydenTurbulence::Gust(double t_s) const {
  const double x = std::max(0.0, t_s) / interval_s_;
  const double k = std::floor(x);
  const double frac = x - k;
  std::lock_guard<std::mutex> lock(mu_);
  const Vec3 a = Sample(static_cast<long>(k));
  if (frac == 0.0) return a;
  const Vec3 b = Sample(static_cast<long>(k) + 1);
  return (1.0 - frac) * a + frac * b;
}

Vec3 DrydenTurbulence::Evaluate(double t_s) const { return gains_.cwiseProduct(Gust(t_s)); }

}  // namespace swarm::core
