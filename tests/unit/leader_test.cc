// Virtual leader trajectories (Section 2.2, Eq. 61 with erratum 8) and the
// leader's flight angles (Eq. 4): analytic derivatives against finite
// differences, the paper's altitude against brute-force quadrature, spline
// interpolation and continuity, and rejection of bad inputs.
#include "core/leader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_util.h"

namespace swarm::core {
namespace {

using test::CentralDifference;

constexpr double kPi = 3.14159265358979323846;
constexpr double kPaperGamma = kPi / 36.0;

std::shared_ptr<const Trajectory> PaperLeader() {
  return std::make_shared<PaperTrajectory>(80.0, 45.0, 20.0, 0.1, kPaperGamma, -100.0);  // Eq. (61)
}

WaypointTrajectory ClimbingWaypoints() {
  return WaypointTrajectory({0.0, 10.0, 25.0, 40.0, 60.0},
                            {Vec3(0, 0, -100), Vec3(400, 50, -110), Vec3(1000, -100, -140),
                             Vec3(1600, 20, -120), Vec3(2400, 0, -150)});
}

// A smooth test-only path whose flight path angle varies (the paper's and the
// helix's are constant), to exercise every term of FlightAngles.
class WavyTrajectory final : public Trajectory {
 public:
  PointKinematics Evaluate(double t) const override {
    PointKinematics k;
    k.p_m = Vec3(30 * t + 5 * std::sin(0.4 * t), 20 * std::cos(0.3 * t), -100 - 3 * t - 8 * std::sin(0.25 * t));
    k.v_mps = Vec3(30 + 2 * std::cos(0.4 * t), -6 * std::sin(0.3 * t), -3 - 2 * std::cos(0.25 * t));
    k.a_mps2 = Vec3(-0.8 * std::sin(0.4 * t), -1.8 * std::cos(0.3 * t), 0.5 * std::sin(0.25 * t));
    k.j_mps3 = Vec3(-0.32 * std::cos(0.4 * t), 0.54 * std::sin(0.3 * t), 0.125 * std::cos(0.25 * t));
    return k;
  }
};

struct Case {
  std::string name;
  std::shared_ptr<const Trajectory> trajectory;
  std::vector<double> times_s;  // away from spline knots (the jerk jumps there)
};

std::vector<Case> AllTrajectories() {
  const double period = kPi / 0.1;  // period of V_h for the paper leader
  return {
      {"paper", PaperLeader(), {0.0, 3.7, 17.2, 55.5, 100.0, 3 * period, 5 * period / 16, 431.9}},
      {"straight", std::make_shared<StraightTrajectory>(Vec3(10, -5, -100), 40.0, 0.7, 0.1),
       {0.0, 12.5, 99.0}},
      {"helix", std::make_shared<HelixTrajectory>(Vec3(0, 0, -100), 200.0, 30.0, 0.05, -1, 0.3),
       {0.0, 7.1, 33.3, 150.0}},
      {"waypoints", std::make_shared<WaypointTrajectory>(ClimbingWaypoints()), {1.3, 12.7, 31.1, 47.9, 59.2}},
      {"wavy", std::make_shared<WavyTrajectory>(), {0.0, 4.4, 21.0, 77.7}},
  };
}

// h = 1e-3 s: truncation h^2/6 |f'''| <= 2e-7 for every path here (largest
// third derivative: the helix's jerk, 200 * 0.15^3 = 0.68 m/s^3); round-off
// eps |p| / h <= 2.2e-16 * 2e4 / 1e-3 = 4.4e-9. 1e-6 leaves a margin of 5
// while a wrong term (a factor, a sign, a missing component) is >= 1e-3.
constexpr double kH = 1e-3;
constexpr double kTolFd = 1e-6;

TEST(TrajectoryTest, DerivativesMatchFiniteDifferences) {
  for (const Case& c : AllTrajectories()) {
    for (double t : c.times_s) {
      SCOPED_TRACE(c.name + " t = " + std::to_string(t));
      // GIVEN a trajectory WHEN evaluated around t
      const Trajectory& tr = *c.trajectory;
      const PointKinematics k = tr.Evaluate(t);
      const Vec3 v_fd = CentralDifference([&](double s) { return tr.Evaluate(s).p_m; }, t, kH);
      const Vec3 a_fd = CentralDifference([&](double s) { return tr.Evaluate(s).v_mps; }, t, kH);
      const Vec3 j_fd = CentralDifference([&](double s) { return tr.Evaluate(s).a_mps2; }, t, kH);
      // THEN velocity, acceleration and jerk are the derivatives of the level below
      EXPECT_LT((k.v_mps - v_fd).norm(), kTolFd) << k.v_mps.transpose() << " vs " << v_fd.transpose();
      EXPECT_LT((k.a_mps2 - a_fd).norm(), kTolFd) << k.a_mps2.transpose() << " vs " << a_fd.transpose();
      EXPECT_LT((k.j_mps3 - j_fd).norm(), kTolFd) << k.j_mps3.transpose() << " vs " << j_fd.transpose();
    }
  }
}

TEST(PaperTrajectoryTest, ClimbsAtConstantFlightPathAngle) {
  // GIVEN the leader of Eq. (61)
  const auto leader = PaperLeader();
  // WHEN evaluated at t = 0 THEN z(0) = -100 m and x, y follow Eq. (61)
  const PointKinematics k0 = leader->Evaluate(0.0);
  EXPECT_EQ(k0.p_m.z(), -100.0);
  EXPECT_DOUBLE_EQ(k0.p_m.x(), 80.0);
  EXPECT_DOUBLE_EQ(k0.p_m.y(), 20.0);
  for (double t : {0.0, 2.5, 15.7, 40.0, 99.99, 1000.0}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    const PointKinematics k = leader->Evaluate(t);
    // THEN z' = -V_h tan(gamma0) (erratum 8: NED, so the leader climbs)
    const double vh = std::hypot(k.v_mps.x(), k.v_mps.y());
    EXPECT_NEAR(k.v_mps.z(), -vh * std::tan(kPaperGamma), 1e-12);
    EXPECT_LT(k.v_mps.z(), 0.0);
    EXPECT_DOUBLE_EQ(k.p_m.x(), 80.0 + 45.0 * t);
    EXPECT_NEAR(k.p_m.y(), 20.0 * std::cos(0.1 * t), 1e-12);
  }
}

// Composite Simpson with compensated summation: an implementation of the
// altitude integral independent of the Gauss-Legendre panels under test.
double BruteForceAltitude(double t_end, int intervals) {
  const auto vh = [](double t) {
    const double vy = -20.0 * 0.1 * std::sin(0.1 * t);
    return std::sqrt(45.0 * 45.0 + vy * vy);
  };
  const double h = t_end / intervals;
  double sum = 0.0, comp = 0.0;
  const auto add = [&](double x) {
    const double y = x - comp;
    const double s = sum + y;
    comp = (s - sum) - y;
    sum = s;
  };
  add(vh(0.0));
  add(vh(t_end));
  for (int i = 1; i < intervals; ++i) add((i % 2 ? 4.0 : 2.0) * vh(i * h));
  return -100.0 - std::tan(kPaperGamma) * sum * h / 3.0;
}

TEST(PaperTrajectoryTest, AltitudeMatchesBruteForceQuadratureAtLargeTimes) {
  const auto leader = PaperLeader();
  for (double t : {10.0, 100.0, 1000.0}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    // GIVEN Simpson's rule with h = 2.5 ms (error T h^4 max|V_h''''| / 180 < 1e-12 m,
    // V_h'''' <= 1e-5 m/s^5) WHEN compared with the trajectory's z(t)
    const double expected = BruteForceAltitude(t, static_cast<int>(std::lround(t / 0.0025)) & ~1);
    // THEN they agree to 1e-7 m (relative 2.5e-11 of |z(1000)| ~ 4e3 m)
    EXPECT_NEAR(leader->Evaluate(t).p_m.z(), expected, 1e-7);
  }
}

TEST(PaperTrajectoryTest, RejectsVerticalFlightPathAngle) {
  EXPECT_THROW(PaperTrajectory(80, 45, 20, 0.1, kPi / 2, -100), std::invalid_argument);
  EXPECT_THROW(PaperTrajectory(80, 45, 20, 0.1, -2.0, -100), std::invalid_argument);
}

TEST(HelixTrajectoryTest, TurnsAtConstantRateAndRadius) {
  // GIVEN a clockwise-from-above helix (direction +1: chi increasing)
  const Vec3 centre(10, 20, -100);
  const HelixTrajectory helix(centre, 150.0, 30.0, 0.1, +1, 0.0);
  const Leader leader(std::make_shared<HelixTrajectory>(helix));
  for (double t : {0.0, 3.0, 40.0}) {
    const LeaderState s = leader.Evaluate(t);
    // THEN radius, horizontal speed, turn rate and flight path angle are constant
    EXPECT_NEAR((s.k.p_m - centre).head<2>().norm(), 150.0, 1e-9);
    EXPECT_NEAR(s.k.v_mps.head<2>().norm(), 30.0, 1e-12);
    EXPECT_NEAR(s.chi_dot_radps, 30.0 / 150.0, 1e-12);
    EXPECT_NEAR(s.gamma_rad, 0.1, 1e-12);
    EXPECT_NEAR(s.gamma_dot_radps, 0.0, 1e-12);
  }
}

TEST(TrajectoryTest, RejectsBadParameters) {
  EXPECT_THROW(StraightTrajectory(Vec3::Zero(), 0.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(StraightTrajectory(Vec3::Zero(), -5.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(HelixTrajectory(Vec3::Zero(), 0.0, 30.0, 0.0, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(HelixTrajectory(Vec3::Zero(), 100.0, 0.0, 0.0, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(HelixTrajectory(Vec3::Zero(), 100.0, 30.0, 0.0, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(HelixTrajectory(Vec3::Zero(), 100.0, 30.0, 0.0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(WaypointTrajectory({0.0}, {Vec3::Zero()}), std::invalid_argument);
  EXPECT_THROW(WaypointTrajectory({0.0, 1.0}, {Vec3::Zero()}), std::invalid_argument);
  EXPECT_THROW(WaypointTrajectory({0.0, 1.0, 1.0}, {Vec3::Zero(), Vec3::Ones(), Vec3::Ones()}),
               std::invalid_argument);
  EXPECT_THROW(WaypointTrajectory({0.0, 2.0, 1.0}, {Vec3::Zero(), Vec3::Ones(), Vec3::Ones()}),
               std::invalid_argument);
}

// ---- Waypoint spline ---------------------------------------------------------

// Left limit at knot t of the cubic piece ending there: the piece is a cubic,
// so a Taylor expansion from t - d to third order is exact (up to round-off).
PointKinematics LeftLimit(const Trajectory& tr, double t, double d) {
  const PointKinematics k = tr.Evaluate(t - d);
  PointKinematics l;
  l.p_m = k.p_m + k.v_mps * d + k.a_mps2 * (d * d / 2) + k.j_mps3 * (d * d * d / 6);
  l.v_mps = k.v_mps + k.a_mps2 * d + k.j_mps3 * (d * d / 2);
  l.a_mps2 = k.a_mps2 + k.j_mps3 * d;
  l.j_mps3 = k.j_mps3;
  return l;
}

TEST(WaypointTrajectoryTest, PassesThroughItsWaypoints) {
  const std::vector<double> t{0.0, 10.0, 25.0, 40.0, 60.0};
  const std::vector<Vec3> p{Vec3(0, 0, -100), Vec3(400, 50, -110), Vec3(1000, -100, -140),
                            Vec3(1600, 20, -120), Vec3(2400, 0, -150)};
  const WaypointTrajectory spline(t, p);
  for (size_t i = 0; i < t.size(); ++i) {
    SCOPED_TRACE("waypoint " + std::to_string(i));
    // Both sides of each knot reach the waypoint (left: the previous piece).
    EXPECT_LT((spline.Evaluate(t[i]).p_m - p[i]).norm(), 1e-9);
    if (i > 0) {
      EXPECT_LT((LeftLimit(spline, t[i], 0.5).p_m - p[i]).norm(), 1e-9);
    }
  }
}

TEST(WaypointTrajectoryTest, IsC2AtInteriorKnots) {
  const WaypointTrajectory spline = ClimbingWaypoints();
  for (double knot : {10.0, 25.0, 40.0}) {
    SCOPED_TRACE("knot " + std::to_string(knot));
    // GIVEN the pieces on either side of an interior knot
    const PointKinematics left = LeftLimit(spline, knot, 0.5);
    const PointKinematics right = spline.Evaluate(knot);  // the piece starting at the knot
    // THEN position, velocity and acceleration agree (round-off ~1e-12 of 1e3 m)
    EXPECT_LT((left.p_m - right.p_m).norm(), 1e-9);
    EXPECT_LT((left.v_mps - right.v_mps).norm(), 1e-9);
    EXPECT_LT((left.a_mps2 - right.a_mps2).norm(), 1e-9);
    // ... while the jerk jumps, so the knot is a real one (not a C3 accident).
    EXPECT_GT((left.j_mps3 - right.j_mps3).norm(), 1e-3);
  }
}

TEST(WaypointTrajectoryTest, NaturalEndsAndLinearExtension) {
  const WaypointTrajectory spline = ClimbingWaypoints();
  // Natural end conditions: zero second derivative at both ends.
  EXPECT_LT(spline.Evaluate(0.0).a_mps2.norm(), 1e-12);
  EXPECT_LT(LeftLimit(spline, 60.0, 0.5).a_mps2.norm(), 1e-9);
  // Outside the knots the path continues along the end tangent, continuously.
  const PointKinematics end = LeftLimit(spline, 60.0, 0.5);
  const PointKinematics after = spline.Evaluate(65.0);
  EXPECT_LT((after.p_m - (end.p_m + 5.0 * end.v_mps)).norm(), 1e-8);
  EXPECT_LT((after.v_mps - end.v_mps).norm(), 1e-9);
  EXPECT_EQ(after.a_mps2, Vec3::Zero());
  const PointKinematics start = spline.Evaluate(0.0);
  const PointKinematics before = spline.Evaluate(-3.0);
  EXPECT_LT((before.p_m - (start.p_m - 3.0 * start.v_mps)).norm(), 1e-8);
}

TEST(WaypointTrajectoryTest, TwoWaypointsGiveAStraightLine) {
  const WaypointTrajectory line({0.0, 10.0}, {Vec3(0, 0, -100), Vec3(400, 100, -120)});
  const PointKinematics k = line.Evaluate(2.5);
  EXPECT_LT((k.p_m - Vec3(100, 25, -105)).norm(), 1e-12);
  EXPECT_LT((k.v_mps - Vec3(40, 10, -2)).norm(), 1e-12);
  EXPECT_LT(k.a_mps2.norm(), 1e-12);
}

// ---- Flight angles -----------------------------------------------------------

double WrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(FlightAnglesTest, DerivativesMatchFiniteDifferences) {
  for (const Case& c : AllTrajectories()) {
    const Leader leader(c.trajectory);
    for (double t : c.times_s) {
      SCOPED_TRACE(c.name + " t = " + std::to_string(t));
      // GIVEN the leader's state around t
      const LeaderState s = leader.Evaluate(t);
      const LeaderState sp = leader.Evaluate(t + kH), sm = leader.Evaluate(t - kH);
      // THEN chi and gamma are those of Eq. (4)
      EXPECT_NEAR(s.chi_rad, std::atan2(s.k.v_mps.y(), s.k.v_mps.x()), 1e-15);
      EXPECT_NEAR(std::sin(s.gamma_rad), -s.k.v_mps.z() / s.k.v_mps.norm(), 1e-14);
      // AND their first and second derivatives match central differences
      // (angles wrapped; rates here are <= 0.2 rad/s and their third
      // derivatives <= 0.01 rad/s^3, so truncation is below 2e-9).
      EXPECT_NEAR(s.chi_dot_radps, WrapPi(sp.chi_rad - sm.chi_rad) / (2 * kH), 1e-7);
      EXPECT_NEAR(s.gamma_dot_radps, (sp.gamma_rad - sm.gamma_rad) / (2 * kH), 1e-7);
      EXPECT_NEAR(s.chi_ddot_radps2, (sp.chi_dot_radps - sm.chi_dot_radps) / (2 * kH), 1e-7);
      EXPECT_NEAR(s.gamma_ddot_radps2, (sp.gamma_dot_radps - sm.gamma_dot_radps) / (2 * kH), 1e-7);
    }
  }
}

TEST(FlightAnglesTest, PaperLeaderHasConstantFlightPathAngle) {
  const Leader leader(PaperLeader());
  for (double t : {0.0, 12.0, 80.0}) {
    const LeaderState s = leader.Evaluate(t);
    EXPECT_NEAR(s.gamma_rad, kPaperGamma, 1e-14);
    EXPECT_NEAR(s.gamma_dot_radps, 0.0, 1e-14);
    EXPECT_NEAR(s.gamma_ddot_radps2, 0.0, 1e-14);
  }
}

TEST(FlightAnglesTest, WavyPathHasNonTrivialRates) {
  // Guard for the finite-difference test above: the wavy path does exercise
  // the gamma terms (a zero rate would make that check vacuous).
  const Leader leader(std::make_shared<WavyTrajectory>());
  const LeaderState s = leader.Evaluate(4.4);
  EXPECT_GT(std::abs(s.gamma_dot_radps), 1e-3);
  EXPECT_GT(std::abs(s.gamma_ddot_radps2), 1e-4);
  EXPECT_GT(std::abs(s.chi_dot_radps), 1e-3);
}

TEST(LeaderTest, CarriesTheRollSchedule) {
  const Leader leader(PaperLeader(), Signal(0.1, 0.0, {{0.3, 0.5, 0.2}}));
  const LeaderState s = leader.Evaluate(2.0);
  EXPECT_NEAR(s.roll_rad, 0.1 + 0.3 * std::sin(1.2), 1e-15);
  EXPECT_NEAR(s.roll_dot_radps, 0.15 * std::cos(1.2), 1e-15);
  EXPECT_NEAR(s.roll_ddot_radps2, -0.075 * std::sin(1.2), 1e-15);
}

TEST(FlightAnglesTest, RejectsZeroHorizontalSpeed) {
  // GIVEN a vertical climb (course undefined) THEN the angles are refused.
  PointKinematics k;
  k.v_mps = Vec3(0.0, 0.0, -10.0);
  LeaderState s;
  EXPECT_THROW(FlightAngles(k, &s), std::invalid_argument);
  const Leader vertical(std::make_shared<StraightTrajectory>(Vec3::Zero(), 10.0, 0.0, kPi / 2));
  EXPECT_THROW(vertical.Evaluate(1.0), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::core

namespace swarm::core {
namespace {

TEST(NonVirtualLeaderTest, NavigationStateGivesTheTrajectorysAnglesAndRates) {
  // GIVEN a helix flown by a "real" leader whose navigation solution is exact
  const HelixTrajectory helix(Vec3(0, 0, -100), 300.0, 40.0, 0.05, -1, 0.3);
  const Leader virtual_leader(std::make_shared<HelixTrajectory>(helix));
  for (double t : {0.0, 3.7, 41.0}) {
    const LeaderState want = virtual_leader.Evaluate(t);
    const PointKinematics k = helix.Evaluate(t);
    // WHEN the leader state is rebuilt from p, v, a, j alone
    const LeaderState got = LeaderStateFromNavigation(t, k.p_m, k.v_mps, k.a_mps2, k.j_mps3);
    // THEN angles and rates agree with the virtual leader's (same formulas, same inputs)
    EXPECT_EQ(got.chi_rad, want.chi_rad);
    EXPECT_EQ(got.gamma_rad, want.gamma_rad);
    EXPECT_EQ(got.chi_dot_radps, want.chi_dot_radps);
    EXPECT_EQ(got.chi_ddot_radps2, want.chi_ddot_radps2);
    EXPECT_EQ(got.gamma_dot_radps, want.gamma_dot_radps);
    EXPECT_EQ(got.roll_rad, 0.0);
    // and the course rate is the helix's turn rate, -V_h / R (direction -1)
    EXPECT_NEAR(got.chi_dot_radps, -40.0 / 300.0, 1e-12);
  }
}

TEST(NonVirtualLeaderTest, WithoutJerkOnlyTheSecondDerivativesChange) {
  // GIVEN the paper's leader, whose turn rate varies (non-zero jerk)
  const PaperTrajectory paper(80, 45, 20, 0.1, 0.087266462599716474, -100);
  const PointKinematics k = paper.Evaluate(10.0);
  ASSERT_GT(k.j_mps3.norm(), 1e-3);
  // WHEN a navigation solution without jerk is used
  const LeaderState exact = LeaderStateFromNavigation(10.0, k.p_m, k.v_mps, k.a_mps2, k.j_mps3);
  const LeaderState no_jerk = LeaderStateFromNavigation(10.0, k.p_m, k.v_mps, k.a_mps2);
  // THEN angles and first derivatives are unchanged, and chi'' misses the
  // jerk term vx jy / V_h^2 (about 3.7e-4 rad/s^2 here)
  EXPECT_EQ(no_jerk.chi_rad, exact.chi_rad);
  EXPECT_EQ(no_jerk.chi_dot_radps, exact.chi_dot_radps);
  EXPECT_EQ(no_jerk.gamma_dot_radps, exact.gamma_dot_radps);
  const double vh2 = k.v_mps.head<2>().squaredNorm();
  EXPECT_NEAR(exact.chi_ddot_radps2 - no_jerk.chi_ddot_radps2,
              (k.v_mps.x() * k.j_mps3.y() - k.v_mps.y() * k.j_mps3.x()) / vh2, 1e-12);
  EXPECT_GT(std::abs(exact.chi_ddot_radps2 - no_jerk.chi_ddot_radps2), 1e-4);
}

}  // namespace
}  // namespace swarm::core
