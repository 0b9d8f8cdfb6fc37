// Fixed-step RK4 ("ode4", Section 4): fourth-order convergence on problems
// with known solutions, and the point-mass plant in trimmed flight.
#include "core/rk4.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "core/disturbance.h"
#include "core/plant.h"

namespace swarm::core {
namespace {

// y' = -y + sin t, y(0) = 1: y = 1.5 e^{-t} + (sin t - cos t) / 2.
double ScalarError(double h, double t_end) {
  const auto f = [](double t, double y) { return -y + std::sin(t); };
  const int n = static_cast<int>(std::lround(t_end / h));
  double y = 1.0;
  for (int i = 0; i < n; ++i) y = Rk4Step(y, i * h, h, f);
  const double exact = 1.5 * std::exp(-t_end) + 0.5 * (std::sin(t_end) - std::cos(t_end));
  return std::abs(y - exact);
}

// Harmonic oscillator x'' = -w^2 x, x(0) = 1, x'(0) = 0: x = cos(w t).
double OscillatorError(double h, double t_end) {
  using V = Eigen::Vector2d;
  const double w = 2.0;
  const auto f = [w](double, const V& s) { return V(s[1], -w * w * s[0]); };
  const int n = static_cast<int>(std::lround(t_end / h));
  V s(1.0, 0.0);
  for (int i = 0; i < n; ++i) s = Rk4Step(s, i * h, h, f);
  return (s - V(std::cos(w * t_end), -w * std::sin(w * t_end))).norm();
}

TEST(Rk4Test, FourthOrderConvergenceScalar) {
  // GIVEN step sizes h, h/2, h/4 in the asymptotic range (errors 1e-7..1e-10:
  // far above round-off, ~1e-15; at h = 0.2 the O(h^5) term still shows)
  const double e1 = ScalarError(0.1, 4.0), e2 = ScalarError(0.05, 4.0), e3 = ScalarError(0.025, 4.0);
  // THEN halving h divides the error by 2^4 = 16 (14..18 allows the O(h^5) term)
  EXPECT_GT(e1 / e2, 14.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 18.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 14.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 18.0) << e2 << " " << e3;
}

TEST(Rk4Test, FourthOrderConvergenceVector) {
  const double e1 = OscillatorError(0.1, 5.0), e2 = OscillatorError(0.05, 5.0), e3 = OscillatorError(0.025, 5.0);
  EXPECT_GT(e1 / e2, 14.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 18.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 14.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 18.0) << e2 << " " << e3;
}

TEST(Rk4Test, ExactForCubicsInTime) {
  // RK4 integrates y' = f(t) exactly (Simpson's rule) when f is a polynomial of degree <= 3.
  const auto f = [](double t, double) { return 3 * t * t - 2 * t + 1; };
  double y = 0.0;
  for (int i = 0; i < 4; ++i) y = Rk4Step(y, i * 0.5, 0.5, f);
  EXPECT_NEAR(y, 8.0 - 4.0 + 2.0, 1e-14);
}

class TrimmedFlightTest : public ::testing::TestWithParam<Vec3> {};

TEST_P(TrimmedFlightTest, FliesStraightAtConstantSpeed) {
  // GIVEN the plant with no disturbance, started with velocity v0
  const PointMassPlant plant(std::make_shared<ConstantDisturbance>(Vec3::Zero()));
  const Vec3 p0(10.0, -20.0, -100.0), v0 = GetParam();
  PlantState x = StateFromPositionVelocity(p0, v0);
  const PlantState x0 = x;
  // WHEN flown for 60 s at 1 ms with its trim inputs held
  const AircraftInputs trim = PointMassPlant::TrimInputs(x);
  ASSERT_TRUE(plant.Advance(0.0, 0.001, 60000, trim, &x));
  // THEN it moves along p0 + v0 t at constant speed, course and flight path
  // angle (the trim makes every derivative ~1e-15; 6e4 steps keep the drift
  // far below 1e-6 m).
  EXPECT_LT((x.head<3>() - (p0 + 60.0 * v0)).norm(), 1e-6);
  EXPECT_NEAR(x[3], x0[3], 1e-9);
  EXPECT_NEAR(x[4], x0[4], 1e-12);
  EXPECT_NEAR(x[5], x0[5], 1e-12);
  const Measurement m = plant.Measure(60.0, x, trim);
  EXPECT_LT(m.a_mps2.norm(), 1e-12);
  EXPECT_LT((m.v_mps - v0).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(LevelAndClimbing, TrimmedFlightTest,
                         ::testing::Values(Vec3(40, 30, 0),     // level, course 37 deg
                                           Vec3(45, 0, -5),     // climbing (NED: z' < 0)
                                           Vec3(-30, 20, 4)));  // descending, course 146 deg

TEST(PlantTest, TrimWithoutBankingIsLevelFlightGravityCompensation) {
  // GIVEN level flight THEN trim is n = 1, phi = 0, T - D = 0.
  const AircraftInputs trim = PointMassPlant::TrimInputs(StateFromPositionVelocity(Vec3::Zero(), Vec3(40, 0, 0)));
  EXPECT_NEAR(trim.load_factor, 1.0, 1e-15);
  EXPECT_NEAR(trim.bank_rad, 0.0, 1e-15);
  EXPECT_NEAR(trim.thrust_minus_drag_per_mass_mps2, 0.0, 1e-15);
  // AND climbing at gamma needs thrust g sin(gamma) and n = cos(gamma).
  const double gamma = std::asin(5.0 / std::hypot(45.0, 5.0));
  const AircraftInputs climb =
      PointMassPlant::TrimInputs(StateFromPositionVelocity(Vec3::Zero(), Vec3(45, 0, -5)));
  EXPECT_NEAR(climb.thrust_minus_drag_per_mass_mps2, kGravity_mps2 * std::sin(gamma), 1e-14);
  EXPECT_NEAR(climb.load_factor, std::cos(gamma), 1e-14);
}

TEST(PlantTest, AdvanceStopsAtTheEdgeOfTheDomain) {
  // GIVEN full reverse thrust (-20 m/s^2 from 40 m/s: V reaches 0 near 2 s)
  const PointMassPlant plant(std::make_shared<ConstantDisturbance>(Vec3::Zero()));
  PlantState x = StateFromPositionVelocity(Vec3::Zero(), Vec3(40, 0, 0));
  AircraftInputs in = PointMassPlant::TrimInputs(x);
  in.thrust_minus_drag_per_mass_mps2 = -20.0;
  // THEN Advance reports failure and leaves the last state inside the domain
  EXPECT_FALSE(plant.Advance(0.0, 0.001, 5000, in, &x));
  EXPECT_TRUE(PointMassPlant::InDomain(x));
  EXPECT_GT(x[3], 0.0);
  EXPECT_LT(x[3], 0.05);  // it got as far as the last step before the stall
}

// The plant integrates with its own written-out RK4 (b(t) evaluated once per
// distinct time): GIVEN a turning, climbing, disturbed vehicle, THEN one
// Advance step equals core::Rk4Step on the plant's own Derivative (so what
// the Rk4Test cases prove holds for the plant), and its error falls 16-fold
// when h halves (fourth order) against a reference at h / 64.
struct PlantIntegratorTest : ::testing::Test {
  PlantIntegratorTest()
      : plant(std::make_shared<SinusoidalDisturbance>(Vec3(0.2, 0.3, -0.1), Vec3(0.5, 1.1, 0.7), Vec3(0.1, 0.2, 0.3))) {
    x0 = StateFromPositionVelocity(Vec3(10, -5, -100), Vec3(40, 12, -3));
    inputs = PointMassPlant::TrimInputs(x0);
    inputs.load_factor *= 1.15;  // pull up
    inputs.bank_rad = 0.35;       // and turn
    inputs.thrust_minus_drag_per_mass_mps2 += 0.8;
  }
  PlantState Integrate(double h, double t_end) const {
    PlantState x = x0;
    EXPECT_TRUE(plant.Advance(0.3, h, static_cast<int>(std::lround(t_end / h)), inputs, &x));
    return x;
  }
  PointMassPlant plant;
  PlantState x0;
  AircraftInputs inputs;
};

TEST_F(PlantIntegratorTest, OneStepIsTheClassicRk4OfItsDerivative) {
  const double h = 0.01, t = 0.3;
  const Vec3 gamma = GammaFromInputs(inputs);  // held over the step
  PlantState by_plant = x0;
  ASSERT_TRUE(plant.Advance(t, h, 1, inputs, &by_plant));
  const PlantState by_rk4 =
      Rk4Step(x0, t, h, [&](double tt, const PlantState& x) { return plant.Derivative(tt, x, gamma); });
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(by_plant[i], by_rk4[i], 1e-12 * (1 + std::abs(by_rk4[i]))) << i;
}

TEST_F(PlantIntegratorTest, ConvergesAtFourthOrder) {
  const double t_end = 2.0;
  const PlantState reference = Integrate(0.2 / 64, t_end);
  const double e1 = (Integrate(0.2, t_end) - reference).norm();
  const double e2 = (Integrate(0.1, t_end) - reference).norm();
  const double e3 = (Integrate(0.05, t_end) - reference).norm();
  // The observed order log2(e1 / e2) is 4 up to higher-order terms.
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.3) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.3) << e2 << " " << e3;
}

}  // namespace
}  // namespace swarm::core
