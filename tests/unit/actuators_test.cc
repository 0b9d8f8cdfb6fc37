// Actuator limits (core/actuators.h) and the anti-windup rule
// (core::ClampWindup): the bounds and rates always hold, the lift is the
// nearest feasible one, nothing changes when nothing is cut, and a
// controller's state never moves further in a direction that was cut.
#include "core/actuators.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/agent.h"
#include "core/controller.h"
#include "core/types.h"

namespace swarm::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kT = 0.01;

ActuatorLimits Limits() {
  ActuatorLimits a;
  a.enabled = true;  // the defaults: a small fixed-wing UAV
  return a;
}

AircraftInputs Inputs(double tdm, double n, double phi) {
  AircraftInputs in;
  in.thrust_minus_drag_per_mass_mps2 = tdm;
  in.load_factor = n;
  in.bank_rad = phi;
  return in;
}

ActuatorLimits NoRates(ActuatorLimits a) {
  a.thrust_minus_drag_rate_mps3 = a.load_factor_rate_per_s = a.bank_rate_radps = INFINITY;
  return a;
}

bool Same(const AircraftInputs& a, const AircraftInputs& b) {
  return a.thrust_minus_drag_per_mass_mps2 == b.thrust_minus_drag_per_mass_mps2 && a.load_factor == b.load_factor &&
         a.bank_rad == b.bank_rad;
}

// Lift per mass in the plane normal to the velocity, (right, up) [m/s^2].
Eigen::Vector2d Lift(const AircraftInputs& in) {
  return kGravity_mps2 * in.load_factor * Eigen::Vector2d(std::sin(in.bank_rad), std::cos(in.bank_rad));
}

TEST(ActuatorsTest, DisabledOrWithinTheLimitsTheCommandIsFlownBitForBit) {
  const AircraftInputs level = Inputs(0.85, 0.996, 0.0);
  const AircraftInputs cmd = Inputs(1.234567, 1.1, 0.3);
  const LimitedInputs off = LimitInputs(ActuatorLimits{}, Inputs(40.0, 9.0, 3.0), level, kT);
  EXPECT_EQ(off.saturated, 0u);
  EXPECT_TRUE(Same(off.applied, Inputs(40.0, 9.0, 3.0)));
  // Within the bounds and one period's rates of the previous inputs.
  const AircraftInputs prev = Inputs(1.2, 1.09, 0.295);
  const LimitedInputs on = LimitInputs(Limits(), cmd, prev, kT);
  EXPECT_EQ(on.saturated, 0u);
  EXPECT_TRUE(Same(on.applied, cmd));
}

TEST(ActuatorsTest, EachBoundCutsItsInputAndSaysWhich) {
  const ActuatorLimits a = NoRates(Limits());
  const AircraftInputs prev = Inputs(0.0, 1.0, 0.0);
  LimitedInputs r = LimitInputs(a, Inputs(7.5, 1.0, 0.0), prev, kT);
  EXPECT_EQ(r.saturated, kThrustBound);
  EXPECT_EQ(r.applied.thrust_minus_drag_per_mass_mps2, 5.0);
  r = LimitInputs(a, Inputs(-9.0, 1.0, 0.0), prev, kT);
  EXPECT_EQ(r.applied.thrust_minus_drag_per_mass_mps2, -3.0);
  r = LimitInputs(a, Inputs(0.0, 6.0, 0.1), prev, kT);
  EXPECT_EQ(r.saturated, kLoadFactorBound);
  EXPECT_EQ(r.applied.load_factor, 3.5);
  EXPECT_EQ(r.applied.bank_rad, 0.1);  // the direction of the lift kept
  // Beyond the bank limit: the projection on the 45 deg edge, n cos(15 deg).
  r = LimitInputs(a, Inputs(0.0, 2.0, -60.0 * kDeg), prev, kT);
  EXPECT_EQ(r.saturated, kBankBound);
  EXPECT_DOUBLE_EQ(r.applied.bank_rad, -45.0 * kDeg);
  EXPECT_NEAR(r.applied.load_factor, 2.0 * std::cos(15.0 * kDeg), 1e-15);
  // A push down (lift wanted downwards, |phi| > 90 deg) gets no lift at all,
  // not a banked lift upwards: n_min = 0.
  r = LimitInputs(a, Inputs(0.0, 0.5, 170.0 * kDeg), prev, kT);
  EXPECT_EQ(r.saturated, kBankBound | kLoadFactorBound);
  EXPECT_EQ(r.applied.load_factor, 0.0);
}

