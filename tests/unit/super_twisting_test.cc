// Super-twisting, explicit (core/super_twisting.h) and implicit
// (core/implicit_super_twisting.h): the discretisation of v' = -k2 sign(s)
// for a held sign, the continuous applied term, sign(0) = 0; the implicit
// step solves its own equations; and the defining property on the loop
// s' = g (u + d): with Levant's gains for |d'| <= C, s enters an O(T^2) band
// and v tends to -d; the implicit scheme does it without the sampling chatter.
#include "core/implicit_super_twisting.h"
#include "core/super_twisting.h"

#include <random>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarm::core {
namespace {

constexpr double kPeriod_s = 0.01;

ControllerInput InputWithSurface(const Vec3& ec, const Vec3& ec_dot) {
  ControllerInput in;
  in.desired.a_mps2 = Vec3(0.1, -0.2, 0.05);
  in.own.e = Vec3(0.4, -0.3, 2.0);
  in.own.e_dot = Vec3(-0.1, 0.2, 0.3);
  in.coupled.e = ec;
  in.coupled.e_dot = ec_dot;
  return in;
}

TEST(SuperTwistingTest, IntegralTermIsTheExactIntegralOfTheHeldSign) {
  // GIVEN s = e^c' + lambda e^c with signs (+, -, 0) held, v(0) = 0
  const double slope = 0.25, k1 = 1.2, k2 = 0.7;
  const SuperTwisting c(slope, k1, k2, kPeriod_s);
  const Vec3 ec(2.0, -1.0, 0.0), ec_dot(0.1, 0.05, 0.0);
  const Vec3 s = ec_dot + slope * ec;  // (0.6, -0.2, 0)
  const ControllerInput in = InputWithSurface(ec, ec_dot);
  ControllerState state;
  for (int k = 0; k <= 500; ++k) {
    const ControllerOutput out = c.Step(state, in);
    // THEN at step k, v = -k2 k T sign(s) and the applied robust term is
    // -k1 |s|^(1/2) sign(s) + v; tau = p^d'' - lambda e' + that (as Smc's tau^s)
    ASSERT_LT((out.s - s).norm(), 1e-15);
    for (int l = 0; l < 3; ++l) {
      const double sgn = l == 0 ? 1.0 : (l == 1 ? -1.0 : 0.0);
      const double v = -k2 * k * kPeriod_s * sgn;
      ASSERT_NEAR(state.sta_v_mps2[l], v, 1e-12) << "step " << k << " axis " << l;
      ASSERT_NEAR(out.tau_f_mps2[l], -k1 * std::sqrt(std::abs(s[l])) * sgn + v, 1e-12);
      ASSERT_EQ(out.u_mps2[l], -k2 * sgn);
    }
    ASSERT_LT((out.tau_s_mps2 - (in.desired.a_mps2 - slope * in.own.e_dot)).norm(), 1e-15);
    ASSERT_LT((out.tau_mps2 - (out.tau_s_mps2 + out.tau_f_mps2)).norm(), 1e-15);
    state = out.next;
  }
  // AND the filter state of the LPF-SMC is untouched
  EXPECT_EQ(state.tau_f_mps2, Vec3::Zero());
}

TEST(SuperTwistingTest, TheAppliedTermIsContinuousInS) {
  // GIVEN v = 0 WHEN s crosses zero by +-1e-10 THEN the applied term moves by
  // k1 * 2e-5 only (the SMC would jump by 2 eta)
  const SuperTwisting c(0.25, 1.2, 0.7, kPeriod_s);
  const ControllerOutput a = c.Step(ControllerState(), InputWithSurface(Vec3::Zero(), Vec3::Constant(1e-10)));
  const ControllerOutput b = c.Step(ControllerState(), InputWithSurface(Vec3::Zero(), Vec3::Constant(-1e-10)));
  EXPECT_LT((a.tau_f_mps2 - b.tau_f_mps2).cwiseAbs().maxCoeff(), 1.2 * 2.0 * 1e-5 * 1.0001);
}

// Its own loop: s' = u + d(t), d = A cos(w t), |d'| <= C = A w, integrated
// exactly for u held over each period (s is linear in u; d's integral is
// closed-form).
TEST(SuperTwistingTest, LevantGainsDriveSIntoAnOrderT2BandAndVToMinusD) {
  const double amplitude = 0.3, omega = 0.5, c_bound = amplitude * omega;
  const SuperTwistingGains g = LevantGains(c_bound);
  EXPECT_DOUBLE_EQ(g.k1, 1.5 * std::sqrt(c_bound));
  EXPECT_DOUBLE_EQ(g.k2, 1.1 * c_bound);
  // slope irrelevant here: the surface is fed directly as e^c' with e^c = 0
  const SuperTwisting c(1.0, g.k1, g.k2, kPeriod_s);
  ControllerState state;
  double s = 2.0;  // far off
  double max_s_late = 0.0, max_v_err_late = 0.0, reached_s = -1.0;
  const long steps = std::lround(60.0 / kPeriod_s);
  for (long k = 0; k < steps; ++k) {
    const double t = k * kPeriod_s;
    const ControllerOutput out = c.Step(state, InputWithSurface(Vec3::Zero(), Vec3(s, 0.0, 0.0)));
    const double u = out.tau_f_mps2[0];  // the robust term: s' = u + d
    s += u * kPeriod_s + amplitude / omega * (std::sin(omega * (t + kPeriod_s)) - std::sin(omega * t));
    state = out.next;
    if (reached_s < 0.0 && std::abs(s) < 1e-3) reached_s = t;
    if (t >= 30.0) {
      max_s_late = std::max(max_s_late, std::abs(s));
      max_v_err_late = std::max(max_v_err_late, std::abs(state.sta_v_mps2[0] + amplitude * std::cos(omega * (t + kPeriod_s))));
    }
  }
  // THEN s reaches the band within 30 s (finite-time convergence; from 2 m/s
  // with k1 = 0.58, k2 = 0.165 it takes about 3 s), stays in |s| <= 10 k2 T^2
  // (discrete STA accuracy O(T^2): 1.65e-4 here), and v tracks -d to within
  // O(T) (10 k2 T = 0.0165 m/s^2, 5 % of A)
  EXPECT_GE(reached_s, 0.0);
  EXPECT_LT(reached_s, 30.0);
  EXPECT_LT(max_s_late, 10.0 * g.k2 * kPeriod_s * kPeriod_s);
  EXPECT_LT(max_v_err_late, 10.0 * g.k2 * kPeriod_s);
  // AND the other axes, with s = 0 throughout, never move
  EXPECT_EQ(state.sta_v_mps2[1], 0.0);
  EXPECT_EQ(state.sta_v_mps2[2], 0.0);
}

// The loop s' = g (u + d) with d = A cos(w t), integrated exactly for u held
// over each period; returns the total variation of u per second over
// [30 s, 60 s) and the largest |s| there.
struct LoopFigures {
  double tv_u_per_s = 0.0, max_s_late = 0.0, max_u_plus_d_late = 0.0;
};
LoopFigures RunLoop(const Controller& c, double g, double amplitude, double omega) {
  ControllerState state;
  LoopFigures f;
  double s = 2.0, u_prev = 0.0;
  const long steps = std::lround(60.0 / kPeriod_s);
  for (long k = 0; k < steps; ++k) {
    const double t = k * kPeriod_s;
    const ControllerOutput out = c.Step(state, InputWithSurface(Vec3::Zero(), Vec3(s, 0.0, 0.0)));
    const double u = out.tau_f_mps2[0];
    s += g * (u * kPeriod_s + amplitude / omega * (std::sin(omega * (t + kPeriod_s)) - std::sin(omega * t)));
    state = out.next;
    if (t >= 30.0) {
      f.tv_u_per_s += std::abs(u - u_prev) / 30.0;
      f.max_s_late = std::max(f.max_s_late, std::abs(s));
      f.max_u_plus_d_late = std::max(f.max_u_plus_d_late, std::abs(u + amplitude * std::cos(omega * t)));
    }
    u_prev = u;
  }
  return f;
}

TEST(ImplicitSuperTwistingTest, FollowsMinusDWithoutTheSamplingChatter) {
  // GIVEN d = 0.3 cos(0.5 t) (TV of d: 2 A w / pi = 0.0955 per s) and the
  // input weight g = 3 (a vehicle with h_ii = 3)
  const double amplitude = 0.3, omega = 0.5, g = 3.0;
  const double tv_d = 2.0 * amplitude * omega / M_PI;
  // Levant's gains for a bound four times the true |d'| = A w, as the paper
  // scenario's Delta~ + epsilon = 0.65 over-bounds its own
  const SuperTwistingGains k = LevantGains(4.0 * amplitude * omega);
  const LoopFigures imp = RunLoop(ImplicitSuperTwisting(1.0, k.k1, k.k2, kPeriod_s, g), g, amplitude, omega);
  // (the same k1 and k2: both act on s, whose input weight is g)
  const LoopFigures exp = RunLoop(SuperTwisting(1.0, k.k1, k.k2, kPeriod_s), g, amplitude, omega);
  std::printf("TV(u): implicit %.4f, explicit %.4f, TV(d) %.4f per s; max |s|: %.2e, %.2e\n", imp.tv_u_per_s,
              exp.tv_u_per_s, tv_d, imp.max_s_late, exp.max_s_late);
  // THEN the implicit u follows -d one period late (|u + d| <= A w T plus
  // round-off) and varies no more than d itself does (5 %)
  EXPECT_LT(imp.max_u_plus_d_late, 1.5 * amplitude * omega * kPeriod_s);
  EXPECT_LT(imp.tv_u_per_s, 1.05 * tv_d);
  // AND s stays within what d moves it in one period, g A T
  EXPECT_LT(imp.max_s_late, 1.01 * g * amplitude * kPeriod_s);
  // AND the explicit scheme, on the same loop, varies its u many times more
  EXPECT_GT(exp.tv_u_per_s, 5.0 * tv_d);
}

TEST(ImplicitSuperTwistingTest, EachStepSolvesTheImplicitEquations) {
  // For random s, v and gains: s^ = s + g T u, u = -k1 |s^|^(1/2) Sgn(s^) + v+,
  // v+ = v - k2 T Sgn(s^), with Sgn(s^) = sign(s^) when s^ != 0 and some
  // value in [-1, 1] when s^ = 0 (it is -u_mps2 / k2).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> val(-1.0, 1.0), gain(0.1, 3.0);
  for (int n = 0; n < 2000; ++n) {
    const double k1 = gain(rng), k2 = gain(rng), g = gain(rng), slope = gain(rng);
    const double scale = n % 2 ? 1e-4 : 1.0;  // half of them near the band
    const ImplicitSuperTwisting c(slope, k1, k2, kPeriod_s, g);
    ControllerState state;
    state.sta_v_mps2 = Vec3(val(rng), val(rng), val(rng)) * scale;
    const Vec3 ec_dot = Vec3(val(rng), val(rng), val(rng)) * scale;
    const ControllerOutput out = c.Step(state, InputWithSurface(Vec3::Zero(), ec_dot));
    for (int l = 0; l < 3; ++l) {
      const double s = out.s[l], u = out.tau_f_mps2[l], v_next = out.next.sta_v_mps2[l];
      const double s_hat = s + g * kPeriod_s * u;
      const double sgn = -out.u_mps2[l] / k2;
      ASSERT_LE(std::abs(sgn), 1.0 + 1e-12);
      ASSERT_NEAR(v_next, state.sta_v_mps2[l] - k2 * kPeriod_s * sgn, 1e-12) << n;
      if (std::abs(sgn) < 1.0) {
        // the set-valued branch: s^ = 0 (to round-off of s), u = v+
        ASSERT_NEAR(s_hat, 0.0, 1e-15 + 1e-13 * std::abs(s)) << n;
        ASSERT_EQ(u, v_next) << n;
      } else {
        ASSERT_DOUBLE_EQ(sgn, Sign(s_hat)) << n;
        ASSERT_NEAR(u, -k1 * std::sqrt(std::abs(s_hat)) * Sign(s_hat) + v_next, 1e-9) << n;
      }
    }
  }
}

TEST(SuperTwistingTest, RejectsBadGains) {
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(SuperTwisting(bad, 1.2, 0.7, kPeriod_s), std::invalid_argument);
    EXPECT_THROW(SuperTwisting(0.25, bad, 0.7, kPeriod_s), std::invalid_argument);
    EXPECT_THROW(SuperTwisting(0.25, 1.2, bad, kPeriod_s), std::invalid_argument);
    EXPECT_THROW(SuperTwisting(0.25, 1.2, 0.7, bad), std::invalid_argument);
    EXPECT_THROW(LevantGains(bad), std::invalid_argument);
    EXPECT_THROW(ImplicitSuperTwisting(bad, 1.2, 0.7, kPeriod_s, 1.0), std::invalid_argument);
    EXPECT_THROW(ImplicitSuperTwisting(0.25, bad, 0.7, kPeriod_s, 1.0), std::invalid_argument);
    EXPECT_THROW(ImplicitSuperTwisting(0.25, 1.2, bad, kPeriod_s, 1.0), std::invalid_argument);
    EXPECT_THROW(ImplicitSuperTwisting(0.25, 1.2, 0.7, bad, 1.0), std::invalid_argument);
    EXPECT_THROW(ImplicitSuperTwisting(0.25, 1.2, 0.7, kPeriod_s, bad), std::invalid_argument);
  }
  try {
    SuperTwisting(0.25, 1.2, -3.0, kPeriod_s);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarm::core
