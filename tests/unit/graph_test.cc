// Communication graph (Section 2.3): the paper's Laplacian (Eq. 60), H = Lambda + L
// (Eq. 24) symmetric positive definite, and rejection of invalid graphs with
// messages that name the problem.
#include "core/graph.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::core {
namespace {

// Figure 3: edges 1-2, 1-3, 2-3, 2-4, 3-5 (0-based here), unit weights.
const std::vector<Edge> kPaperEdges{{0, 1, 1.0}, {0, 2, 1.0}, {1, 2, 1.0}, {1, 3, 1.0}, {2, 4, 1.0}};
const std::vector<double> kOnes(5, 1.0);

Eigen::MatrixXd Eq60() {
  Eigen::MatrixXd l(5, 5);
  l << 2, -1, -1, 0, 0,
      -1, 3, -1, -1, 0,
      -1, -1, 3, 0, -1,
      0, -1, 0, 1, 0,
      0, 0, -1, 0, 1;
  return l;
}

TEST(GraphTest, PaperGraphReproducesEq60) {
  // GIVEN the graph of Figure 3 with Lambda = I
  const Graph g(5, kPaperEdges, kOnes);
  // THEN L is Eq. (60) exactly (small integers: no rounding)
  EXPECT_EQ(g.Laplacian(), Eq60());
  EXPECT_EQ(g.H(), Eq60() + Eigen::MatrixXd::Identity(5, 5));
  // AND the neighbour sets are those of the figure
  EXPECT_EQ(g.neighbours(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(g.neighbours(1), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(g.neighbours(2), (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(g.neighbours(3), (std::vector<int>{1}));
  EXPECT_EQ(g.neighbours(4), (std::vector<int>{2}));
  EXPECT_EQ(g.weight(1, 3), 1.0);
  EXPECT_EQ(g.weight(3, 1), 1.0);
  EXPECT_EQ(g.weight(0, 4), 0.0);
}

TEST(GraphTest, HIsSymmetricPositiveDefinite) {
  // Also with unequal weights and own weights, where L is less special.
  const std::vector<Edge> weighted{{0, 1, 0.5}, {0, 2, 2.0}, {1, 2, 1.5}, {1, 3, 0.25}, {2, 4, 3.0}};
  for (const Graph& g : {Graph(5, kPaperEdges, kOnes), Graph(5, weighted, {0.1, 2.0, 1.0, 0.5, 0.01})}) {
    const Eigen::MatrixXd h = g.H();
    EXPECT_EQ(h, h.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(h);
    ASSERT_EQ(eig.info(), Eigen::Success);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // L itself is only semidefinite: rows sum to zero, so 1 is in its kernel.
    EXPECT_LT((g.Laplacian() * Eigen::VectorXd::Ones(5)).norm(), 1e-15);
  }
}

TEST(GraphTest, FromAdjacencyMatchesTheEdgeList) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 5);
  for (const Edge& e : kPaperEdges) a(e.a, e.b) = a(e.b, e.a) = e.weight;
  const Graph g = Graph::FromAdjacency(a, kOnes);
  EXPECT_EQ(g.Laplacian(), Eq60());
  EXPECT_EQ(g.adjacency(), a);
}

// Expects fn to throw std::invalid_argument whose message contains `needle`.
void ExpectInvalid(const std::function<void()>& fn, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not mention '" << needle << "'";
  }
}

TEST(GraphTest, RejectsAsymmetricAdjacency) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 1) = 1.0;  // 1 -> 2 but not 2 -> 1: a directed graph
  a(1, 2) = a(2, 1) = 1.0;
  a(1, 0) = 0.0;
  ExpectInvalid([&] { Graph::FromAdjacency(a, {1, 1, 1}); }, "not symmetric");
}

TEST(GraphTest, RejectsNegativeWeight) {
  ExpectInvalid([] { Graph(3, {{0, 1, -1.0}, {1, 2, 1.0}}, {1, 1, 1}); }, "weight -1");
  ExpectInvalid([] { Graph(3, {{0, 1, 0.0}, {1, 2, 1.0}}, {1, 1, 1}); }, "weight 0");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 1) = a(1, 0) = -2.0;
  a(1, 2) = a(2, 1) = 1.0;
  ExpectInvalid([&] { Graph::FromAdjacency(a, {1, 1, 1}); }, "negative weight");
}

TEST(GraphTest, RejectsSelfLoop) {
  ExpectInvalid([] { Graph(3, {{0, 1, 1.0}, {1, 1, 1.0}, {1, 2, 1.0}}, {1, 1, 1}); }, "self loop");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
  a(0, 1) = a(1, 0) = 1.0;
  a(1, 1) = 1.0;
  ExpectInvalid([&] { Graph::FromAdjacency(a, {1, 1}); }, "diagonal");
}

TEST(GraphTest, RejectsDuplicateEdge) {
  ExpectInvalid([] { Graph(3, {{0, 1, 1.0}, {1, 2, 1.0}, {0, 1, 1.0}}, {1, 1, 1}); }, "twice");
  // The same undirected edge written the other way round is a duplicate too.
  ExpectInvalid([] { Graph(3, {{0, 1, 1.0}, {1, 2, 1.0}, {1, 0, 2.0}}, {1, 1, 1}); }, "twice");
}

TEST(GraphTest, RejectsDisconnectedGraph) {
  // Vehicles 4 and 5 form their own component.
  ExpectInvalid([] { Graph(5, {{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}}, kOnes); }, "disconnected");
  ExpectInvalid([] { Graph(2, {}, {1, 1}); }, "disconnected");
}

TEST(GraphTest, RejectsNonPositiveLambda) {
  ExpectInvalid([] { Graph(5, kPaperEdges, {1, 1, 0.0, 1, 1}); }, "lambda of vehicle 3");
  ExpectInvalid([] { Graph(5, kPaperEdges, {1, -0.5, 1, 1, 1}); }, "lambda of vehicle 2");
  ExpectInvalid([] { Graph(5, kPaperEdges, {1, 1, 1}); }, "lambda");
}

TEST(GraphTest, RejectsVehicleOutOfRange) {
  ExpectInvalid([] { Graph(3, {{0, 1, 1.0}, {1, 3, 1.0}}, {1, 1, 1}); }, "outside 1..3");
  ExpectInvalid([] { Graph(0, {}, {}); }, "at least one vehicle");
}

}  // namespace
}  // namespace swarm::core
