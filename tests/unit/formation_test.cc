// Formation frames R_r (Eqs. 2, 16, 17), their angular velocities (Eq. 22)
// and the desired state p^d with the Coriolis terms (Eqs. 14-21), against
// finite differences.
#include "core/formation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/leader.h"
#include "test_util.h"

namespace swarm::core {
namespace {

using test::CentralDifference;

constexpr double kPi = 3.14159265358979323846;

Mat3 Skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

struct LeaderCase {
  std::string name;
  std::shared_ptr<const Leader> leader;
};

std::vector<LeaderCase> Leaders() {
  // A non-trivial roll schedule so that R_b differs from R_0 and its rates
  // have every term of the Euler-rate relation.
  const Signal roll(0.1, 0.0, {{0.3, 0.5, 0.2}, {0.05, 1.3, 0.0}});
  return {
      {"paper", std::make_shared<Leader>(
                    std::make_shared<PaperTrajectory>(80.0, 45.0, 20.0, 0.1, kPi / 36, -100.0), roll)},
      {"helix", std::make_shared<Leader>(
                    std::make_shared<HelixTrajectory>(Vec3(0, 0, -100), 120.0, 30.0, 0.08, 1, 0.4), roll)},
      // Waypoints: a flight path angle that varies, so gamma' and gamma'' enter R_0 and R_b.
      {"waypoints", std::make_shared<Leader>(
                        std::make_shared<WaypointTrajectory>(
                            std::vector<double>{0.0, 10.0, 25.0, 40.0},
                            std::vector<Vec3>{Vec3(0, 0, -100), Vec3(400, 50, -130), Vec3(1000, -100, -110),
                                              Vec3(1600, 20, -160)}),
                        roll)},
  };
}

const FrameType kFrames[] = {FrameType::kCourse, FrameType::kWind, FrameType::kBody};
const char* FrameName(FrameType f) {
  return f == FrameType::kCourse ? "course" : (f == FrameType::kWind ? "wind" : "body");
}

const double kTimes[] = {0.5, 7.3, 18.0, 33.3};  // away from the waypoint knots

TEST(FrameTest, RotationIsOrthonormalWithUnitDeterminant) {
  for (const LeaderCase& c : Leaders()) {
    for (FrameType f : kFrames) {
      for (double t : kTimes) {
        SCOPED_TRACE(c.name + " " + FrameName(f) + " t = " + std::to_string(t));
        const Mat3 r = Frame(f, c.leader->Evaluate(t)).r;
        EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-14);
        EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
      }
    }
  }
}

// h = 1e-4 s; R, omega and p^d' are O(1)-O(50) with third derivatives below
// 1 (rates <= 0.3 rad/s), so truncation h^2/6 * 1 < 2e-9 and round-off
// eps * 50 / h ~ 1e-10. A wrong sign or term in Eq. (21) is >= 1e-3.
constexpr double kH = 1e-4;

TEST(FrameTest, AngularVelocityIsThatOfTheRotation) {
  for (const LeaderCase& c : Leaders()) {
    for (FrameType f : kFrames) {
      for (double t : kTimes) {
        SCOPED_TRACE(c.name + " " + FrameName(f) + " t = " + std::to_string(t));
        const Leader& l = *c.leader;
        const FrameKinematics fk = Frame(f, l.Evaluate(t));
        // GIVEN R_r(t) WHEN differentiated numerically
        const Mat3 r_dot = CentralDifference([&](double s) { return Frame(f, l.Evaluate(s)).r; }, t, kH);
        // THEN dR/dt = R [omega]x (omega in frame r, the convention of Eq. 22)
        EXPECT_LT((r_dot - fk.r * Skew(fk.omega_radps)).norm(), 1e-8)
            << "omega = " << fk.omega_radps.transpose();
        // AND omega' is the derivative of omega
        const Vec3 w_dot =
            CentralDifference([&](double s) { return Frame(f, l.Evaluate(s)).omega_radps; }, t, kH);
        EXPECT_LT((w_dot - fk.omega_dot_radps2).norm(), 1e-8);
      }
    }
  }
}

TEST(FrameTest, FramesRotateForTheseLeaders) {
  // Guard for the finite-difference checks: every frame really turns, and the
  // body frame really differs from the wind frame (roll != 0).
  for (const LeaderCase& c : Leaders()) {
    const LeaderState s = c.leader->Evaluate(7.3);
    for (FrameType f : kFrames) EXPECT_GT(Frame(f, s).omega_radps.norm(), 1e-3) << c.name << FrameName(f);
    EXPECT_GT((Frame(FrameType::kBody, s).r - Frame(FrameType::kWind, s).r).norm(), 0.1);
  }
}

TEST(FrameTest, BodyFrameWithZeroRollIsTheWindFrame) {
  const Leader leader(std::make_shared<HelixTrajectory>(Vec3(0, 0, -100), 120.0, 30.0, 0.08, 1, 0.4));
  const LeaderState s = leader.Evaluate(3.0);
  const FrameKinematics b = Frame(FrameType::kBody, s), w = Frame(FrameType::kWind, s);
  EXPECT_LT((b.r - w.r).norm(), 1e-15);
  EXPECT_LT((b.omega_radps - w.omega_radps).norm(), 1e-15);
  EXPECT_LT((b.omega_dot_radps2 - w.omega_dot_radps2).norm(), 1e-15);
}

TEST(WindToNedTest, FirstColumnIsTheVelocityDirectionOfEq1) {
  test::Random rng(11);
  for (int k = 0; k < 50; ++k) {
    const double chi = rng.Uniform(-kPi, kPi), gamma = rng.Uniform(-1.4, 1.4);
    const Mat3 r = WindToNed(chi, gamma);
    const Vec3 eq1(std::cos(gamma) * std::cos(chi), std::cos(gamma) * std::sin(chi), -std::sin(gamma));
    EXPECT_LT((r.col(0) - eq1).norm(), 1e-15);
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
  // AND for a leader, R_0's first column times the speed is its velocity.
  for (const LeaderCase& c : Leaders()) {
    const LeaderState s = c.leader->Evaluate(7.3);
    const Mat3 r0 = Frame(FrameType::kWind, s).r;
    EXPECT_LT((r0.col(0) * s.k.v_mps.norm() - s.k.v_mps).norm(), 1e-12) << c.name;
  }
}

TEST(DesiredStateTest, VelocityAndAccelerationMatchFiniteDifferences) {
  // GIVEN a clearance varying in every axis (offset, drift and sinusoids)
  Clearance cl;
  cl.axis[0] = Signal(-40.0, 0.0, {{3.0, 0.2, 0.1}});
  cl.axis[1] = Signal(30.0, 0.5, {{2.0, 0.35, 1.0}});
  cl.axis[2] = Signal(0.0, 0.0, {{10.0, 0.1, 2 * kPi / 5}});
  for (const LeaderCase& c : Leaders()) {
    for (FrameType f : kFrames) {
      for (double t : kTimes) {
        SCOPED_TRACE(c.name + " " + FrameName(f) + " t = " + std::to_string(t));
        const Leader& l = *c.leader;
        const auto pd = [&](double s) {
          const LeaderState ls = l.Evaluate(s);
          return DesiredState(ls.k, Frame(f, ls), cl, s);
        };
        const Desired d = pd(t);
        // WHEN p^d is differentiated numerically
        const Vec3 v_fd = CentralDifference([&](double s) { return pd(s).p_m; }, t, kH);
        const Vec3 a_fd = CentralDifference([&](double s) { return pd(s).v_mps; }, t, kH);
        // THEN Eqs. (18), (20) and (19), (21) give the derivatives. Round-off
        // on |p^d| ~ 2e3 m: eps * 2e3 / h ~ 4e-9.
        EXPECT_LT((d.v_mps - v_fd).norm(), 1e-6) << d.v_mps.transpose() << " vs " << v_fd.transpose();
        EXPECT_LT((d.a_mps2 - a_fd).norm(), 1e-6) << d.a_mps2.transpose() << " vs " << a_fd.transpose();
      }
    }
  }
}

TEST(DesiredStateTest, ZeroClearanceIsTheLeader) {
  const Clearance zero;
  const Leader leader(std::make_shared<PaperTrajectory>(80.0, 45.0, 20.0, 0.1, kPi / 36, -100.0));
  const LeaderState s = leader.Evaluate(12.0);
  const Desired d = DesiredState(s.k, Frame(FrameType::kWind, s), zero, 12.0);
  EXPECT_EQ(d.p_m, s.k.p_m);
  EXPECT_EQ(d.v_mps, s.k.v_mps);
  EXPECT_EQ(d.a_mps2, s.k.a_mps2);
}

TEST(DesiredStateTest, CourseFrameClearanceOfEq62) {
  // GIVEN the course frame (Eq. 16) and vehicle 2's clearance of Eq. (62)
  const Leader leader(std::make_shared<PaperTrajectory>(80.0, 45.0, 20.0, 0.1, kPi / 36, -100.0));
  Clearance cl;
  cl.axis[0] = Signal(-40.0);
  cl.axis[1] = Signal(-40.0);
  cl.axis[2] = Signal(0.0, 0.0, {{10.0, 0.1, 2 * kPi / 5}});
  const double t = 20.0;
  const LeaderState s = leader.Evaluate(t);
  const Desired d = DesiredState(s.k, Frame(FrameType::kCourse, s), cl, t);
  // THEN the horizontal offset is the clearance rotated by chi, and the
  // vertical offset is not rotated at all.
  const double c = std::cos(s.chi_rad), sn = std::sin(s.chi_rad);
  EXPECT_NEAR(d.p_m.x() - s.k.p_m.x(), -40 * c + 40 * sn, 1e-12);
  EXPECT_NEAR(d.p_m.y() - s.k.p_m.y(), -40 * sn - 40 * c, 1e-12);
  EXPECT_NEAR(d.p_m.z() - s.k.p_m.z(), 10 * std::sin(0.1 * t + 2 * kPi / 5), 1e-12);
}

}  // namespace
}  // namespace swarm::core
