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

// The running check (core/assumptions.h) that swarm sim and the DDS monitor
// write to summary.json. GIVEN the paper scenario WHEN flown THEN the
// engine's check agrees with the first test's independent computation: the
// bounds hold at every step, |b_l| reaches delta_l (an amplitude of 0.2 for
// delta = 0.2: a ratio within 1e-6 of 1), |b_l'| delta~_l within 1e-3, and
// |omega| stays below Omega; no violation is listed.
TEST(AssumptionsTest, TheRunningCheckFindsThePaperWithinItsBounds) {
  LoadedScenario s;
  std::vector<std::string> warnings;
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  s = LoadScenarioText(ss.str(), "paper.pbtxt");
  Engine engine(s.scenario);
  engine.set_warn([&](const std::string& w) { warnings.push_back(w); });
  engine.Run([](const StepRecord&) {});
  const core::AssumptionFigures a = engine.assumptions();
  std::printf("check: |b|/delta %.9f, |b'|/delta~ %.6f, |omega|/Omega %.4f (max |omega| %.4f rad/s)\n",
              a.worst_b_ratio, a.worst_b_dot_ratio, a.worst_omega_ratio, a.max_omega_radps);
  ASSERT_TRUE(a.checked);
  EXPECT_TRUE(a.held());
  EXPECT_TRUE(a.violations.empty());
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_NEAR(a.worst_b_ratio, 1.0, 1e-6);
  EXPECT_NEAR(a.worst_b_dot_ratio, 1.0, 1e-3);
  EXPECT_GT(a.worst_omega_ratio, 0.1);  // it turns: the check sees the rate
  EXPECT_LT(a.worst_omega_ratio, 1.0);
  EXPECT_NEAR(a.max_abs_b.maxCoeff(), s.scenario.bounds.delta.maxCoeff(), 1e-6);
}

// GIVEN the paper scenario with bounds the flight breaks (delta_y = 0.1
// below the amplitude 0.2, Omega = 0.01) WHEN flown THEN the check lists, for
// every vehicle, delta and omega violated, with the first time the value
// exceeded the bound and the time spent above it, warns once per vehicle and
// bound as the run goes (naming the vehicle, the axis and the equation), and
// delta_dot, still within its bound, is not listed.
TEST(AssumptionsTest, TheRunningCheckNamesEachViolation) {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  LoadedScenario s = LoadScenarioText(ss.str(), "paper.pbtxt");
  s.scenario.bounds.delta.y() = 0.1;
  s.scenario.bounds.omega_radps = 0.01;
  Engine engine(s.scenario);
  std::vector<std::string> warnings;
  engine.set_warn([&](const std::string& w) { warnings.push_back(w); });
  engine.Run([](const StepRecord&) {});
  const core::AssumptionFigures a = engine.assumptions();
  const size_t n = s.scenario.vehicles.size();
  EXPECT_FALSE(a.held());
  for (const core::AssumptionFigures::Violation& v : a.violations) std::printf("violation: vehicle %d %s from %.2f s, worst %.3f, %.2f s\n", v.vehicle, v.bound.c_str(), v.first_t_s, v.worst, v.seconds);
  ASSERT_EQ(a.violations.size(), 2 * n);
  ASSERT_EQ(warnings.size(), 2 * n);
  for (const core::AssumptionFigures::Violation& v : a.violations) {
    EXPECT_TRUE(v.bound == "delta" || v.bound == "omega") << v.bound;
    EXPECT_GT(v.worst, 1.0);
    EXPECT_GT(v.seconds, 0.0);
    EXPECT_LE(v.seconds, s.scenario.timing.horizon_s + 0.01);
    EXPECT_GE(v.first_t_s, 0.0);
  }
  // b_y = 0.2 cos(...)-like: above 0.1 for a good part of the run, from near its start.
  EXPECT_NEAR(a.worst_b_ratio, 2.0, 1e-5);
  bool named = false;
  for (const std::string& w : warnings) named = named || (w.find("|b_y|") != std::string::npos && w.find("Eq. 38") != std::string::npos);
  EXPECT_TRUE(named) << warnings.front();
}

}  // namespace
}  // namespace swarm::engine
