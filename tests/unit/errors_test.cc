// Tracking and coupled errors (Section 2.4) and sliding surfaces (Eqs. 31, 47
// and erratum 10): the per-agent coupled error stacked over the fleet is
// (H kron I3) E (Eq. 46), for e and both derivatives.
#include "core/errors.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/graph.h"
#include "test_util.h"

namespace swarm::core {
namespace {

Eigen::MatrixXd Kron(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd k(a.rows() * b.rows(), a.cols() * b.cols());
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < a.cols(); ++j) k.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  }
  return k;
}

Vec3 RandomVec(test::Random* rng, double scale) {
  return Vec3(rng->Uniform(-scale, scale), rng->Uniform(-scale, scale), rng->Uniform(-scale, scale));
}

// The coupled error of agent i from its own data and its neighbours' only.
ErrorTriple CoupledOf(const Graph& g, int i, const std::vector<ErrorTriple>& e) {
  std::vector<NeighbourError> nb;
  for (int j : g.neighbours(i)) nb.push_back({g.weight(i, j), e[j]});
  return CoupledError(g.lambda(i), e[i], nb);
}

TEST(CoupledErrorTest, StackedEqualsHKronI3TimesE) {
  // GIVEN the paper graph and a weighted variant (unequal a_ij and lambda_i,
  // so that a sign or index slip cannot cancel out)
  const std::vector<Edge> paper{{0, 1, 1.0}, {0, 2, 1.0}, {1, 2, 1.0}, {1, 3, 1.0}, {2, 4, 1.0}};
  const std::vector<Edge> weighted{{0, 1, 0.5}, {0, 2, 2.0}, {1, 2, 1.5}, {1, 3, 0.25}, {2, 4, 3.0}};
  const std::vector<Graph> graphs{Graph(5, paper, std::vector<double>(5, 1.0)),
                                  Graph(5, weighted, {0.1, 2.0, 1.0, 0.5, 0.7})};
  test::Random rng(20240611);
  for (const Graph& g : graphs) {
    const Eigen::MatrixXd hk = Kron(g.H(), Eigen::Matrix3d::Identity());
    for (int trial = 0; trial < 20; ++trial) {
      // AND random errors e, e', e'' for every agent
      std::vector<ErrorTriple> e(5);
      Eigen::VectorXd big_e(15), big_e_dot(15), big_e_ddot(15);
      for (int i = 0; i < 5; ++i) {
        e[i] = {RandomVec(&rng, 50.0), RandomVec(&rng, 5.0), RandomVec(&rng, 1.0)};
        big_e.segment<3>(3 * i) = e[i].e;
        big_e_dot.segment<3>(3 * i) = e[i].e_dot;
        big_e_ddot.segment<3>(3 * i) = e[i].e_ddot;
      }
      // WHEN each agent computes its coupled error (Eq. 28)
      Eigen::VectorXd ec(15), ec_dot(15), ec_ddot(15);
      for (int i = 0; i < 5; ++i) {
        const ErrorTriple c = CoupledOf(g, i, e);
        ec.segment<3>(3 * i) = c.e;
        ec_dot.segment<3>(3 * i) = c.e_dot;
        ec_ddot.segment<3>(3 * i) = c.e_ddot;
      }
      // THEN the stack is Eq. (46) (sums of <= 4 products of size <= 150:
      // round-off below 1e-12)
      EXPECT_LT((ec - hk * big_e).norm(), 1e-12);
      EXPECT_LT((ec_dot - hk * big_e_dot).norm(), 1e-12);
      EXPECT_LT((ec_ddot - hk * big_e_ddot).norm(), 1e-12);
    }
  }
}

TEST(CoupledErrorTest, EqualErrorsAreNotSynchronisationErrors) {
  // GIVEN every agent with the same error THEN only lambda_i e_i remains
  // (Delta e_ij = 0, Eq. 27).
  const Graph g(3, {{0, 1, 2.0}, {1, 2, 0.5}}, {0.3, 1.0, 2.0});
  const ErrorTriple same{Vec3(1, -2, 3), Vec3(0.1, 0.2, 0.3), Vec3(-1, 0, 1)};
  const std::vector<ErrorTriple> e(3, same);
  for (int i = 0; i < 3; ++i) {
    const ErrorTriple c = CoupledOf(g, i, e);
    EXPECT_LT((c.e - g.lambda(i) * same.e).norm(), 1e-15);
    EXPECT_LT((c.e_dot - g.lambda(i) * same.e_dot).norm(), 1e-15);
    EXPECT_LT((c.e_ddot - g.lambda(i) * same.e_ddot).norm(), 1e-15);
  }
}

