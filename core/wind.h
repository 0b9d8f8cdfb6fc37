// Dryden turbulence (MIL-F-8785C, as restated in MIL-HDBK-1797) as a
// wind-frame disturbance b_i(t) of Eq. (9), per vehicle and seeded.
//
// The gust velocity (u_g, v_g, w_g) along the wind-frame axes x_w, y_w, z_w
// is the output of the Dryden forming filters driven by white noise:
//   u: sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
//   v, w: sigma sqrt(L / (pi V)) (1 + sqrt(3) (L / V) s) / (1 + (L / V) s)^2
// whose one-sided spectra are, with omega the temporal frequency (rad/s),
//   Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
//   Phi_v(omega) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2
// and correlation functions
//   R_u(tau) = sigma_u^2 exp(-V tau / L_u)
//   R_v(tau) = sigma_v^2 (1 - V tau / (2 L_v)) exp(-V tau / L_v).
//
// Discretisation: each filter is sampled every sample_interval_s by its
// exact transition (x_{k+1} = Phi x_k + w_k, with w_k ~ N(0, P - Phi P Phi^T)
// and P the stationary covariance, from Lyapunov's equation), starting from
// the stationary distribution at t = 0: the samples have exactly the Dryden
// variance and correlation, whatever the interval. Between samples the gust
// is interpolated linearly. The noise of sample k is a counter-based draw of
// (seed, axis, k), so every process that evaluates a vehicle's turbulence
// gets the same numbers.
//
// Gust to acceleration (quasi-steady small perturbations at the mean
// airspeed V, attitude held; the point-mass model of Eq. 9 has no rotational
// dynamics):
//   axial, from the drag change of the airspeed change -u_g:
//     b_x = rho V S C_D u_g / m
//   lateral, from the side force of the sideslip -v_g / V:
//     b_y = -rho V S C_Y_beta v_g / (2 m)
//   vertical, from the lift change of the angle-of-attack change -w_g / V:
//     b_z = rho V S C_L_alpha w_g / (2 m)
// (b is along z_w, down: a downward gust pushes the vehicle down.)
//
// Scale lengths and intensities (low altitude, 10 ft < h < 1000 ft; h in
// feet, W20 the wind speed at 20 ft: 15, 30, 45 knots for light, moderate,
// severe):
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
// Above 2000 ft the medium/high-altitude model: isotropic, L_u = L_v = L_w =
// 1750 ft, sigma_u = sigma_v = sigma_w from the specification's probability
// of exceedance curves (Fig. 7) for light, moderate and severe turbulence
// (10^-2, 10^-3, 10^-5); between 1000 and 2000 ft both linear from one
// model to the other (DrydenAtAltitude).
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "core/disturbance.h"
#include "core/types.h"

namespace swarm::core {

enum class TurbulenceLevel { kLight, kModerate, kSevere };

// Low-altitude intensities and scale lengths (the formulas above), m/s and m.
struct DrydenParameters {
  Vec3 sigma_mps = Vec3::Zero();  // sigma_u, sigma_v, sigma_w
  Vec3 scale_m = Vec3::Zero();    // L_u, L_v, L_w
};
// The low-altitude model's range, 10 ft < h < 1000 ft.
inline constexpr double kDrydenLowAltitudeMin_m = 3.048, kDrydenLowAltitudeMax_m = 304.8;
// Throws std::invalid_argument outside (kDrydenLowAltitudeMin_m, kDrydenLowAltitudeMax_m).
DrydenParameters LowAltitudeDryden(double altitude_m, TurbulenceLevel level);
// The specification's top, 80000 ft.
inline constexpr double kDrydenMaxAltitude_m = 24384.0;
// Any altitude in (kDrydenLowAltitudeMin_m, kDrydenMaxAltitude_m]: the
// low-altitude model below 1000 ft, the medium/high-altitude one above 2000
// ft, linear between. Throws std::invalid_argument outside.
DrydenParameters DrydenAtAltitude(double altitude_m, TurbulenceLevel level);

// The aerodynamic derivatives that turn a gust into wind-frame acceleration.
struct GustResponse {
  double mass_kg = 13.5;          // small fixed-wing UAV (Aerosonde-like)
  double wing_area_m2 = 0.55;
  double air_density_kgpm3 = 1.225;
  double drag_coefficient = 0.043;   // C_D at the trim point
  double lift_slope_per_rad = 5.61;  // C_L_alpha
  double side_force_slope_per_rad = -0.98;  // C_Y_beta
};
// b per unit gust velocity, per axis (1/s): b_l = gain_l * gust_l.
Vec3 GustGains(const GustResponse& r, double airspeed_mps);

// One axis' forming filter in state-space form, discretised exactly.
struct DrydenAxisFilter {
  int order = 1;                    // 1 (u) or 2 (v, w)
  Eigen::Matrix2d phi = Eigen::Matrix2d::Zero();   // transition over one interval
  Eigen::Matrix2d noise = Eigen::Matrix2d::Zero(); // lower Cholesky factor of the step noise covariance
  Eigen::Matrix2d start = Eigen::Matrix2d::Zero(); // lower Cholesky factor of the stationary covariance
  Eigen::RowVector2d out = Eigen::RowVector2d::Zero();  // gust = out * x
};
// The filter of the u (order 1) or v/w (order 2) form for sigma, L, V and
// the interval; its output has variance sigma^2.
DrydenAxisFilter MakeDrydenFilter(int order, double sigma_mps, double scale_m, double airspeed_mps,
                                  double interval_s);

class DrydenTurbulence final : public Disturbance {
 public:
  // Throws std::invalid_argument for non-positive airspeed, scale lengths or
  // interval, or negative intensities.
  DrydenTurbulence(const DrydenParameters& p, double airspeed_mps, const GustResponse& response,
                   double interval_s, uint64_t seed);
  // b(t), wind frame (m/s^2): GustGains * Gust(t).
  Vec3 Evaluate(double t_s) const override;
  // The gust velocity (u_g, v_g, w_g) at t (m/s), t >= 0.
  Vec3 Gust(double t_s) const;
  const Vec3& gains() const { return gains_; }

 private:
  // The gust sample k (t = k * interval). Samples are made in order and the
  // newest kept; an earlier k starts over from sample 0 (same numbers).
  Vec3 Sample(long k) const;
  double Normal(int axis, int component, long k) const;

  DrydenAxisFilter filter_[3];
  Vec3 gains_;
  double interval_s_;
  uint64_t seed_;
  mutable std::mutex mu_;  // the plant integrates vehicles on several threads
  mutable long next_ = 0;  // index of the next sample to make
  mutable Eigen::Vector2d state_[3];
  mutable std::vector<Vec3> recent_;  // samples next_ - recent_.size() .. next_ - 1
};

}  // namespace swarm::core
