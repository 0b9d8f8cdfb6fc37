// Nonlinear dynamic inversion (Eqs. 7, 10, 13) with the lift convention of
// erratum 3, and its consistency with the point-mass plant (Eq. 9, erratum 2):
// the round trip tau -> Gamma -> (T-D, n, phi) -> p'' reproduces tau + R b.
#include "core/nldi.h"
#include "core/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/disturbance.h"
#include "core/formation.h"
#include "core/plant.h"
#include "test_util.h"

namespace swarm::core {
namespace {

const Vec3 kG(0.0, 0.0, kGravity_mps2);

Vec3 RandomTau(test::Random* rng) {
  return Vec3(rng->Uniform(-20, 20), rng->Uniform(-20, 20), rng->Uniform(-20, 20));
}

TEST(NldiTest, RoundTripReproducesTau) {
  test::Random rng(7);
  for (int k = 0; k < 1000; ++k) {
    // GIVEN a random virtual input tau and a random wind frame
    const Vec3 tau = RandomTau(&rng);
    const Mat3 r = WindToNed(rng.Uniform(-kPi, kPi), rng.Uniform(-1.4, 1.4));
    // WHEN inverted (Eq. 13), split into aircraft inputs (Eq. 7), and rebuilt
    const Vec3 gamma = GammaFromTau(r, tau);
    const AircraftInputs in = InputsFromGamma(gamma);
    const Vec3 gamma2 = GammaFromInputs(in);
    const Vec3 tau2 = TauFromGamma(r, gamma2);
    // THEN tau comes back (values <= 35 m/s^2: round-off ~1e-14)
    EXPECT_LT((tau2 - tau).norm(), 1e-12) << "tau = " << tau.transpose();
    EXPECT_LT((gamma2 - gamma).norm(), 1e-12);
    EXPECT_LT((TauFromInputs(r, InputsFromTau(r, tau)) - tau).norm(), 1e-12);
    // AND the inputs are in range: n >= 0, phi in (-pi, pi]
    EXPECT_GE(in.load_factor, 0.0);
    EXPECT_GT(in.bank_rad, -kPi);
    EXPECT_LE(in.bank_rad, kPi);
  }
}

TEST(NldiTest, InputsRoundTripThroughGamma) {
  test::Random rng(8);
  for (int k = 0; k < 200; ++k) {
    AircraftInputs in;
    in.thrust_minus_drag_per_mass_mps2 = rng.Uniform(-5, 5);
    in.load_factor = rng.Uniform(0.05, 4.0);
    in.bank_rad = rng.Uniform(-3.1, 3.1);
    const AircraftInputs out = InputsFromGamma(GammaFromInputs(in));
    EXPECT_NEAR(out.thrust_minus_drag_per_mass_mps2, in.thrust_minus_drag_per_mass_mps2, 1e-14);
    EXPECT_NEAR(out.load_factor, in.load_factor, 1e-14);
    EXPECT_NEAR(out.bank_rad, in.bank_rad, 1e-13);
  }
}

TEST(NldiTest, LevelFlightIsUnitLoadFactorWingsLevel) {
  for (double chi : {0.0, 1.0, -2.5}) {
    // GIVEN level flight (gamma = 0) with no acceleration (tau = 0)
    const Mat3 r = WindToNed(chi, 0.0);
    const Vec3 gamma = GammaFromTau(r, Vec3::Zero());
    // THEN Gamma = [0 0 -g] and n = 1, phi = 0
    EXPECT_LT((gamma - Vec3(0, 0, -kGravity_mps2)).norm(), 1e-14);
    const AircraftInputs in = InputsFromGamma(gamma);
    EXPECT_NEAR(in.load_factor, 1.0, 1e-15);
    EXPECT_NEAR(in.bank_rad, 0.0, 1e-15);
    EXPECT_NEAR(in.thrust_minus_drag_per_mass_mps2, 0.0, 1e-15);
  }
  AircraftInputs level;
  EXPECT_LT((GammaFromInputs(level) - Vec3(0, 0, -kGravity_mps2)).norm(), 1e-15);
}

TEST(NldiTest, RightBankLiftsTowardsPlusYw) {
  // GIVEN a right bank phi > 0 with n = 1.5
  AircraftInputs in;
  in.load_factor = 1.5;
  in.bank_rad = 0.4;
  const Vec3 gamma = GammaFromInputs(in);
  // THEN the lift has a +y_w component and still points up (-z_w)
  EXPECT_GT(gamma.y(), 0.0);
  EXPECT_LT(gamma.z(), 0.0);
  EXPECT_NEAR(std::hypot(gamma.y(), gamma.z()), 1.5 * kGravity_mps2, 1e-13);
  // AND heading north level, the aircraft accelerates east and turns right (chi' > 0)
  const Mat3 r = WindToNed(0.0, 0.0);
  EXPECT_GT(TauFromGamma(r, gamma).y(), 0.0);
  const PointMassPlant plant(std::make_shared<ConstantDisturbance>(Vec3::Zero()));
  const PlantState x = StateFromPositionVelocity(Vec3(0, 0, -100), Vec3(40, 0, 0));
  EXPECT_GT(plant.Derivative(0.0, x, gamma)[4], 0.0);
  // AND a left bank turns left
  in.bank_rad = -0.4;
  EXPECT_LT(plant.Derivative(0.0, x, GammaFromInputs(in))[4], 0.0);
}

TEST(NldiTest, ZeroLiftHasZeroBank) {
  const AircraftInputs in = InputsFromGamma(Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(in.load_factor, 0.0);
  EXPECT_EQ(in.bank_rad, 0.0);
}

// p'' from the plant's state derivative: d/dt (V u(chi, gamma)) with u the
// velocity direction of Eq. (1), by the chain rule.
Vec3 KinematicAcceleration(const PlantState& x, const PlantState& dx) {
  const double v = x[3], cc = std::cos(x[4]), sc = std::sin(x[4]), cg = std::cos(x[5]), sg = std::sin(x[5]);
  const Vec3 u(cg * cc, cg * sc, -sg);
  const Vec3 du_dchi(-cg * sc, cg * cc, 0.0);
  const Vec3 du_dgamma(-sg * cc, -sg * sc, -cg);
  return dx[3] * u + v * (dx[4] * du_dchi + dx[5] * du_dgamma);
}

TEST(NldiTest, PlantAccelerationIsTauPlusRb) {
  // GIVEN a plant with a wind-frame disturbance b(t)
  const auto b = std::make_shared<SinusoidalDisturbance>(Vec3(0.2, -0.3, 0.4), Vec3(0.5, 0.7, 1.1),
                                                         Vec3(0.0, 0.3, -1.0));
  const PointMassPlant plant(b);
  test::Random rng(9);
  for (int k = 0; k < 500; ++k) {
    // AND a random flight state and a random commanded tau
    const Vec3 v(rng.Uniform(20, 60), rng.Uniform(-30, 30), rng.Uniform(-15, 15));
    const PlantState x = StateFromPositionVelocity(Vec3(1, 2, -100), v);
    const Vec3 tau = RandomTau(&rng);
    const double t = rng.Uniform(0, 100);
    // WHEN the NLDI of the vehicle's own wind frame gives its inputs
    const Mat3 r = WindFrame(x);
    const AircraftInputs in = InputsFromTau(r, tau);
    const Vec3 expected = tau + r * b->Evaluate(t);  // Eq. (12), d = R b (Eq. 11)
    // THEN the accelerometer reading is tau + R b
    const Measurement m = plant.Measure(t, x, in);
    EXPECT_LT((m.a_mps2 - expected).norm(), 1e-12);
    EXPECT_LT((m.v_mps - v).norm(), 1e-12);
    // AND so is the acceleration of the plant's own equations of motion
    // (speed, course and flight path rates; chain-rule round-off ~1e-13)
    const PlantState dx = plant.Derivative(t, x, GammaFromInputs(in));
    EXPECT_LT((KinematicAcceleration(x, dx) - expected).norm(), 1e-11);
    EXPECT_LT((dx.head<3>() - v).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace swarm::core
