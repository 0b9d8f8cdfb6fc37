// Formation controllers (Eqs. 31-36, erratum 10): the LPF-SMC filter against
// the exact solution of Eq. (35) for a held input, sign(0) = 0, the baseline
// SMC, its saturated variant, PD, and rejection of bad gains.
#include "core/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarm::core {
namespace {

// Inputs with the given coupled error (s = kp e^c for the second-order surface
// when e^c' = e^c'' = 0) and a non-trivial desired acceleration and own error.
ControllerInput InputWithCoupled(const Vec3& ec, const Vec3& ec_dot = Vec3::Zero(),
                                 const Vec3& ec_ddot = Vec3::Zero()) {
  ControllerInput in;
  in.desired.a_mps2 = Vec3(0.1, -0.2, 0.05);
  in.own.e = Vec3(0.4, -0.3, 2.0);
  in.own.e_dot = Vec3(-0.1, 0.2, 0.3);
  in.own.e_ddot = Vec3(0.01, 0.0, -0.02);
  in.coupled.e = ec;
  in.coupled.e_dot = ec_dot;
  in.coupled.e_ddot = ec_ddot;
  return in;
}

TEST(LpfSmcTest, FilterStepResponseIsTheExactSolutionOfEq35) {
  for (double zeta : {1.0, 2.5, 0.3}) {
    SCOPED_TRACE("zeta = " + std::to_string(zeta));
    // GIVEN s with a constant sign per axis (+, -, +), so u = -eta sign(s) is
    // held at [-eta, +eta, -eta] (Eq. 36), and tau_f(0) = 0
    const double eta = 1.3, period = 0.01, kp = 0.0625, kd = 0.5;
    const LpfSmc c(kp, kd, eta, zeta, period);
    const ControllerInput in = InputWithCoupled(Vec3(2.0, -1.0, 0.5));
    const Vec3 u(-eta, eta, -eta);
    ControllerState state;
    const long steps = std::lround(40.0 / zeta / period);  // 40 time constants
    for (long k = 0; k <= steps; ++k) {
      const ControllerOutput out = c.Step(state, in);
      // THEN at t = kT the applied tau_f is the continuous solution of
      // tau_f' + zeta tau_f = u with the input held: (u / zeta)(1 - e^{-zeta t})
      // (exact for a zero-order hold; only round-off, ~1e-15 per step, remains).
      const double t = k * period;
      const Vec3 exact = u / zeta * (-std::expm1(-zeta * t));
      ASSERT_LT((out.tau_f_mps2 - exact).norm(), 1e-12) << "step " << k;
      ASSERT_EQ(out.u_mps2, u);
      ASSERT_LT((out.tau_mps2 - (out.tau_s_mps2 + out.tau_f_mps2)).norm(), 1e-15);  // Eq. (33)
      state = out.next;
    }
    // AND it settles at u / zeta (e^{-40} ~ 4e-18)
    EXPECT_LT((state.tau_f_mps2 - u / zeta).norm(), 1e-12);
  }
}

TEST(LpfSmcTest, FilterDecaysFromANonZeroStateWithinOnePeriod) {
  // GIVEN tau_f[k] != 0 and u = +eta WHEN one step is taken
  const double eta = 1.0, zeta = 2.0, period = 0.01;
  const LpfSmc c(0.0625, 0.5, eta, zeta, period);
  ControllerState state;
  state.tau_f_mps2 = Vec3(0.3, -0.2, 0.0);
  const ControllerOutput out = c.Step(state, InputWithCoupled(Vec3(-1, -1, -1)));
  // THEN tau_f[k+1] = e^{-zeta T} tau_f[k] + (1 - e^{-zeta T}) u / zeta
  const double a = std::exp(-zeta * period);
  const Vec3 expected = a * state.tau_f_mps2 + (1 - a) * Vec3::Constant(eta) / zeta;
  EXPECT_LT((out.next.tau_f_mps2 - expected).norm(), 1e-15);
  // AND the value applied in this period is the state at its start (ZOH)
  EXPECT_EQ(out.tau_f_mps2, state.tau_f_mps2);
}

TEST(LpfSmcTest, SurfaceAndSmoothTermAreEqs31And34) {
  const double kp = 0.0625, kd = 0.5;
  const LpfSmc c(kp, kd, 1.0, 1.0, 0.01);
  const ControllerInput in = InputWithCoupled(Vec3(1, 2, 3), Vec3(-0.5, 0.1, 0.0), Vec3(0.2, 0.2, -4.0));
  const ControllerOutput out = c.Step(ControllerState(), in);
  EXPECT_LT((out.s - (in.coupled.e_ddot + kd * in.coupled.e_dot + kp * in.coupled.e)).norm(), 1e-15);
  EXPECT_LT((out.tau_s_mps2 - (in.desired.a_mps2 - kd * in.own.e_dot - kp * in.own.e)).norm(), 1e-15);
  // u = -eta sign(s), per axis (eta = 1 here)
  for (int l = 0; l < 3; ++l) EXPECT_EQ(out.u_mps2[l], -Sign(out.s[l]));
}

TEST(LpfSmcTest, ZeroSurfaceGivesZeroSwitching) {
  // Erratum 5: sign(0) = 0, so on the surface the filter input is zero.
  const LpfSmc c(0.0625, 0.5, 1.0, 1.0, 0.01);
  const ControllerOutput out = c.Step(ControllerState(), InputWithCoupled(Vec3::Zero()));
  EXPECT_EQ(out.s, Vec3::Zero());
  EXPECT_EQ(out.u_mps2, Vec3::Zero());
  EXPECT_EQ(out.next.tau_f_mps2, Vec3::Zero());
  EXPECT_EQ(Sign(0.0), 0.0);
}

TEST(SmcTest, IsTauSMinusEtaSignOfFirstOrderSurface) {
  // GIVEN the baseline of erratum 10 (slope 0.25, eta 0.77)
  const double slope = 0.25, eta = 0.77;
  const Smc c(slope, eta);
  const ControllerInput in = InputWithCoupled(Vec3(1.0, -4.0, 0.0), Vec3(0.1, 0.5, 0.0), Vec3(9, 9, 9));
  ControllerState state;
  state.tau_f_mps2 = Vec3(5, 5, 5);  // carried through untouched
  const ControllerOutput out = c.Step(state, in);
  // THEN s = e^c' + slope e^c (e^c'' unused), tau_s = p^d'' - slope e'
  const Vec3 s = in.coupled.e_dot + slope * in.coupled.e;
  EXPECT_LT((out.s - s).norm(), 1e-15);
  EXPECT_LT((out.tau_s_mps2 - (in.desired.a_mps2 - slope * in.own.e_dot)).norm(), 1e-15);
  // AND tau = tau_s - eta sign(s), unfiltered; s_z = 0 gives no switching
  EXPECT_EQ(out.u_mps2, Vec3(-eta, eta, 0.0));
  EXPECT_EQ(out.tau_f_mps2, out.u_mps2);
  EXPECT_LT((out.tau_mps2 - (out.tau_s_mps2 + Vec3(-eta, eta, 0.0))).norm(), 1e-15);
  EXPECT_EQ(out.next.tau_f_mps2, state.tau_f_mps2);
}

TEST(SatSmcTest, SaturatesOutsideTheBoundaryLayerAndIsLinearInside) {
  const double slope = 0.25, eta = 0.77, phi = 0.05;
  const SatSmc c(slope, eta, phi);
  // GIVEN s = [10 phi, -10 phi, phi / 2] (through e^c' only)
  const ControllerInput in = InputWithCoupled(Vec3::Zero(), Vec3(10 * phi, -10 * phi, 0.5 * phi));
  const ControllerOutput out = c.Step(ControllerState(), in);
  // THEN u = -eta sat(s / phi): saturated at -eta, +eta, and -eta / 2 inside
  EXPECT_NEAR(out.u_mps2.x(), -eta, 1e-15);
  EXPECT_NEAR(out.u_mps2.y(), eta, 1e-15);
  EXPECT_NEAR(out.u_mps2.z(), -0.5 * eta, 1e-15);
  EXPECT_LT((out.tau_mps2 - (in.desired.a_mps2 - slope * in.own.e_dot + out.u_mps2)).norm(), 1e-15);
  // AND it is continuous in s (no jump at s = 0, unlike sign)
  const ControllerOutput tiny = c.Step(ControllerState(), InputWithCoupled(Vec3::Zero(), Vec3::Constant(1e-9)));
  EXPECT_LT(tiny.u_mps2.norm(), 1e-6);
  // AND for |s| >> phi it agrees with the unfiltered SMC
  const Smc smc(slope, eta);
  const ControllerInput far = InputWithCoupled(Vec3(3, -2, 1));
  EXPECT_LT((c.Step(ControllerState(), far).tau_mps2 - smc.Step(ControllerState(), far).tau_mps2).norm(), 1e-15);
}

TEST(PdTest, HasNoRobustTerm) {
  const double kp = 0.0625, kd = 0.5;
  const Pd c(kp, kd);
  const ControllerInput in = InputWithCoupled(Vec3(1, -1, 2), Vec3(0.3, 0, 0), Vec3(0, 0.1, 0));
  const ControllerOutput out = c.Step(ControllerState(), in);
  EXPECT_EQ(out.tau_f_mps2, Vec3::Zero());
  EXPECT_EQ(out.u_mps2, Vec3::Zero());
  EXPECT_LT((out.tau_mps2 - (in.desired.a_mps2 - kd * in.own.e_dot - kp * in.own.e)).norm(), 1e-15);
  EXPECT_EQ(out.tau_mps2, out.tau_s_mps2);
  // s of Eq. (31) is still reported (for comparison plots).
  EXPECT_LT((out.s - (in.coupled.e_ddot + kd * in.coupled.e_dot + kp * in.coupled.e)).norm(), 1e-15);
}

TEST(ControllerTest, ConstructorsRejectNonPositiveGains) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf}) {
    SCOPED_TRACE("bad = " + std::to_string(bad));
    EXPECT_THROW(LpfSmc(bad, 0.5, 1, 1, 0.01), std::invalid_argument);
    EXPECT_THROW(LpfSmc(0.0625, bad, 1, 1, 0.01), std::invalid_argument);
    EXPECT_THROW(LpfSmc(0.0625, 0.5, bad, 1, 0.01), std::invalid_argument);
    EXPECT_THROW(LpfSmc(0.0625, 0.5, 1, bad, 0.01), std::invalid_argument);
    EXPECT_THROW(LpfSmc(0.0625, 0.5, 1, 1, bad), std::invalid_argument);
    EXPECT_THROW(Smc(bad, 0.77), std::invalid_argument);
    EXPECT_THROW(Smc(0.25, bad), std::invalid_argument);
    EXPECT_THROW(SatSmc(bad, 0.77, 0.05), std::invalid_argument);
    EXPECT_THROW(SatSmc(0.25, bad, 0.05), std::invalid_argument);
    EXPECT_THROW(SatSmc(0.25, 0.77, bad), std::invalid_argument);
    EXPECT_THROW(Pd(bad, 0.5), std::invalid_argument);
    EXPECT_THROW(Pd(0.0625, bad), std::invalid_argument);
  }
  // The message names the gain.
  try {
    LpfSmc(0.0625, 0.5, -2.0, 1, 0.01);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eta"), std::string::npos) << e.what();
  }
}

TEST(ControllerTest, NamesRoundTrip) {
  for (ControllerType t : {ControllerType::kLpfSmc, ControllerType::kSmc, ControllerType::kPd,
                           ControllerType::kSatSmc, ControllerType::kSuperTwisting}) {
    ControllerType parsed = ControllerType::kPd;
    ASSERT_TRUE(ParseControllerName(ControllerName(t), &parsed)) << ControllerName(t);
    EXPECT_EQ(parsed, t);
  }
  ControllerType unused;
  EXPECT_FALSE(ParseControllerName("lpf-smc", &unused));
  EXPECT_EQ(ControllerName(ControllerType::kLpfSmc), "lpf_smc");
}

}  // namespace
}  // namespace swarm::core