TEST(ActuatorsTest, TheLiftFlownIsTheNearestFeasibleOne) {
  // GIVEN random commands over the whole circle, with n_min > 0 as well.
  ActuatorLimits a = NoRates(Limits());
  SplitMix64Stream rng{7};
  for (double n_min : {0.0, 0.3}) {
    a.load_factor_min = n_min;
    for (int k = 0; k < 300; ++k) {
      const AircraftInputs cmd = Inputs(0.0, 5.0 * rng.Uniform01(), kPi * (2.0 * rng.Uniform01() - 1.0));
      // WHEN it is limited
      const LimitedInputs r = LimitInputs(a, cmd, Inputs(0.0, 1.0, 0.0), kT);
      ASSERT_TRUE(WithinBounds(a, r.applied, 1e-12));
      // THEN no feasible lift on a fine grid is nearer to the commanded one.
      const double d = (Lift(r.applied) - Lift(cmd)).norm();
      double best = INFINITY;
      for (int i = 0; i <= 200; ++i) {
        for (int j = 0; j <= 200; ++j) {
          const AircraftInputs f = Inputs(0.0, n_min + (a.load_factor_max - n_min) * i / 200.0,
                                          a.bank_max_rad * (2.0 * j / 200.0 - 1.0));
          best = std::min(best, (Lift(f) - Lift(cmd)).norm());
        }
      }
      EXPECT_LE(d, best + 1e-12) << "command n " << cmd.load_factor << " phi " << cmd.bank_rad;
      // and the grid finds one almost as near (its cells are at most 0.17 by
      // 0.27 m/s^2: the nearest grid point is within 0.16 of any feasible one).
      EXPECT_LE(best, d + 0.16);
    }
  }
}

TEST(ActuatorsTest, RatesAndBoundsHoldOverAnyCommandSequence) {
  // GIVEN wild commands, one per period, from trim.
  const ActuatorLimits a = Limits();
  SplitMix64Stream rng{11};
  AircraftInputs prev = Inputs(0.85, 0.996, 0.0);
  bool each_rate_active[3] = {false, false, false};
  for (int k = 0; k < 5000; ++k) {
    const AircraftInputs cmd =
        Inputs(20.0 * (rng.Uniform01() - 0.5), 6.0 * rng.Uniform01(), kPi * (2.0 * rng.Uniform01() - 1.0));
    const LimitedInputs r = LimitInputs(a, cmd, prev, kT);
    // THEN the bounds hold and no input moves faster than its rate.
    ASSERT_TRUE(WithinBounds(a, r.applied, 1e-12)) << k;
    EXPECT_LE(std::abs(r.applied.thrust_minus_drag_per_mass_mps2 - prev.thrust_minus_drag_per_mass_mps2),
              a.thrust_minus_drag_rate_mps3 * kT + 1e-12);
    EXPECT_LE(std::abs(r.applied.load_factor - prev.load_factor), a.load_factor_rate_per_s * kT + 1e-12);
    EXPECT_LE(std::abs(r.applied.bank_rad - prev.bank_rad), a.bank_rate_radps * kT + 1e-12);
    each_rate_active[0] |= (r.saturated & kThrustRate) != 0;
    each_rate_active[1] |= (r.saturated & kLoadFactorRate) != 0;
    each_rate_active[2] |= (r.saturated & kBankRate) != 0;
    EXPECT_EQ(r.saturated == 0, Same(r.applied, cmd));
    prev = r.applied;
  }
  EXPECT_TRUE(each_rate_active[0] && each_rate_active[1] && each_rate_active[2]);
}

TEST(ActuatorsTest, AStepIsReachedAtTheRateLimit) {
  // 30 deg of bank at 60 deg/s: 0.5 s, 50 periods, then held exactly.
  const ActuatorLimits a = Limits();
  AircraftInputs prev = Inputs(0.0, 1.0, 0.0);
  const AircraftInputs cmd = Inputs(0.0, 1.0, 30.0 * kDeg);
  int steps = 0;
  while (LimitInputs(a, cmd, prev, kT).saturated != 0) {
    prev = LimitInputs(a, cmd, prev, kT).applied;
    ++steps;
    ASSERT_LT(steps, 1000);
  }
  EXPECT_NEAR(steps, 50, 1);
}