TEST(TrackingErrorTest, IsMeasuredMinusDesired) {
  Desired d;
  d.p_m = Vec3(100, 20, -100);
  d.v_mps = Vec3(45, 1, -4);
  d.a_mps2 = Vec3(0, -0.2, 0.01);
  const ErrorTriple e = TrackingError(Vec3(101, 19, -99), Vec3(44, 1.5, -4), Vec3(0.1, 0, 0), d);  // Eq. (26)
  EXPECT_LT((e.e - Vec3(1, -1, 1)).norm(), 1e-12);
  EXPECT_LT((e.e_dot - Vec3(-1, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((e.e_ddot - Vec3(0.1, 0.2, -0.01)).norm(), 1e-12);
}

TEST(SurfaceTest, SecondOrderSurfaceIsEq31) {
  const ErrorTriple c{Vec3(1, 2, 3), Vec3(-1, 0.5, 0), Vec3(0.25, -0.5, 2)};
  const Vec3 s = SecondOrderSurface(c, 0.0625, 0.5);
  EXPECT_LT((s - (c.e_ddot + 0.5 * c.e_dot + 0.0625 * c.e)).norm(), 1e-15);
}

TEST(SurfaceTest, FirstOrderSurfaceIsTheBaselines) {
  const ErrorTriple c{Vec3(1, 2, 3), Vec3(-1, 0.5, 0), Vec3(7, 7, 7)};
  const Vec3 s = FirstOrderSurface(c, 0.25);
  EXPECT_LT((s - (c.e_dot + 0.25 * c.e)).norm(), 1e-15);  // e'' does not enter
}

TEST(SurfaceTest, VanishesOnTheCriticallyDampedResponse) {
  // GIVEN e(t) = (1 + wn t) exp(-wn t), the critically damped solution of
  // e'' + 2 wn e' + wn^2 e = 0 (Eq. 32 with kd = 2 wn, kp = wn^2; erratum 1)
  const double wn = 0.25;
  for (double t : {0.0, 1.0, 4.0, 20.0}) {
    const double x = std::exp(-wn * t);
    const double e = (1 + wn * t) * x;
    const double e_dot = -wn * wn * t * x;
    const double e_ddot = wn * wn * (wn * t - 1) * x;
    const ErrorTriple c{Vec3::Constant(e), Vec3::Constant(e_dot), Vec3::Constant(e_ddot)};
    // THEN the sliding variable of Eq. (31) is zero along it
    EXPECT_LT(SecondOrderSurface(c, wn * wn, 2 * wn).norm(), 1e-15);
    // AND not for the printed pair kp = 0.5, kd = 0.0625 (it is another surface)
    if (t > 0.0) {
      EXPECT_GT(SecondOrderSurface(c, 0.5, 0.0625).norm(), 1e-3);
    }
  }
}

TEST(SurfaceTest, StackedSurfaceIsHKronI3OfTheLocalCombination) {
  // Eq. (47): S = (H kron I3)(E'' + kd E' + kp E), by linearity of Eq. (28).
  const Graph g(5, {{0, 1, 1.0}, {0, 2, 1.0}, {1, 2, 1.0}, {1, 3, 1.0}, {2, 4, 1.0}},
                std::vector<double>(5, 1.0));
  const Eigen::MatrixXd hk = Kron(g.H(), Eigen::Matrix3d::Identity());
  test::Random rng(5);
  std::vector<ErrorTriple> e(5);
  Eigen::VectorXd local(15), s(15);
  for (int i = 0; i < 5; ++i) {
    e[i] = {RandomVec(&rng, 10.0), RandomVec(&rng, 2.0), RandomVec(&rng, 0.5)};
    local.segment<3>(3 * i) = e[i].e_ddot + 0.5 * e[i].e_dot + 0.0625 * e[i].e;
  }
  for (int i = 0; i < 5; ++i) s.segment<3>(3 * i) = SecondOrderSurface(CoupledOf(g, i, e), 0.0625, 0.5);
  EXPECT_LT((s - hk * local).norm(), 1e-12);
}

TEST(SignTest, SignOfZeroIsZero) {
  EXPECT_EQ(Sign(0.0), 0.0);  // erratum 5
  EXPECT_EQ(Sign(-0.0), 0.0);
  EXPECT_EQ(Sign(1e-300), 1.0);
  EXPECT_EQ(Sign(-1e-300), -1.0);
  EXPECT_EQ(Sign(42.0), 1.0);
}

}  // namespace
}  // namespace swarm::core
