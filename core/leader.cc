#include "core/leader.h"
#include "core/constants.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {
namespace {

// 16-point Gauss-Legendre nodes and weights on [-1, 1] (positive half).
constexpr double kGlX[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                            0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                            0.9445750230732326, 0.9894009349916499};
constexpr double kGlW[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                            0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                            0.0622535239386479, 0.0271524594117541};
constexpr int kPanelsPerPeriod = 16;

}  // namespace

void FlightAngles(const PointKinematics& k, LeaderState* out) {
  const Vec3& v = k.v_mps;
  const Vec3& a = k.a_mps2;
  const Vec3& j = k.j_mps3;
  const double vh2 = v.x() * v.x() + v.y() * v.y();
  const double vh = std::sqrt(vh2);
  if (vh <= 1e-9) {
    throw std::invalid_argument("leader horizontal speed is zero: course angle undefined");
  }
  // chi = atan2(vy, vx)
  const double cross = v.x() * a.y() - v.y() * a.x();
  const double cross_dot = v.x() * j.y() - v.y() * j.x();
  const double vh2_dot = 2.0 * (v.x() * a.x() + v.y() * a.y());
  out->chi_rad = std::atan2(v.y(), v.x());
  out->chi_dot_radps = cross / vh2;
  out->chi_ddot_radps2 = (cross_dot * vh2 - cross * vh2_dot) / (vh2 * vh2);
  // gamma = atan2(N, D), N = -vz, D = V_h
  const double n = -v.z(), n_dot = -a.z(), n_ddot = -j.z();
  const double d = vh;
  const double d_dot = (v.x() * a.x() + v.y() * a.y()) / vh;
  const double d_ddot =
      (a.x() * a.x() + a.y() * a.y() + v.x() * j.x() + v.y() * j.y() - d_dot * d_dot) / vh;
  const double q = d * d + n * n;
  const double num = d * n_dot - n * d_dot;
  const double num_dot = d * n_ddot - n * d_ddot;
  const double q_dot = 2.0 * (d * d_dot + n * n_dot);
  out->gamma_rad = std::atan2(n, d);
  out->gamma_dot_radps = num / q;
  out->gamma_ddot_radps2 = (num_dot * q - num * q_dot) / (q * q);
}

// ---- PaperTrajectory --------------------------------------------------------

PaperTrajectory::PaperTrajectory(double x0_m, double vx_mps, double y_amplitude_m,
                                 double y_omega_radps, double gamma_rad, double z0_m)
    : x0_m_(x0_m),
      vx_mps_(vx_mps),
      ay_m_(y_amplitude_m),
      wy_radps_(y_omega_radps),
      tan_gamma_(std::tan(gamma_rad)),
      z0_m_(z0_m) {
  if (!(std::abs(gamma_rad) < kPi / 2)) {
    throw std::invalid_argument("paper leader: |gamma| must be below pi/2, got " +
                                std::to_string(gamma_rad));
  }
  if (ay_m_ != 0.0 && wy_radps_ != 0.0) {
    // V_h depends on sin^2(w t): period pi / |w|.
    period_s_ = kPi / std::abs(wy_radps_);
    panel_s_ = period_s_ / kPanelsPerPeriod;
    panel_integral_.resize(kPanelsPerPeriod + 1, 0.0);
    for (int i = 0; i < kPanelsPerPeriod; ++i) {
      panel_integral_[i + 1] = panel_integral_[i] + GaussLegendre(i * panel_s_, (i + 1) * panel_s_);
    }
  }
}

double PaperTrajectory::HorizontalSpeed(double t_s) const {
  const double vy = -ay_m_ * wy_radps_ * std::sin(wy_radps_ * t_s);
  return std::sqrt(vx_mps_ * vx_mps_ + vy * vy);
}

double PaperTrajectory::GaussLegendre(double a, double b) const {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  double sum = 0.0;
  for (int i = 0; i < 8; ++i) {
    sum += kGlW[i] * (HorizontalSpeed(mid - half * kGlX[i]) + HorizontalSpeed(mid + half * kGlX[i]));
  }
  return sum * half;
}

