// core/assumptions.h: the disturbance as Eq. (9) sees it, the wind frame's
// angular rate, and the running check of Eqs. (38)-(39) and Omega.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/assumptions.h"
#include "core/formation.h"

namespace swarm::core {
namespace {

// GIVEN a plant in still air with a constant disturbance b WHEN it is
// measured at states of every orientation, with inputs of every kind held
// THEN SeenDisturbance gives b back, to rounding (Eq. 9 solved for b).
TEST(AssumptionCheckTest, TheSeenDisturbanceInStillAirIsTheDisturbance) {
  const Vec3 b(0.13, -0.21, 0.07);
  const PointMassPlant plant(std::make_shared<ConstantDisturbance>(b));
  for (double chi : {-2.5, 0.0, 0.7, 3.0}) {
    for (double gamma : {-0.6, 0.0, 0.3}) {
      for (double bank : {-0.8, 0.0, 0.4}) {
        PlantState x;
        x << 10.0, -5.0, -100.0, 18.0, chi, gamma;
        const AircraftInputs in{1.5, 1.3, bank};
        const Vec3 seen = SeenDisturbance(plant.Measure(2.0, x, in));
        EXPECT_LT((seen - b).cwiseAbs().maxCoeff(), 1e-12) << chi << " " << gamma << " " << bank;
      }
    }
  }
}

// GIVEN a steady crosswind of 5 m/s (no disturbance) and a vehicle flying
// north at 20 m/s over the ground WHEN it is trimmed in the air mass THEN
// nothing accelerates it and the controller's model sees no disturbance;
// WHEN it thrusts at 2 m/s^2 THEN the thrust acts along the air-relative
// velocity, 14 degrees off the ground track, and the model (ground-velocity
// frame) sees the sideways part as disturbance: b_y = -2 x 5 / sqrt(425).
TEST(AssumptionCheckTest, AWindIsSeenAsDisturbanceWhenTheVehicleThrusts) {
  auto wind = std::make_shared<WindField>();
  wind->steady_mps = Vec3(0.0, 5.0, 0.0);
  const PointMassPlant plant(std::make_shared<ConstantDisturbance>(Vec3::Zero()), wind);
  PlantState x;
  x << 0.0, 0.0, -100.0, 20.0, 0.0, 0.0;
  const AircraftInputs level{0.0, 1.0, 0.0};
  EXPECT_LT(SeenDisturbance(plant.Measure(0.0, x, level)).norm(), 1e-12);
  const AircraftInputs thrust{2.0, 1.0, 0.0};
  const Vec3 seen = SeenDisturbance(plant.Measure(0.0, x, thrust));
  EXPECT_NEAR(seen.y(), -2.0 * 5.0 / std::sqrt(425.0), 1e-9);
  EXPECT_NEAR(seen.x(), 2.0 * 20.0 / std::sqrt(425.0) - 2.0, 1e-9);
  EXPECT_NEAR(seen.z(), 0.0, 1e-9);
}

// GIVEN a velocity turning at chi' = 0.3 rad/s while gamma = 0.2 sin(t)
// WHEN WindFrameRate is given v and its derivative THEN it is
// sqrt(chi'^2 + gamma'^2) at every sampled time; a vertical or zero velocity
// gives 0.
TEST(AssumptionCheckTest, TheWindFrameRateIsThatOfCourseAndFlightPath) {
  const double speed = 20.0;
  const auto v_at = [&](double t) {
    const double chi = 0.3 * t, gamma = 0.2 * std::sin(t);
    return Vec3(speed * std::cos(gamma) * std::cos(chi), speed * std::cos(gamma) * std::sin(chi),
                -speed * std::sin(gamma));
  };
  for (double t : {0.0, 0.5, 1.3, 2.9, 4.0}) {
    const double h = 1e-5;
    const Vec3 a = (v_at(t + h) - v_at(t - h)) / (2 * h);
    const double want = std::hypot(0.3, 0.2 * std::cos(t));
    EXPECT_NEAR(WindFrameRate(v_at(t), a), want, 1e-6) << t;
  }
  EXPECT_EQ(WindFrameRate(Vec3(0, 0, -10), Vec3(1, 2, 3)), 0.0);
  EXPECT_EQ(WindFrameRate(Vec3::Zero(), Vec3(1, 2, 3)), 0.0);
}

WindFrameBounds Bounds() {
  WindFrameBounds b;
  b.delta = Vec3(0.2, 0.2, 0.2);
  b.delta_dot = Vec3(0.1, 0.1, 0.1);
  b.omega_radps = 0.17;
  return b;
}

// GIVEN two vehicles, 0.1 s steps, vehicle 2's b_z ramping at 0.5 m/s^3
// from t = 1 s WHEN checked THEN vehicle 1 violates nothing; vehicle 2
// violates delta_dot from the first ramping step (t = 1.1 s, backward
// difference) and delta once |b_z| > 0.2 (t = 1.5 s), each warned once, with
// their worst ratios and the time spent above the bound.
TEST(AssumptionCheckTest, EachBoundIsReportedOncePerVehicleWithItsFirstTime) {
  const WindFrameBounds bounds = Bounds();
  AssumptionCheck check({1, 2}, 0.1, &bounds);
  const Vec3 v(20, 0, 0), a = Vec3::Zero();
  std::vector<std::string> warnings;
  for (long k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    for (const std::string& w : check.Add(0, k, t, Vec3(0.1, 0.0, 0.0), v, a)) warnings.push_back(w);
    const Vec3 b2(0.0, 0.0, t > 1.0 ? 0.5 * (t - 1.0) : 0.0);
    for (const std::string& w : check.Add(1, k, t, b2, v, a)) warnings.push_back(w);
  }
  const AssumptionFigures f = check.Figures();
  ASSERT_EQ(f.violations.size(), 2u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_FALSE(f.held());
  const AssumptionFigures::Violation& rate = f.violations[1].bound == "delta_dot" ? f.violations[1] : f.violations[0];
  const AssumptionFigures::Violation& level = f.violations[1].bound == "delta" ? f.violations[1] : f.violations[0];
  EXPECT_EQ(rate.vehicle, 2);
  EXPECT_EQ(rate.bound, "delta_dot");
  EXPECT_NEAR(rate.first_t_s, 1.1, 1e-12);
  EXPECT_NEAR(rate.worst, 5.0, 1e-9);     // 0.5 / 0.1
  EXPECT_NEAR(rate.seconds, 1.0, 1e-9);   // steps 11..20
  EXPECT_EQ(level.bound, "delta");
  EXPECT_NEAR(level.first_t_s, 1.5, 1e-12);  // 0.25 > 0.2 (1.4 s: exactly 0.2, within)
  EXPECT_NEAR(level.worst, 2.5, 1e-9);       // 0.5 / 0.2
  EXPECT_NEAR(level.seconds, 0.6, 1e-9);     // steps 15..20
  EXPECT_NEAR(f.worst_b_ratio, 2.5, 1e-9);
  EXPECT_NEAR(f.worst_b_dot_ratio, 5.0, 1e-9);
  EXPECT_NEAR(f.max_abs_b.z(), 0.5, 1e-12);
  EXPECT_NE(warnings[0].find("vehicle 2: |b'_z|"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("Eq. 39"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("vehicle 2: |b_z|"), std::string::npos) << warnings[1];
}

// GIVEN a vehicle whose b jumps across a gap in its steps (a lost state)
// WHEN checked THEN no rate is taken across the gap; the next consecutive
// step gives one again.
TEST(AssumptionCheckTest, NoRateIsTakenAcrossAGap) {
  const WindFrameBounds bounds = Bounds();
  AssumptionCheck check({7}, 0.01, &bounds);
  const Vec3 v(20, 0, 0), a = Vec3::Zero();
  check.Add(0, 0, 0.00, Vec3(0.0, 0.0, 0.0), v, a);
  check.Add(0, 5, 0.05, Vec3(0.0, 0.15, 0.0), v, a);  // 0.15 in 0.01 s would be 15 m/s^3
  EXPECT_TRUE(check.Figures().held());
  EXPECT_EQ(check.Figures().max_abs_b_dot, Vec3::Zero());
  check.Add(0, 6, 0.06, Vec3(0.0, 0.152, 0.0), v, a);  // 0.2 m/s^3: above 0.1
  ASSERT_EQ(check.Figures().violations.size(), 1u);
  EXPECT_EQ(check.Figures().violations[0].bound, "delta_dot");
  EXPECT_EQ(check.Figures().violations[0].vehicle, 7);
  // A repeated or older step (a duplicate sample) is ignored, whatever it holds.
  EXPECT_TRUE(check.Add(0, 6, 0.06, Vec3(5.0, 0.0, 0.0), v, a).empty());
  EXPECT_TRUE(check.Add(0, 2, 0.02, Vec3(5.0, 0.0, 0.0), v, a).empty());
  EXPECT_EQ(check.Figures().violations.size(), 1u);
  EXPECT_NEAR(check.Figures().max_abs_b.x(), 0.0, 1e-15);
}

// GIVEN a wind frame turning at 0.2 rad/s (a level turn at 20 m/s with 4
// m/s^2 sideways) against Omega = 0.17 WHEN checked THEN omega is violated
// with ratio 0.2 / 0.17; a bound of zero exceeded has an infinite ratio;
// without bounds nothing is checked and the maxima are still measured.
TEST(AssumptionCheckTest, TheTurnRateZeroBoundsAndNoBounds) {
  WindFrameBounds bounds = Bounds();
  AssumptionCheck check({1}, 0.01, &bounds);
  check.Add(0, 0, 0.0, Vec3::Zero(), Vec3(20, 0, 0), Vec3(0, 4, 0));
  AssumptionFigures f = check.Figures();
  ASSERT_EQ(f.violations.size(), 1u);
  EXPECT_EQ(f.violations[0].bound, "omega");
  EXPECT_NEAR(f.worst_omega_ratio, 0.2 / 0.17, 1e-12);

  bounds.delta.x() = 0.0;
  AssumptionCheck zero({1}, 0.01, &bounds);
  zero.Add(0, 0, 0.0, Vec3(0.01, 0, 0), Vec3(20, 0, 0), Vec3::Zero());
  EXPECT_EQ(zero.Figures().worst_b_ratio, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(zero.Figures().held());

  AssumptionCheck none({1}, 0.01, nullptr);
  EXPECT_TRUE(none.Add(0, 0, 0.0, Vec3(3, 0, 0), Vec3(20, 0, 0), Vec3(0, 4, 0)).empty());
  f = none.Figures();
  EXPECT_FALSE(f.checked);
  EXPECT_FALSE(f.held());
  EXPECT_TRUE(f.violations.empty());
  EXPECT_EQ(f.max_abs_b.x(), 3.0);
  EXPECT_NEAR(f.max_omega_radps, 0.2, 1e-12);
}

// GIVEN 30 vehicles that all exceed delta at once WHEN checked THEN the
// first kMaxWarnings violations are warned of one by one, then one warning
// points to summary.json, and nothing more; Figures() lists all 30.
TEST(AssumptionCheckTest, WarningsStopAfterTwentyButEveryViolationIsListed) {
  const WindFrameBounds bounds = Bounds();
  std::vector<int> ids;
  for (int i = 1; i <= 30; ++i) ids.push_back(i);
  AssumptionCheck check(ids, 0.01, &bounds);
  std::vector<std::string> warnings;
  for (long k = 0; k < 3; ++k) {
    for (size_t i = 0; i < ids.size(); ++i) {
      for (const std::string& w : check.Add(i, k, 0.01 * k, Vec3(0.3, 0, 0), Vec3(20, 0, 0), Vec3::Zero())) {
        warnings.push_back(w);
      }
    }
  }
  ASSERT_EQ(warnings.size(), AssumptionCheck::kMaxWarnings + 1);
  EXPECT_NE(warnings.back().find("summary.json"), std::string::npos) << warnings.back();
  EXPECT_EQ(check.Figures().violations.size(), 30u);
}

}  // namespace
}  // namespace swarm::core
