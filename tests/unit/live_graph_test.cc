// engine/outputs/live_graph: the live graph's figures (connectivity, H's
// definiteness, leader reach) for small graphs (two vehicles included) and
// large ones (the sparse solver's), against closed forms and the dense
// solver; the sparse solver itself against the dense one, on a positive
// definite matrix and on one whose smallest eigenvalue lies far below the
// one nearest the first shift (the bisection by inertia).
#include "engine/outputs/live_graph.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace swarm::engine {
namespace {

using core::Edge;
using core::Graph;
using SparseMatrix = Eigen::SparseMatrix<double>;

constexpr double kPi = 3.14159265358979323846;

// A side x side grid, vehicle r * side + c; weights and lambda from `rng`
// when given, else 1 and 0.5.
Graph Grid(int side, std::mt19937* rng = nullptr) {
  std::uniform_real_distribution<double> w(0.5, 2.0), l(0.001, 1.0);
  std::vector<Edge> edges;
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const int i = r * side + c;
      if (c + 1 < side) edges.push_back({i, i + 1, rng ? w(*rng) : 1.0});
      if (r + 1 < side) edges.push_back({i, i + side, rng ? w(*rng) : 1.0});
    }
  }
  std::vector<double> lambda(side * side, 0.5);
  if (rng) {
    for (double& x : lambda) x = l(*rng);
  }
  return Graph(side * side, edges, lambda);
}

// What AnalyzeLiveGraph must find, worked out densely here: the smallest
// eigenvalue of H_live's symmetric part and lambda_2 of the edges heard both
// ways, every vehicle controlling.
struct Dense {
  double min_eig_h_sym, lambda2;
};
Dense DenseFigures(const Graph& g, const std::vector<std::vector<int>>& dropped) {
  const int n = g.size();
  const auto hears = [&](int i, int j) {
    return g.weight(i, j) > 0.0 && std::find(dropped[i].begin(), dropped[i].end(), j) == dropped[i].end();
  };
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n), l = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    h(i, i) = g.lambda(i);
    for (int j : g.neighbours(i)) {
      if (!hears(i, j)) continue;
      h(i, i) += g.weight(i, j);
      h(i, j) = -g.weight(i, j);
      if (hears(j, i)) l(i, i) += g.weight(i, j), l(i, j) = -g.weight(i, j);
    }
  }
  const Eigen::MatrixXd sym = 0.5 * (h + h.transpose());
  return {Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym).eigenvalues()(0),
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l).eigenvalues()(1)};
}

TEST(LiveGraphTest, DropsAndFailuresShowInConnectivityDefinitenessAndLeaderReach) {
  // Path 0-1-2, unit weights, lambda = (1, 0.001, 0.001).
  const Graph g(3, {{0, 1, 1.0}, {1, 2, 1.0}}, {1.0, 0.001, 0.001});
  const std::vector<char> all{1, 1, 1};
  const LiveGraph full = AnalyzeLiveGraph(g, all, {{}, {}, {}}, all);
  EXPECT_EQ(full.vehicles, 3);
  EXPECT_EQ(full.live_edges, 4);
  EXPECT_NEAR(full.algebraic_connectivity, 1.0, 1e-12);  // path of 3: lambda_2 = 1
  EXPECT_GT(full.min_eig_h_sym, 0.0);
  EXPECT_TRUE(full.cut_off.empty());
  // Vehicle 1 fails: 0 and 2 are split (lambda_2 exactly 0, found by the
  // search); 2 still hears the leader.
  const LiveGraph failed = AnalyzeLiveGraph(g, {1, 0, 1}, {{}, {}, {}}, {1, 0, 1});
  EXPECT_EQ(failed.vehicles, 2);
  EXPECT_EQ(failed.algebraic_connectivity, 0.0);
  // Only 0 hears the leader, and 1 drops 0's edge: 1 and 2 are cut off.
  const LiveGraph cut = AnalyzeLiveGraph(g, all, {{}, {0}, {}}, {1, 0, 0});
  EXPECT_EQ(cut.cut_off, (std::vector<int>{1, 2}));
  EXPECT_EQ(cut.algebraic_connectivity, 0.0);  // 0-1 heard one way only
  // Two vehicles that hear each other: L = [[1, -1], [-1, 1]], lambda_2 = 2
  // (all of a 2 x 2 matrix's eigenvalues: the dense solver's).
  const LiveGraph pair = AnalyzeLiveGraph(g, {1, 1, 0}, {{}, {}, {}}, {1, 1, 0});
  EXPECT_EQ(pair.vehicles, 2);
  EXPECT_NEAR(pair.algebraic_connectivity, 2.0, 1e-12);
  EXPECT_GT(pair.min_eig_h_sym, 0.0);
  // One vehicle alone: H_sym is its lambda + nothing.
  const LiveGraph alone = AnalyzeLiveGraph(g, {1, 0, 0}, {{}, {}, {}}, {1, 0, 0});
  EXPECT_EQ(alone.vehicles, 1);
  EXPECT_EQ(alone.min_eig_h_sym, 1.0);
  EXPECT_EQ(alone.algebraic_connectivity, 0.0);
}

