// The paper's assumptions, checked in simulation (issue 11): the bounds that
// Eq. (57) sizes eta from hold along the flown paper scenario, and the
// sliding variable is driven to and kept near 0 (Theorem 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/loop/engine.h"
#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {
namespace {

std::vector<StepRecord> RunPaper(LoadedScenario* s) {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  *s = LoadScenarioText(ss.str(), "paper.pbtxt");
  std::vector<StepRecord> r;
  Engine engine(s->scenario);
  engine.Run([&](const StepRecord& rec) { r.push_back(rec); });
  return r;
}

// GIVEN the paper scenario (bounds: |b_l| <= 0.2, |b_l'| <= 0.1, Omega = 0.17
// rad/s, erratum 11) WHEN flown in the engine THEN at every control step the
// wind-frame disturbance and its rate stay within delta and delta~ (the
// rate by central differences), and the wind frame's angular rate
// |omega| = sqrt(chi'^2 + gamma'^2), from the flight path angles of the
// velocity (central differences of the positions, NED), stays within Omega.
TEST(AssumptionsTest, TheBoundsOfEquation57HoldAlongThePaperFlight) {
  LoadedScenario s;
  const std::vector<StepRecord> r = RunPaper(&s);
  ASSERT_TRUE(s.scenario.has_bounds);
  const core::WindFrameBounds& b = s.scenario.bounds;
  const double dt = s.scenario.timing.control_period_s;
  double worst_b = 0.0, worst_b_dot = 0.0, worst_omega = 0.0, omega_at = 0.0;
  for (size_t k = 1; k + 1 < r.size(); ++k) {
    const double t = r[k].t_s;
    for (const core::VehicleSpec& v : s.scenario.vehicles) {
      const core::Disturbance& dist = *v.disturbance;
      const core::Vec3 d = dist.Evaluate(t), d_dot = (dist.Evaluate(t + 1e-4) - dist.Evaluate(t - 1e-4)) / 2e-4;
      worst_b = std::max(worst_b, (d.cwiseAbs().array() / b.delta.array()).maxCoeff());
      worst_b_dot = std::max(worst_b_dot, (d_dot.cwiseAbs().array() / b.delta_dot.array()).maxCoeff());
    }
    if (k < 2 || k + 2 >= r.size()) continue;
    for (size_t i = 0; i < r[k].vehicles.size(); ++i) {
      const auto angles = [&](size_t j) {
        const core::Vec3 v = (r[j + 1].vehicles[i].p_m - r[j - 1].vehicles[i].p_m) / (2 * dt);
        return std::pair<double, double>(std::atan2(v.y(), v.x()), -std::asin(v.z() / v.norm()));
      };
      const auto [chi0, gamma0] = angles(k - 1);
      const auto [chi1, gamma1] = angles(k + 1);
      const double chi_dot = std::remainder(chi1 - chi0, 2 * M_PI) / (2 * dt), gamma_dot = (gamma1 - gamma0) / (2 * dt);
      const double omega = std::hypot(chi_dot, gamma_dot);
      if (omega > worst_omega) worst_omega = omega, omega_at = r[k].t_s;
    }
  }
  std::printf("bounds: max |b_l|/delta_l %.4f, max |b_l'|/delta~_l %.4f, max |omega| %.4f rad/s at t = %.2f s "
              "(Omega %.2f)\n",
              worst_b, worst_b_dot, worst_omega, omega_at, b.omega_radps);
  EXPECT_LE(worst_b, 1.0 + 1e-12);
  EXPECT_LE(worst_b_dot, 1.0 + 1e-6);
  EXPECT_LE(worst_omega, b.omega_radps);
}

// Theorem 1: s is driven to a neighbourhood of 0 and kept there. GIVEN the
// paper scenario WHEN flown THEN over 60-100 s the largest |s| of any vehicle
// and axis is below 2 % of its largest value over the first 5 s, and the
// RMS of s over 60-100 s below 1 % of it.
TEST(AssumptionsTest, TheSlidingVariableIsKeptNearZero) {
  LoadedScenario s;
  const std::vector<StepRecord> r = RunPaper(&s);
  double early = 0.0, late = 0.0, late_sq = 0.0;
  long count = 0;
  for (const StepRecord& rec : r) {
    for (const VehicleSample& v : rec.vehicles) {
      const double m = v.s.cwiseAbs().maxCoeff();
      if (rec.t_s <= 5.0) early = std::max(early, m);
      if (rec.t_s >= 60.0) {
        late = std::max(late, m);
        late_sq += v.s.squaredNorm() / 3;
        ++count;
      }
    }
  }
  const double rms = std::sqrt(late_sq / count);
  std::printf("s: max |s| over 0-5 s %.4f, over 60-100 s %.5f (ratio %.5f), RMS 60-100 s %.5f (ratio %.5f)\n", early,
              late, late / early, rms, rms / early);
  EXPECT_GT(early, 1.0);
  EXPECT_LT(late, 0.02 * early);
  EXPECT_LT(rms, 0.01 * early);
}

}  // namespace
}  // namespace swarm::engine