TEST(AntiWindupTest, AStateComponentNeverMovesFurtherInTheDirectionThatWasCut) {
  ControllerState state, next;
  state.tau_f_mps2 = Vec3(0.5, 0.5, -0.2);
  next.tau_f_mps2 = Vec3(0.6, 0.4, -0.3);  // x up, y down, z down
  state.sta_v_mps2 = Vec3(1.0, 1.0, 1.0);
  next.sta_v_mps2 = Vec3(1.1, 0.9, 1.0);
  // The output was cut downwards in x and z (excess < 0), not in y.
  const ControllerState r = ClampWindup(state, next, Vec3(-0.3, 0.0, -0.1));
  EXPECT_EQ(r.tau_f_mps2.x(), 0.5);   // would have grown further into the cut: held
  EXPECT_EQ(r.tau_f_mps2.y(), 0.4);   // not cut
  EXPECT_EQ(r.tau_f_mps2.z(), -0.3);  // moves away from the cut: goes on
  EXPECT_EQ(r.sta_v_mps2.x(), 1.0);
  EXPECT_EQ(r.sta_v_mps2.y(), 0.9);
  EXPECT_EQ(r.sta_v_mps2.z(), 1.0);
  // Nothing cut: next as it is.
  const ControllerState same = ClampWindup(state, next, Vec3::Zero());
  EXPECT_EQ(same.tau_f_mps2, next.tau_f_mps2);
  EXPECT_EQ(same.sta_v_mps2, next.sta_v_mps2);
}

// An agent with one neighbour-free vehicle: the command for a given error.
ControlResult ControlOf(const ActuatorLimits& limits, const Vec3& e_m, bool anti_windup, const ControllerState& s) {
  ActuatorLimits a = limits;
  a.anti_windup = anti_windup;
  const Agent agent(Clearance{}, 1.0, {}, {}, std::make_shared<LpfSmc>(1.0, 2.0, 1.0, 1.0, kT), a, kT);
  TrackResult track;
  track.error.e = e_m;
  Measurement own;
  own.v_mps = Vec3(45.0, 0.0, 0.0);
  own.speed_mps = 45.0;
  const AircraftInputs prev = PointMassPlant::TrimInputs(StateFromPositionVelocity(Vec3::Zero(), own.v_mps));
  return agent.Control(s, track, std::vector<ErrorTriple>{}, own, &prev);
}

TEST(AgentLimitsTest, TheAgentSendsLimitedInputsAndLogsTheirTau) {
  // A small error: nothing cut, the same as ideal actuators, bit for bit.
  ControllerState s;
  const ControlResult ideal = ControlOf(ActuatorLimits{}, Vec3(0.0, 0.01, 0.0), true, s);
  const ControlResult small = ControlOf(Limits(), Vec3(0.0, 0.01, 0.0), true, s);
  EXPECT_EQ(small.saturated, 0u);
  EXPECT_TRUE(Same(small.inputs, ideal.inputs));
  EXPECT_EQ(small.tau_applied_mps2, small.out.tau_mps2);
  EXPECT_EQ(small.out.next.tau_f_mps2, ideal.out.next.tau_f_mps2);
  // 200 m to the left: a hard right turn is wanted, the bank rate cuts it.
  s.tau_f_mps2 = Vec3(0.0, 0.3, 0.0);
  const ControlResult big = ControlOf(Limits(), Vec3(0.0, -200.0, 0.0), true, s);
  EXPECT_NE(big.saturated & kBankRate, 0u);
  EXPECT_TRUE(WithinBounds(Limits(), big.inputs));
  EXPECT_LE(std::abs(big.inputs.bank_rad), Limits().bank_rate_radps * kT + 1e-15);
  EXPECT_GT(big.out.tau_mps2.y(), big.tau_applied_mps2.y());  // less to the right than asked
  // Anti-windup: the filter, driven to the right (u_y > 0), is held there;
  // without it, it goes on growing.
  EXPECT_EQ(big.out.next.tau_f_mps2.y(), 0.3);
  const ControlResult wound = ControlOf(Limits(), Vec3(0.0, -200.0, 0.0), false, s);
  EXPECT_GT(wound.out.next.tau_f_mps2.y(), 0.3);
}

}  // namespace
}  // namespace swarm::core