TEST(LiveGraphTest, ALargeGridHasItsClosedFormConnectivity) {
  // 30 x 30 (900 vehicles: the sparse solver's), unit weights: lambda_2 of
  // the grid is the path's, 2 - 2 cos(pi / 30); H = L + 0.5 I, so its
  // smallest eigenvalue is 0.5.
  const int side = 30;
  const Graph g = Grid(side);
  const std::vector<char> all(side * side, 1);
  const LiveGraph live = AnalyzeLiveGraph(g, all, std::vector<std::vector<int>>(side * side), all);
  EXPECT_EQ(live.vehicles, side * side);
  EXPECT_EQ(live.live_edges, 4 * side * (side - 1));
  EXPECT_NEAR(live.algebraic_connectivity, 2.0 - 2.0 * std::cos(kPi / side), 1e-12);
  EXPECT_NEAR(live.min_eig_h_sym, 0.5, 1e-12);
  // A column of failed vehicles splits it: exactly 0, and 870 vehicles.
  std::vector<char> controls = all;
  for (int r = 0; r < side; ++r) controls[r * side + 10] = 0;
  const LiveGraph split = AnalyzeLiveGraph(g, controls, std::vector<std::vector<int>>(side * side), controls);
  EXPECT_EQ(split.vehicles, side * side - side);
  EXPECT_EQ(split.algebraic_connectivity, 0.0);
  EXPECT_NEAR(split.min_eig_h_sym, 0.5, 1e-12);
}

TEST(LiveGraphTest, ALargeGraphWithOneWayDropsEqualsTheDenseSolution) {
  // 20 x 20, random weights and lambda, a quarter of the directed edges
  // dropped one way: H_live is not symmetric, L of the edges heard both ways
  // loses them. Each figure as the dense solver finds it. With these drops
  // the edges heard both ways leave it split (lambda_2 0 by the search) and
  // H_sym has an eigenvalue below the first shift (the bisection's case).
  std::mt19937 rng(7);
  const int side = 20, n = side * side;
  const Graph g = Grid(side, &rng);
  std::bernoulli_distribution drop(0.25);
  std::vector<std::vector<int>> dropped(n);
  int drops = 0;
  for (int i = 0; i < n; ++i) {
    for (int j : g.neighbours(i)) {
      if (drop(rng)) dropped[i].push_back(j), ++drops;
    }
  }
  ASSERT_GT(drops, 300);
  const std::vector<char> all(n, 1);
  const LiveGraph live = AnalyzeLiveGraph(g, all, dropped, all);
  const Dense want = DenseFigures(g, dropped);
  EXPECT_LT(want.min_eig_h_sym, -0.01);
  EXPECT_NEAR(live.min_eig_h_sym, want.min_eig_h_sym, 1e-12);
  EXPECT_EQ(live.algebraic_connectivity, 0.0);
  EXPECT_NEAR(want.lambda2, 0.0, 1e-12);
  // The same with fewer drops, so that the graph heard both ways stays
  // connected (above, it may split: then both are 0 or near it).
  for (auto& d : dropped) d.resize(std::min<size_t>(d.size(), 1));
  for (int i = 0; i < n; i += 2) dropped[i].clear();
  const LiveGraph fewer = AnalyzeLiveGraph(g, all, dropped, all);
  const Dense want_fewer = DenseFigures(g, dropped);
  ASSERT_GT(want_fewer.lambda2, 1e-6);
  EXPECT_NEAR(fewer.algebraic_connectivity, want_fewer.lambda2, 1e-12);
  EXPECT_NEAR(fewer.min_eig_h_sym, want_fewer.min_eig_h_sym, 1e-12);
}