double PaperTrajectory::IntegralOfHorizontalSpeed(double t_s) const {
  if (period_s_ == 0.0) return HorizontalSpeed(0.0) * t_s;
  const double periods = std::floor(t_s / period_s_);
  const double rem = t_s - periods * period_s_;
  int panel = static_cast<int>(rem / panel_s_);
  if (panel >= kPanelsPerPeriod) panel = kPanelsPerPeriod - 1;
  if (panel < 0) panel = 0;
  return periods * panel_integral_[kPanelsPerPeriod] + panel_integral_[panel] +
         GaussLegendre(panel * panel_s_, rem);
}

PointKinematics PaperTrajectory::Evaluate(double t_s) const {
  PointKinematics k;
  const double w = wy_radps_;
  const double sn = std::sin(w * t_s), cs = std::cos(w * t_s);
  k.p_m.x() = x0_m_ + vx_mps_ * t_s;
  k.v_mps.x() = vx_mps_;
  k.p_m.y() = ay_m_ * cs;
  k.v_mps.y() = -ay_m_ * w * sn;
  k.a_mps2.y() = -ay_m_ * w * w * cs;
  k.j_mps3.y() = ay_m_ * w * w * w * sn;
  // V_h and its derivatives (vx constant, ax = jx = 0).
  const double vh = std::sqrt(vx_mps_ * vx_mps_ + k.v_mps.y() * k.v_mps.y());
  const double vh_dot = k.v_mps.y() * k.a_mps2.y() / vh;
  const double vh_ddot =
      (k.a_mps2.y() * k.a_mps2.y() + k.v_mps.y() * k.j_mps3.y() - vh_dot * vh_dot) / vh;
  // Erratum 8: z' = -V_h tan(gamma0), z(0) = z0.
  k.p_m.z() = z0_m_ - tan_gamma_ * IntegralOfHorizontalSpeed(t_s);
  k.v_mps.z() = -tan_gamma_ * vh;
  k.a_mps2.z() = -tan_gamma_ * vh_dot;
  k.j_mps3.z() = -tan_gamma_ * vh_ddot;
  return k;
}

// ---- StraightTrajectory -----------------------------------------------------

StraightTrajectory::StraightTrajectory(const Vec3& p0_m, double speed_mps, double chi_rad,
                                       double gamma_rad)
    : p0_m_(p0_m),
      v_mps_(speed_mps * Vec3(std::cos(gamma_rad) * std::cos(chi_rad),
                              std::cos(gamma_rad) * std::sin(chi_rad), -std::sin(gamma_rad))) {
  if (!(speed_mps > 0.0)) {
    throw std::invalid_argument("straight leader: speed must be > 0, got " +
                                std::to_string(speed_mps));
  }
}

PointKinematics StraightTrajectory::Evaluate(double t_s) const {
  PointKinematics k;
  k.p_m = p0_m_ + v_mps_ * t_s;
  k.v_mps = v_mps_;
  return k;
}

// ---- HelixTrajectory --------------------------------------------------------

HelixTrajectory::HelixTrajectory(const Vec3& center_m, double radius_m,
                                 double horizontal_speed_mps, double gamma_rad, int direction,
                                 double phase_rad)
    : center_m_(center_m), radius_m_(radius_m), phase_rad_(phase_rad) {
  if (!(radius_m > 0.0) || !(horizontal_speed_mps > 0.0)) {
    throw std::invalid_argument("helix leader: radius and speed must be > 0");
  }
  if (direction != 1 && direction != -1) {
    throw std::invalid_argument("helix leader: direction must be +1 or -1, got " +
                                std::to_string(direction));
  }
  rate_radps_ = direction * horizontal_speed_mps / radius_m;
  climb_rate_mps_ = horizontal_speed_mps * std::tan(gamma_rad);
}

PointKinematics HelixTrajectory::Evaluate(double t_s) const {
  PointKinematics k;
  const double th = phase_rad_ + rate_radps_ * t_s;
  const double c = std::cos(th), s = std::sin(th), r = radius_m_, w = rate_radps_;
  k.p_m = center_m_ + Vec3(r * c, r * s, -climb_rate_mps_ * t_s);
  k.v_mps = Vec3(-r * w * s, r * w * c, -climb_rate_mps_);
  k.a_mps2 = Vec3(-r * w * w * c, -r * w * w * s, 0.0);
  k.j_mps3 = Vec3(r * w * w * w * s, -r * w * w * w * c, 0.0);
  return k;
}

