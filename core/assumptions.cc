#include "core/assumptions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/formation.h"

namespace swarm::core {
namespace {

// b is computed from p'' through R^T, so a bound met exactly (the paper's
// |b_l| <= 0.2 for an amplitude of 0.2) comes out a few ulps over it.
constexpr double kRelativeSlack = 1e-9;
constexpr double kAbsoluteSlack = 1e-12;

bool Exceeds(double value, double bound) { return value > bound * (1.0 + kRelativeSlack) + kAbsoluteSlack; }

// |value| / bound; a zero bound exceeded is infinitely exceeded.
double Ratio(double value, double bound) {
  if (bound > 0.0) return value / bound;
  return Exceeds(value, bound) ? std::numeric_limits<double>::infinity() : 0.0;
}

const char* const kBoundNames[3] = {"delta", "delta_dot", "omega"};

}  // namespace

Vec3 SeenDisturbance(const Measurement& m) {
  // Eq. (13) with p'' for tau: the Gamma that would explain p'', less the one flown.
  return GammaFromTau(WindToNed(m.chi_rad, m.gamma_rad), m.a_mps2) - GammaFromInputs(m.inputs_held);
}

double WindFrameRate(const Vec3& v, const Vec3& a) {
  const double h2 = v.x() * v.x() + v.y() * v.y();
  const double v2 = h2 + v.z() * v.z();
  if (h2 <= 0.0 || v2 <= 0.0) return 0.0;
  const double h = std::sqrt(h2);
  // chi = atan2(v_y, v_x); gamma = asin(-v_z / |v|) (z down, gamma positive up).
  const double chi_dot = (v.x() * a.y() - v.y() * a.x()) / h2;
  const double gamma_dot = -(a.z() * v2 - v.z() * v.dot(a)) / (v2 * h);
  return std::hypot(chi_dot, gamma_dot);
}

double AssumptionFigures::worst_ratio() const { return std::max({worst_b_ratio, worst_b_dot_ratio, worst_omega_ratio}); }

AssumptionCheck::AssumptionCheck(std::vector<int> vehicle_ids, double control_period_s, const WindFrameBounds* bounds)
    : ids_(std::move(vehicle_ids)),
      period_(control_period_s),
      checked_(bounds != nullptr),
      bounds_(bounds != nullptr ? *bounds : WindFrameBounds{}),
      v_(ids_.size()) {
  SWARM_ASSERT(control_period_s > 0.0);
}

namespace {
std::vector<int> VehicleIds(const Scenario& s) {
  std::vector<int> ids;
  for (const VehicleSpec& v : s.vehicles) ids.push_back(v.id);
  return ids;
}
}  // namespace

AssumptionCheck::AssumptionCheck(const Scenario& s)
    : AssumptionCheck(VehicleIds(s), s.timing.control_period_s, s.has_bounds ? &s.bounds : nullptr) {}

std::vector<std::string> AssumptionCheck::Add(size_t index, long step, double t_s, const Vec3& b, const Vec3& v_mps,
                                              const Vec3& a_mps2) {
  SWARM_ASSERT(index < v_.size());
  PerVehicle& pv = v_[index];
  if (step <= pv.last_step) return {};
  const bool has_rate = pv.last_step == step - 1;
  const Vec3 b_dot = has_rate ? Vec3((b - pv.last_b) / period_) : Vec3::Zero();
  pv.last_step = step;
  pv.last_b = b;
  const double omega = WindFrameRate(v_mps, a_mps2);
  max_b_ = max_b_.cwiseMax(b.cwiseAbs());
  if (has_rate) max_b_dot_ = max_b_dot_.cwiseMax(b_dot.cwiseAbs());
  max_omega_ = std::max(max_omega_, omega);
  std::vector<std::string> news;
  if (!checked_) return news;
  // Per bound: the worst axis (ratio), whether it exceeds, and what to say.
  for (int kind = 0; kind < 3; ++kind) {
    if (kind == 1 && !has_rate) continue;
    double ratio = 0.0, value = 0.0, bound = 0.0;
    int axis = -1;
    bool exceeded = false;
    if (kind == 2) {
      value = omega;
      bound = bounds_.omega_radps;
      ratio = Ratio(value, bound);
      exceeded = Exceeds(value, bound);
    } else {
      const Vec3& x = kind == 0 ? b : b_dot;
      const Vec3& d = kind == 0 ? bounds_.delta : bounds_.delta_dot;
      for (int l = 0; l < 3; ++l) {
        const double r = Ratio(std::abs(x[l]), d[l]);
        const bool e = Exceeds(std::abs(x[l]), d[l]);
        if (axis < 0 || (e && !exceeded) || (e == exceeded && r > ratio)) {
          axis = l, ratio = r, value = std::abs(x[l]), bound = d[l], exceeded = e;
        }
      }
    }
    pv.worst[kind] = std::max(pv.worst[kind], ratio);
    if (!exceeded) continue;
    ++pv.steps[kind];
    if (pv.first_t[kind] >= 0.0) continue;
    pv.first_t[kind] = t_s;
    if (++warned_ > kMaxWarnings) {
      if (warned_ == kMaxWarnings + 1) {
        news.emplace_back("more bounds exceeded than the " + std::to_string(kMaxWarnings) +
                          " warned of: summary.json's assumptions lists every vehicle and bound");
      }
      continue;
    }
    static const char* const kAxes = "xyz";
    char buf[320];
    if (kind == 2) {
      std::snprintf(buf, sizeof buf,
                    "vehicle %d: the wind frame turns at |omega| = %.6g rad/s, above Omega = %.6g (the bound "
                    "Eq. 43 carries the disturbance with) at t = %.6g s: the Eq. 57 guarantee does not cover the run "
                    "from here",
                    ids_[index], value, bound, t_s);
    } else {
      std::snprintf(buf, sizeof buf,
                    "vehicle %d: |b%s_%c| = %.6g %s, above %s_%c = %.6g (Eq. %d) at t = %.6g s: the Eq. 57 guarantee "
                    "does not cover the run from here",
                    ids_[index], kind == 0 ? "" : "'", kAxes[axis], value, kind == 0 ? "m/s^2" : "m/s^3",
                    kind == 0 ? "delta" : "delta~", kAxes[axis], bound, kind == 0 ? 38 : 39, t_s);
    }
    news.emplace_back(buf);
  }
  return news;
}

AssumptionFigures AssumptionCheck::Figures() const {
  AssumptionFigures f;
  f.checked = checked_;
  f.bounds = bounds_;
  f.max_abs_b = max_b_;
  f.max_abs_b_dot = max_b_dot_;
  f.max_omega_radps = max_omega_;
  if (!checked_) return f;
  for (size_t i = 0; i < v_.size(); ++i) {
    const PerVehicle& pv = v_[i];
    f.worst_b_ratio = std::max(f.worst_b_ratio, pv.worst[0]);
    f.worst_b_dot_ratio = std::max(f.worst_b_dot_ratio, pv.worst[1]);
    f.worst_omega_ratio = std::max(f.worst_omega_ratio, pv.worst[2]);
    for (int kind = 0; kind < 3; ++kind) {
      if (pv.first_t[kind] < 0.0) continue;
      f.violations.push_back({ids_[i], kBoundNames[kind], pv.first_t[kind], pv.worst[kind],
                              static_cast<double>(pv.steps[kind]) * period_});
    }
  }
  return f;
}

}  // namespace swarm::core
