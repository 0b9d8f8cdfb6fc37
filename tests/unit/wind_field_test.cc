// Wind fixed in NED (core/wind_field.h) at the plant: the 1-cosine gust's
// shape, still air as the paper's plant, a steady crosswind as a rotation of
// the force frame (a vehicle trimmed in the air mass crabs without
// accelerating), a gust crossed at the vehicle's own place, and no air over
// the wings as leaving the model's domain.
#include "core/wind_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/formation.h"
#include "core/plant.h"

namespace swarm::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

DiscreteGust VerticalGust() {
  DiscreteGust g;
  g.normal = Vec3::UnitX();  // a front across the north axis
  g.start_m = 100.0;
  g.gradient_m = 30.0;
  g.amplitude_mps = Vec3(0.0, 0.0, 5.0);  // 5 m/s down
  return g;
}

std::shared_ptr<const Disturbance> Calm() { return std::make_shared<ConstantDisturbance>(Vec3::Zero()); }

TEST(DiscreteGustTest, OneCosineRisesOverTheGradientAndFallsOverTheNext) {
  const DiscreteGust g = VerticalGust();
  const auto w = [&](double north) { return g.At(Vec3(north, 7.0, -100.0)).z(); };
  EXPECT_EQ(w(99.0), 0.0);
  EXPECT_EQ(w(161.0), 0.0);
  EXPECT_NEAR(w(130.0), 5.0, 1e-12);                 // the peak at x = H
  EXPECT_NEAR(w(115.0), 2.5, 1e-12);                 // half way up
  EXPECT_NEAR(w(115.0), w(145.0), 1e-12);            // symmetric
  EXPECT_LT(w(100.5), 0.5 * 5.0 * (1 - std::cos(kPi * 0.5 / 30.0)) + 1e-12);  // starts with zero slope
  EXPECT_EQ(g.At(Vec3(130.0, 0.0, 0.0)).head<2>(), Eigen::Vector2d::Zero());   // along its amplitude only
  WindField f;
  f.gusts = {g, g};
  EXPECT_NEAR(f.GustAt(Vec3(130.0, 0.0, 0.0)).z(), 10.0, 1e-12);  // gusts add
}

TEST(WindPlantTest, StillAirInTheWindModelIsThePapersPlant) {
  auto still = std::make_shared<WindField>();
  // A wind field with nothing in it: the wind code path, with no wind.
  const PointMassPlant paper(Calm()), windy(Calm(), still);
  SplitMix64Stream rng{3};
  for (int k = 0; k < 100; ++k) {
    PlantState x;
    x << 10.0, -20.0, -100.0, 30.0 + 20.0 * rng.Uniform01(), kPi * (2.0 * rng.Uniform01() - 1.0),
        0.5 * (rng.Uniform01() - 0.5);
    const Vec3 gamma(3.0 * (rng.Uniform01() - 0.5), 5.0 * (rng.Uniform01() - 0.5), -9.8 - 5.0 * rng.Uniform01());
    EXPECT_LT((paper.Derivative(0.0, x, gamma) - windy.Derivative(0.0, x, gamma)).norm(), 1e-12);
  }
}

