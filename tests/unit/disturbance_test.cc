// Wind-frame disturbances (Eq. 65 and the bounded random model): bounds on the
// value and on its derivative (the assumptions of Eqs. 38-39), reproducibility
// from the seed, and the closed forms of the sinusoidal and constant models.
#include "core/disturbance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "test_util.h"

namespace swarm::core {
namespace {

TEST(BoundedRandomDisturbanceTest, StaysWithinItsBound) {
  // GIVEN bounds of different sizes per axis
  const Vec3 bound(0.2, 0.5, 1.0);
  const BoundedRandomDisturbance d(bound, 2.0, 7);
  Vec3 peak = Vec3::Zero();
  // WHEN sampled every 10 ms for 2000 s (1000 knots, negative times too)
  for (long k = -20000; k <= 200000; ++k) {
    const Vec3 b = d.Evaluate(k * 0.01);
    for (int l = 0; l < 3; ++l) {
      ASSERT_LE(std::abs(b[l]), bound[l]) << "t = " << k * 0.01 << " axis " << l;
      peak[l] = std::max(peak[l], std::abs(b[l]));
    }
  }
  // THEN it never leaves the bound, and does come close to it (uniform knots:
  // the largest of ~1000 draws is within 1% of the bound with overwhelming odds)
  for (int l = 0; l < 3; ++l) EXPECT_GT(peak[l], 0.95 * bound[l]) << "axis " << l;
}

TEST(BoundedRandomDisturbanceTest, DerivativeStaysWithinDerivativeBound) {
  const Vec3 bound(0.2, 0.5, 1.0);
  const double knot = 2.0;
  const BoundedRandomDisturbance d(bound, knot, 99);
  const Vec3 dmax = d.DerivativeBound();
  EXPECT_LT((dmax - bound * (15.0 / 8.0) * 2.0 / knot).norm(), 1e-15);  // as documented
  Vec3 peak = Vec3::Zero();
  // h = 1e-4 s: the quintic's third derivative is <= 60 * 2 bound / knot^3
  // = 15 bound, so truncation h^2/6 * 15 <= 3e-8; round-off eps / h ~ 2e-12.
  const double h = 1e-4;
  for (long k = 0; k <= 100000; ++k) {
    const double t = k * 0.01 + 0.003;
    const Vec3 b_dot = test::CentralDifference([&](double s) { return d.Evaluate(s); }, t, h);
    for (int l = 0; l < 3; ++l) {
      ASSERT_LE(std::abs(b_dot[l]), dmax[l] + 1e-7) << "t = " << t << " axis " << l;
      peak[l] = std::max(peak[l], std::abs(b_dot[l]));
    }
  }
  // AND the bound is not vacuous: consecutive knots far apart reach a good part of it.
  for (int l = 0; l < 3; ++l) EXPECT_GT(peak[l], 0.7 * dmax[l]) << "axis " << l;
}

TEST(BoundedRandomDisturbanceTest, IsSmoothAcrossKnots) {
  // The quintic smoothstep has zero slope at the knots: the value is continuous
  // and the derivative vanishes there from both sides.
  const BoundedRandomDisturbance d(Vec3(0.2, 0.5, 1.0), 2.0, 3);
  for (double knot : {0.0, 2.0, 40.0, 1000.0}) {
    const Vec3 left = d.Evaluate(knot - 1e-9), right = d.Evaluate(knot + 1e-9), at = d.Evaluate(knot);
    EXPECT_LT((left - at).norm(), 1e-12);
    EXPECT_LT((right - at).norm(), 1e-12);
    const Vec3 slope = (d.Evaluate(knot + 1e-3) - d.Evaluate(knot - 1e-3)) / 2e-3;
    EXPECT_LT(slope.norm(), 1e-4);  // O(h^2) of the vanishing first derivative
  }
}

TEST(BoundedRandomDisturbanceTest, SameSeedSameValuesDifferentSeedsDiffer) {
  const Vec3 bound(0.2, 0.2, 0.2);
  const BoundedRandomDisturbance a(bound, 1.5, 42), b(bound, 1.5, 42), c(bound, 1.5, 43);
  int differing = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.37 * k;
    // Bitwise equal: the model is a pure function of (seed, t).
    ASSERT_EQ(a.Evaluate(t), b.Evaluate(t)) << "t = " << t;
    if ((a.Evaluate(t) - c.Evaluate(t)).norm() > 1e-3) ++differing;
  }
  EXPECT_GT(differing, 900);
  // The three axes are independent sequences, not copies.
  const Vec3 v = a.Evaluate(10.3);
  EXPECT_NE(v.x(), v.y());
  EXPECT_NE(v.y(), v.z());
}

TEST(BoundedRandomDisturbanceTest, RejectsBadParameters) {
  EXPECT_THROW(BoundedRandomDisturbance(Vec3::Ones(), 0.0, 1), std::invalid_argument);
  EXPECT_THROW(BoundedRandomDisturbance(Vec3::Ones(), -1.0, 1), std::invalid_argument);
  EXPECT_THROW(BoundedRandomDisturbance(Vec3(1, -0.1, 1), 1.0, 1), std::invalid_argument);
}

TEST(SinusoidalDisturbanceTest, IsAmplitudeTimesCosine) {
  const SinusoidalDisturbance d(Vec3(0.2, 0.3, 0.4), Vec3(0.5, 1.0, 2.0), Vec3(0.0, 0.5, -1.0));
  for (double t : {0.0, 1.7, 33.0}) {
    const Vec3 b = d.Evaluate(t);
    EXPECT_NEAR(b.x(), 0.2 * std::cos(0.5 * t), 1e-15);
    EXPECT_NEAR(b.y(), 0.3 * std::cos(1.0 * t + 0.5), 1e-15);
    EXPECT_NEAR(b.z(), 0.4 * std::cos(2.0 * t - 1.0), 1e-15);
  }
  // Eq. (65): b = 0.2 cos(0.5 t) [1 1 1]; |b| <= 0.2 sqrt(3), |b'| <= 0.1 sqrt(3).
  const SinusoidalDisturbance eq65(Vec3::Constant(0.2), Vec3::Constant(0.5), Vec3::Zero());
  EXPECT_LT((eq65.Evaluate(0.0) - Vec3::Constant(0.2)).norm(), 1e-15);
  EXPECT_LT(eq65.Evaluate(3.14159265358979323846).norm(), 1e-15);  // cos(pi/2) = 0
}

TEST(ConstantDisturbanceTest, IsConstant) {
  const ConstantDisturbance d(Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(d.Evaluate(0.0), Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(d.Evaluate(1e4), Vec3(0.1, -0.2, 0.3));
}

}  // namespace
}  // namespace swarm::core