// ---- WaypointTrajectory -----------------------------------------------------

WaypointTrajectory::WaypointTrajectory(std::vector<double> times_s, std::vector<Vec3> points_m)
    : t_(std::move(times_s)), p_(std::move(points_m)) {
  const size_t n = t_.size();
  if (n < 2 || p_.size() != n) {
    throw std::invalid_argument("waypoint leader: need at least 2 waypoints with one time each");
  }
  for (size_t i = 1; i < n; ++i) {
    if (!(t_[i] > t_[i - 1])) {
      throw std::invalid_argument("waypoint leader: times must increase strictly (waypoint " +
                                  std::to_string(i) + ")");
    }
  }
  // Natural cubic spline: tridiagonal system for the knot second derivatives.
  m_.assign(n, Vec3::Zero());
  if (n > 2) {
    std::vector<double> diag(n, 0.0), upper(n, 0.0);
    std::vector<Vec3> rhs(n, Vec3::Zero());
    for (size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      diag[i] = 2.0 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6.0 * ((p_[i + 1] - p_[i]) / h1 - (p_[i] - p_[i - 1]) / h0);
    }
    // Thomas algorithm on rows 1..n-2 (m_0 = m_{n-1} = 0).
    for (size_t i = 2; i + 1 < n; ++i) {
      const double lower = t_[i] - t_[i - 1];
      const double f = lower / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    for (size_t i = n - 2; i >= 1; --i) {
      m_[i] = (rhs[i] - upper[i] * m_[i + 1]) / diag[i];
      if (i == 1) break;
    }
  }
}

PointKinematics WaypointTrajectory::Evaluate(double t_s) const {
  PointKinematics k;
  const size_t n = t_.size();
  if (t_s <= t_.front() || t_s >= t_.back()) {
    // Linear extension along the end tangent.
    const bool front = t_s <= t_.front();
    const size_t i = front ? 0 : n - 2;
    const double h = t_[i + 1] - t_[i];
    const Vec3 slope = (p_[i + 1] - p_[i]) / h;
    const Vec3 v = front ? Vec3(slope - h * (2.0 * m_[0] + m_[1]) / 6.0)
                         : Vec3(slope + h * (m_[n - 2] + 2.0 * m_[n - 1]) / 6.0);
    const double tk = front ? t_.front() : t_.back();
    const Vec3& pk = front ? p_.front() : p_.back();
    k.p_m = pk + v * (t_s - tk);
    k.v_mps = v;
    return k;
  }
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (t_[mid] <= t_s ? lo : hi) = mid;
  }
  const double h = t_[hi] - t_[lo];
  const double a = (t_[hi] - t_s) / h, b = (t_s - t_[lo]) / h;
  const Vec3 &m0 = m_[lo], &m1 = m_[hi], &p0 = p_[lo], &p1 = p_[hi];
  k.p_m = a * p0 + b * p1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h / 6.0);
  k.v_mps = (p1 - p0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * (h / 6.0);
  k.a_mps2 = a * m0 + b * m1;
  k.j_mps3 = (m1 - m0) / h;
  return k;
}

LeaderState LeaderStateFromNavigation(double t_s, const Vec3& p_m, const Vec3& v_mps, const Vec3& a_mps2,
                                      const Vec3& j_mps3) {
  LeaderState s;
  s.t_s = t_s;
  s.k = PointKinematics{p_m, v_mps, a_mps2, j_mps3};
  FlightAngles(s.k, &s);
  return s;
}

// ---- Leader -----------------------------------------------------------------

Leader::Leader(std::shared_ptr<const Trajectory> trajectory, Signal roll_rad)
    : trajectory_(std::move(trajectory)), roll_rad_(std::move(roll_rad)) {
  SWARM_ASSERT(trajectory_ != nullptr);
}

LeaderState Leader::Evaluate(double t_s) const {
  LeaderState s;
  s.t_s = t_s;
  s.k = trajectory_->Evaluate(t_s);
  FlightAngles(s.k, &s);
  const SignalValue roll = roll_rad_.Evaluate(t_s);
  s.roll_rad = roll.f;
  s.roll_dot_radps = roll.f_dot;
  s.roll_ddot_radps2 = roll.f_ddot;
  return s;
}

}  // namespace swarm::core
