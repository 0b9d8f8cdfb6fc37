// core/wind.h: Dryden turbulence. The intensities and scale lengths are the
// MIL-F-8785C low-altitude formulas; the sampled gusts have the Dryden
// variance and correlation functions (long samples against the formulas);
// the numbers depend on the seed only, also when evaluated out of order.
#include "core/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace swarm::core {
namespace {

constexpr double kKnot = 1852.0 / 3600.0;

TEST(WindTest, LowAltitudeIntensitiesAndScaleLengthsFollowTheHandbook) {
  // h = 100 ft = 30.48 m, moderate (W20 = 30 knots): sigma_w = 3 knots,
  // f = 0.177 + 0.0823 = 0.2593, L_u = 100 / f^1.2 ft, sigma_u = sigma_w / f^0.4.
  const DrydenParameters p = LowAltitudeDryden(30.48, TurbulenceLevel::kModerate);
  const double f = 0.177 + 0.000823 * 100.0;
  EXPECT_NEAR(p.sigma_mps.z(), 3.0 * kKnot, 1e-12);
  EXPECT_NEAR(p.sigma_mps.x(), 3.0 * kKnot / std::pow(f, 0.4), 1e-12);
  EXPECT_EQ(p.sigma_mps.x(), p.sigma_mps.y());
  EXPECT_NEAR(p.scale_m.z(), 30.48, 1e-9);
  EXPECT_NEAR(p.scale_m.x(), 100.0 / std::pow(f, 1.2) * 0.3048, 1e-9);
  // Light and severe scale sigma by W20 (15, 45 knots), not L.
  const DrydenParameters light = LowAltitudeDryden(30.48, TurbulenceLevel::kLight);
  const DrydenParameters severe = LowAltitudeDryden(30.48, TurbulenceLevel::kSevere);
  EXPECT_NEAR(light.sigma_mps.z() * 3.0, severe.sigma_mps.z(), 1e-12);
  EXPECT_EQ(light.scale_m, severe.scale_m);
  // Outside 10-1000 ft the low-altitude model does not apply.
  EXPECT_THROW(LowAltitudeDryden(2.0, TurbulenceLevel::kLight), std::invalid_argument);
  EXPECT_THROW(LowAltitudeDryden(400.0, TurbulenceLevel::kLight), std::invalid_argument);
}

// Above 1000 ft (MIL-F-8785C 3.7.2.1 and Fig. 7): isotropic, L = 1750 ft,
// sigma from the probability of exceedance curves; linear from the
// low-altitude model between 1000 and 2000 ft, so both meet it there.
TEST(WindTest, MediumAndHighAltitudeIntensitiesFollowTheSpecificationAndJoinTheLowAltitudeModel) {
  constexpr double kFt = 0.3048;
  for (TurbulenceLevel level : {TurbulenceLevel::kLight, TurbulenceLevel::kModerate, TurbulenceLevel::kSevere}) {
    // At 1000 ft: the low-altitude model (every sigma 0.1 W20, every L 1000 ft).
    const DrydenParameters low = LowAltitudeDryden(1000.0 * kFt - 1e-9, level);
    const DrydenParameters at = DrydenAtAltitude(1000.0 * kFt, level);
    EXPECT_LT((low.sigma_mps - at.sigma_mps).norm(), 1e-6);
    EXPECT_LT((low.scale_m - at.scale_m).norm(), 1e-6);
    // At and above 2000 ft: L = 1750 ft on every axis, the same sigma on every axis.
    const DrydenParameters mid = DrydenAtAltitude(2000.0 * kFt, level);
    const DrydenParameters high = DrydenAtAltitude(2000.0 * kFt + 1e-6, level);
    EXPECT_NEAR(mid.scale_m.x(), 1750.0 * kFt, 1e-9);
    EXPECT_LT((high.scale_m - Vec3::Constant(1750.0 * kFt)).norm(), 1e-9);
    EXPECT_LT((mid.sigma_mps - high.sigma_mps).norm(), 1e-6);
    EXPECT_EQ(high.sigma_mps.x(), high.sigma_mps.z());
  }
  // Fig. 7 at its altitudes: moderate 8.0 ft/s at 15000 ft, severe 23.6 at
  // 7500 ft, light 0 above 45000 ft; between them linear.
  EXPECT_NEAR(DrydenAtAltitude(15000.0 * kFt, TurbulenceLevel::kModerate).sigma_mps.z(), 8.0 * kFt, 1e-9);
  EXPECT_NEAR(DrydenAtAltitude(7500.0 * kFt, TurbulenceLevel::kSevere).sigma_mps.z(), 23.6 * kFt, 1e-9);
  EXPECT_EQ(DrydenAtAltitude(50000.0 * kFt, TurbulenceLevel::kLight).sigma_mps, Vec3::Zero());
  EXPECT_NEAR(DrydenAtAltitude(20000.0 * kFt, TurbulenceLevel::kModerate).sigma_mps.z(), 0.5 * (8.0 + 6.6) * kFt, 1e-9);
  // Severe above moderate above light, at every altitude of the table.
  for (double h_ft = 2500.0; h_ft <= 80000.0; h_ft += 2500.0) {
    const double l = DrydenAtAltitude(h_ft * kFt, TurbulenceLevel::kLight).sigma_mps.z();
    const double m = DrydenAtAltitude(h_ft * kFt, TurbulenceLevel::kModerate).sigma_mps.z();
    const double v = DrydenAtAltitude(h_ft * kFt, TurbulenceLevel::kSevere).sigma_mps.z();
    EXPECT_LE(l, m) << h_ft;
    EXPECT_LT(m, v) << h_ft;
  }
  EXPECT_THROW(DrydenAtAltitude(80001.0 * kFt, TurbulenceLevel::kLight), std::invalid_argument);
  EXPECT_THROW(DrydenAtAltitude(2.0, TurbulenceLevel::kLight), std::invalid_argument);
}

TEST(WindTest, TheFiltersOutputHasTheStationaryVarianceSigmaSquared) {
  for (int order : {1, 2}) {
    for (double dt : {0.001, 0.01, 0.5}) {
      const DrydenAxisFilter f = MakeDrydenFilter(order, 1.7, 200.0, 25.0, dt);
      const Eigen::Matrix2d p = f.start * f.start.transpose();
      EXPECT_NEAR(f.out * p * f.out.transpose(), 1.7 * 1.7, 1e-9) << "order " << order << ", dt " << dt;
      // Stationary: Phi P Phi^T + Q = P.
      const Eigen::Matrix2d q = f.noise * f.noise.transpose();
      EXPECT_LT((f.phi * p * f.phi.transpose() + q - p).norm(), 1e-9 * p.norm());
    }
  }
}

// The sample mean of x(t) x(t + lag) over a long run, lag a multiple of dt.
double Correlation(const std::vector<double>& x, size_t lag) {
  double sum = 0.0;
  for (size_t k = 0; k + lag < x.size(); ++k) sum += x[k] * x[k + lag];
  return sum / static_cast<double>(x.size() - lag);
}

TEST(WindTest, LongSamplesHaveTheDrydenVarianceAndCorrelationFunctions) {
  // V / L = 0.25 rad/s: a correlation time of 4 s; 20 seeds x 2000 s is
  // 10000 correlation times, so the relative standard error of a variance
  // estimate is about sqrt(2 / 10000) = 1.4 %: 5 % is over 3 standard errors.
  const double v = 25.0, l = 100.0, dt = 0.05, sigma = 1.3;
  DrydenParameters p;
  p.sigma_mps = Vec3::Constant(sigma);
  p.scale_m = Vec3::Constant(l);
  const size_t n = static_cast<size_t>(2000.0 / dt);
  const std::vector<double> taus = {0.0, 1.0, 4.0, 8.0};
  std::vector<double> r_u(taus.size(), 0.0), r_v(taus.size(), 0.0);
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    const DrydenTurbulence t(p, v, GustResponse(), dt, static_cast<uint64_t>(seed));
    std::vector<double> u(n), w(n);
    for (size_t k = 0; k < n; ++k) {
      const Vec3 g = t.Gust(static_cast<double>(k) * dt);
      u[k] = g.x();
      w[k] = g.z();
    }
    for (size_t j = 0; j < taus.size(); ++j) {
      const size_t lag = static_cast<size_t>(std::lround(taus[j] / dt));
      r_u[j] += Correlation(u, lag) / seeds;
      r_v[j] += Correlation(w, lag) / seeds;
    }
  }
  for (size_t j = 0; j < taus.size(); ++j) {
    const double x = v * taus[j] / l;
    const double want_u = sigma * sigma * std::exp(-x);
    const double want_v = sigma * sigma * (1.0 - 0.5 * x) * std::exp(-x);
    EXPECT_NEAR(r_u[j], want_u, 0.05 * sigma * sigma) << "R_u(" << taus[j] << " s)";
    EXPECT_NEAR(r_v[j], want_v, 0.05 * sigma * sigma) << "R_w(" << taus[j] << " s)";
  }
  // The v/w form crosses zero at V tau / L = 2 (tau = 8 s here) and is
  // negative beyond: the shape differs from the u form's.
  EXPECT_LT(std::abs(r_v[3]), 0.05 * sigma * sigma);
}

