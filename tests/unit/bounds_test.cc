// Disturbance bounds (Eqs. 40-44) and the switching gains (Eq. 57 and the
// baseline's first-order variant), with the numbers of Section 4 (erratum 11).
#include "core/bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace swarm::core {
namespace {

// The paper prints two decimals; its figures are ours rounded, so each is
// checked to half a unit of the last printed digit (0.005).
constexpr double kPrinted = 0.005;

WindFrameBounds Eq65Bounds() {
  WindFrameBounds b;
  b.delta = 0.2 * Vec3::Ones();      // |b_l| <= 0.2 (Eq. 65)
  b.delta_dot = 0.1 * Vec3::Ones();  // |b_l'| <= 0.2 * 0.5
  b.omega_radps = 0.17;              // Omega, "by simulation experiments"
  return b;
}

TEST(BoundsTest, Section4Numbers) {
  // GIVEN the bounds of Eq. (65)
  const ReferenceFrameBounds r = ToReferenceFrame(Eq65Bounds());
  // THEN Delta = |delta| = 0.2 sqrt(3) = 0.35 (Eq. 41)
  EXPECT_NEAR(r.delta, 0.35, kPrinted);
  EXPECT_NEAR(r.delta, 0.2 * std::sqrt(3.0), 1e-15);
  // AND Delta~ = |delta~| + Omega |delta| = 0.17 + 0.17 * 0.35 = 0.23 (Eq. 44)
  EXPECT_NEAR(r.delta_dot, 0.23, kPrinted);
  EXPECT_NEAR(r.delta_dot, 0.1 * std::sqrt(3.0) + 0.17 * 0.2 * std::sqrt(3.0), 1e-15);
  // AND with epsilon = 0.42, zeta = 1: eta = 0.23 + 0.35 + 0.42 = 1.0 (Eq. 57)
  EXPECT_NEAR(RequiredEtaLpfSmc(r, 1.0, 0.42), 1.0, kPrinted);
  // AND the baseline's first-order surface needs Delta + epsilon = 0.77 (erratum 10)
  EXPECT_NEAR(RequiredEtaSmc(r, 0.42), 0.77, kPrinted);
}

TEST(BoundsTest, RequiredEtaGrowsWithZetaAndEpsilon) {
  const ReferenceFrameBounds r{0.35, 0.23};
  EXPECT_NEAR(RequiredEtaLpfSmc(r, 2.0, 0.42), 0.23 + 2 * 0.35 + 0.42, 1e-15);
  EXPECT_NEAR(RequiredEtaLpfSmc(r, 1.0, 0.1), 0.23 + 0.35 + 0.1, 1e-15);
  EXPECT_NEAR(RequiredEtaSmc(r, 0.1), 0.45, 1e-15);
}

TEST(BoundsTest, NoRotationAndNoDisturbanceGiveZeroBounds) {
  const ReferenceFrameBounds r = ToReferenceFrame(WindFrameBounds());
  EXPECT_EQ(r.delta, 0.0);
  EXPECT_EQ(r.delta_dot, 0.0);
}

TEST(EtaWarningTest, NamesTheNumbersWhenEtaIsTooLow) {
  // GIVEN eta = 0.9 against the required 0.998505
  const std::string w = EtaWarning("lpf_smc", 0.9, 0.998505, "Eq. (57)");
  // THEN the warning names the controller, both numbers and the formula
  EXPECT_NE(w.find("lpf_smc"), std::string::npos) << w;
  EXPECT_NE(w.find("0.9"), std::string::npos) << w;
  EXPECT_NE(w.find("0.998505"), std::string::npos) << w;
  EXPECT_NE(w.find("Eq. (57)"), std::string::npos) << w;
}

TEST(EtaWarningTest, EmptyWhenEtaIsEnough) {
  EXPECT_EQ(EtaWarning("lpf_smc", 1.0, 0.998505, "Eq. (57)"), "");
  EXPECT_EQ(EtaWarning("smc", 0.77, 0.77, "Delta + epsilon"), "");  // equality suffices (>=)
  EXPECT_NE(EtaWarning("smc", 0.76, 0.7664, "Delta + epsilon"), "");
}

}  // namespace
}  // namespace swarm::core