TEST(LiveGraphTest, SparseSolverAgreesWithDenseAndFindsAnEigenvalueFarBelowItsFirstShift) {
  // A Laplacian plus a diagonal (positive definite): sparse = dense.
  std::mt19937 rng(3);
  const Graph g = Grid(15, &rng);
  const int n = g.size();
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, g.HDiagonal(i));
    for (int j : g.neighbours(i)) t.emplace_back(i, j, -g.weight(i, j));
  }
  SparseMatrix h(n, n);
  h.setFromTriplets(t.begin(), t.end());
  bool by_sparse = false;
  const std::vector<double> sparse = SmallestEigenvalues(h, 3, EigenMethod::kSparse, &by_sparse);
  EXPECT_TRUE(by_sparse);
  const std::vector<double> dense = SmallestEigenvalues(h, 3, EigenMethod::kDense, &by_sparse);
  EXPECT_FALSE(by_sparse);
  // kAuto: dense at the threshold, sparse above it.
  SmallestEigenvalues(SparseMatrix(h.topLeftCorner(kDenseEigenUpTo, kDenseEigenUpTo)), 1, EigenMethod::kAuto,
                      &by_sparse);
  EXPECT_FALSE(by_sparse);
  SmallestEigenvalues(SparseMatrix(h.topLeftCorner(kDenseEigenUpTo + 1, kDenseEigenUpTo + 1)), 1,
                      EigenMethod::kAuto, &by_sparse);
  EXPECT_TRUE(by_sparse);
  ASSERT_EQ(sparse.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sparse[k], dense[k], 1e-12) << k;
  EXPECT_LT(dense[0], dense[1]);
  // Eigenvalues -5, 0.001, 1.01, ...: 0.001 lies nearest the first shift
  // (-0.005), -5 is the smallest. The inertia sees the eigenvalue below it,
  // and bisection moves the shift below -5.
  const int m = 200;
  std::vector<Eigen::Triplet<double>> d;
  for (int i = 0; i < m; ++i) d.emplace_back(i, i, i == 0 ? -5.0 : i == 1 ? 0.001 : 1.0 + 0.01 * i);
  for (int i = 2; i + 1 < m; ++i) d.emplace_back(i, i + 1, 1e-3), d.emplace_back(i + 1, i, 1e-3);
  SparseMatrix a(m, m);
  a.setFromTriplets(d.begin(), d.end());
  const std::vector<double> smallest = SmallestEigenvalues(a, 2, EigenMethod::kSparse, &by_sparse);
  EXPECT_TRUE(by_sparse);
  EXPECT_NEAR(smallest[0], -5.0, 1e-12);
  EXPECT_NEAR(smallest[1], 0.001, 1e-12);
  // Every eigenvalue: the dense solver's, whatever the method.
  EXPECT_EQ(SmallestEigenvalues(a, m, EigenMethod::kSparse, &by_sparse).size(), static_cast<size_t>(m));
  EXPECT_FALSE(by_sparse);
  EXPECT_THROW(SmallestEigenvalues(a, 0), std::invalid_argument);
  EXPECT_THROW(SmallestEigenvalues(a, m + 1), std::invalid_argument);
  EXPECT_THROW(SmallestEigenvalues(SparseMatrix(3, 4), 1), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::engine