TEST(WindTest, NumbersDependOnTheSeedOnlyAndAreTheSameOutOfOrder) {
  const DrydenParameters p = LowAltitudeDryden(100.0, TurbulenceLevel::kModerate);
  const DrydenTurbulence a(p, 25.0, GustResponse(), 0.01, 7), b(p, 25.0, GustResponse(), 0.01, 7),
      c(p, 25.0, GustResponse(), 0.01, 8);
  std::vector<Vec3> forward;
  for (int k = 0; k < 5000; ++k) forward.push_back(a.Evaluate(k * 0.0037));
  // b: backwards (each earlier time starts it over past what it keeps).
  for (int k = 4999; k >= 0; k -= 97) EXPECT_EQ(b.Evaluate(k * 0.0037), forward[static_cast<size_t>(k)]) << k;
  EXPECT_NE(c.Evaluate(1.0), a.Evaluate(1.0));
  // Continuous: linear between samples.
  const Vec3 g0 = a.Gust(1.00), g1 = a.Gust(1.01), mid = a.Gust(1.005);
  EXPECT_LT((mid - 0.5 * (g0 + g1)).norm(), 1e-12);
}

TEST(WindTest, GustGainsTurnGustsIntoWindFrameAccelerations) {
  GustResponse r;
  const Vec3 k = GustGains(r, 25.0);
  const double rho_v_s_m = 1.225 * 25.0 * 0.55 / 13.5;
  EXPECT_NEAR(k.x(), rho_v_s_m * 0.043, 1e-12);        // a tailwind gust lowers the drag: forward
  EXPECT_NEAR(k.y(), rho_v_s_m * 0.98 / 2.0, 1e-12);   // air moving right pushes right (C_Y_beta < 0)
  EXPECT_NEAR(k.z(), rho_v_s_m * 5.61 / 2.0, 1e-12);   // a downward gust pushes down
  DrydenParameters p;
  p.sigma_mps = Vec3(1.0, 1.0, 1.0);
  p.scale_m = Vec3(50.0, 50.0, 50.0);
  const DrydenTurbulence t(p, 25.0, r, 0.01, 3);
  EXPECT_EQ(t.Evaluate(2.5), k.cwiseProduct(t.Gust(2.5)));
}

TEST(WindTest, BadParametersAreRefused) {
  EXPECT_THROW(MakeDrydenFilter(1, 1.0, 0.0, 25.0, 0.01), std::invalid_argument);
  EXPECT_THROW(MakeDrydenFilter(2, 1.0, 100.0, -1.0, 0.01), std::invalid_argument);
  EXPECT_THROW(MakeDrydenFilter(2, -1.0, 100.0, 25.0, 0.01), std::invalid_argument);
  EXPECT_THROW(MakeDrydenFilter(3, 1.0, 100.0, 25.0, 0.01), std::invalid_argument);
  // In range, but beyond doubles: V / L = 1e-306 rad/s.
  EXPECT_THROW(MakeDrydenFilter(2, 1.0, 1e6, 1e-300, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::core