TEST(WindPlantTest, AVehicleTrimmedInASteadyCrosswindCrabsWithoutAccelerating) {
  // GIVEN a 10 m/s wind towards the east and a vehicle flying north at 45
  // m/s through the air: its ground velocity is [45, 10, 0].
  auto wind = std::make_shared<WindField>();
  wind->steady_mps = Vec3(0.0, 10.0, 0.0);
  const PointMassPlant plant(Calm(), wind);
  const PlantState x = StateFromPositionVelocity(Vec3(0.0, 0.0, -100.0), Vec3(45.0, 10.0, 0.0));
  EXPECT_NEAR(plant.Airspeed(x), 45.0, 1e-12);
  // WHEN it flies the inputs that hold it in the air mass (trim in R_a)
  const Mat3 r_air = WindToNed(0.0, 0.0);
  const Vec3 gamma = GammaFromTau(r_air, Vec3::Zero());
  // THEN it does not accelerate: V, chi, gamma stay.
  const PlantState d = plant.Derivative(0.0, x, gamma);
  EXPECT_NEAR(d[3], 0.0, 1e-12);
  EXPECT_NEAR(d[4], 0.0, 1e-12);
  EXPECT_NEAR(d[5], 0.0, 1e-12);
  EXPECT_NEAR(d[1], 10.0, 1e-12);  // drifting east at the wind's speed
  // while the trim of its ground velocity (what the paper's inversion
  // gives) pushes it: the thrust along the ground track meets the air at
  // the crab angle atan(10 / 45) = 12.5 deg.
  // In level flight the lift is vertical in both frames, so the ground
  // trim holds it too; a thrust excess does not: 2 m/s^2 along the air's x
  // axis (north) has a component -2 sin(12.5 deg) across the ground track,
  // so the ground course turns left.
  const PlantState dg = plant.Derivative(0.0, x, GammaFromInputs(PointMassPlant::TrimInputs(x)));
  EXPECT_NEAR(dg.segment<3>(3).norm(), 0.0, 1e-9);
  const PlantState dp = plant.Derivative(0.0, x, Vec3(2.0, 0.0, -kGravity_mps2));
  const double ground_speed = std::hypot(45.0, 10.0), crab = std::atan2(10.0, 45.0);
  EXPECT_NEAR(dp[3], 2.0 * std::cos(crab), 1e-9);
  EXPECT_NEAR(dp[4] * ground_speed, -2.0 * std::sin(crab), 1e-9);
}

TEST(WindPlantTest, AGustIsFeltWhereTheVehicleIsAndPushesItDown) {
  auto wind = std::make_shared<WindField>();
  wind->gusts = {VerticalGust()};
  const PointMassPlant plant(Calm(), wind);
  const AircraftInputs trim = PointMassPlant::TrimInputs(StateFromPositionVelocity(Vec3::Zero(), Vec3(45, 0, 0)));
  const auto down_accel = [&](double north) {
    return plant.Measure(0.0, StateFromPositionVelocity(Vec3(north, 0.0, -100.0), Vec3(45.0, 0.0, 0.0)), trim)
        .a_mps2.z();
  };
  EXPECT_NEAR(down_accel(90.0), 0.0, 1e-12);   // before the front
  EXPECT_NEAR(down_accel(170.0), 0.0, 1e-12);  // after it
  // At the peak: the lift lost to the angle-of-attack change 5 / 45 rad,
  // rho V S C_L_alpha / (2 m) x 5 m/s (core/wind.h).
  const GustResponse r;
  const double expected = r.air_density_kgpm3 * 45.0 * r.wing_area_m2 * r.lift_slope_per_rad / (2.0 * r.mass_kg) * 5.0;
  EXPECT_NEAR(down_accel(130.0), expected, 1e-9);
  EXPECT_GT(expected, 20.0);  // 31 m/s^2: a light UAV is that gust-sensitive
}

TEST(WindPlantTest, ATailwindFasterThanTheVehicleLeavesTheDomain) {
  auto wind = std::make_shared<WindField>();
  wind->steady_mps = Vec3(20.0, 0.0, 0.0);
  const PointMassPlant plant(Calm(), wind);
  // 21 m/s over the ground, 1 m/s through the air, decelerating at 3 m/s^2.
  PlantState x = StateFromPositionVelocity(Vec3::Zero(), Vec3(21.0, 0.0, 0.0));
  AircraftInputs in = PointMassPlant::TrimInputs(x);
  in.thrust_minus_drag_per_mass_mps2 = -3.0;
  EXPECT_FALSE(plant.Advance(0.0, 0.001, 1000, in, &x));
  EXPECT_GE(plant.Airspeed(x), kMinAirspeed_mps);  // left as it was at the failing step
  EXPECT_LT(plant.Airspeed(x), kMinAirspeed_mps + 0.01);
}

}  // namespace
}  // namespace swarm::core
