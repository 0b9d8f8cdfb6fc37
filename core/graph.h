// Communication graph (Section 2.3): weighted undirected adjacency a_ij,
// Laplacian L (Eq. 23), own weights Lambda (Eq. 25) and H = Lambda + L (Eq. 24).
// Vehicles are indexed 0..n-1 here; the user-facing ids (1..n) map to them.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarm::core {

struct Edge {
  int a = 0;
  int b = 0;
  double weight = 1.0;
};

class Graph {
 public:
  // Throws std::invalid_argument when the graph is invalid: an index out of
  // range, a self loop, a duplicate edge, a non-positive weight, a
  // disconnected graph, lambda_i <= 0, or H not positive definite.
  Graph(int n, const std::vector<Edge>& edges, const std::vector<double>& lambda);

  // From a full adjacency matrix; throws if it is not symmetric or has a
  // negative entry or a non-zero diagonal.
  static Graph FromAdjacency(const Eigen::MatrixXd& adjacency, const std::vector<double>& lambda);

  int size() const { return n_; }
  double weight(int i, int j) const { return a_(i, j); }
  double lambda(int i) const { return lambda_[i]; }
  const std::vector<int>& neighbours(int i) const { return neighbours_[i]; }
  const Eigen::MatrixXd& adjacency() const { return a_; }
  Eigen::MatrixXd Laplacian() const;  // Eq. (23)
  Eigen::MatrixXd H() const;          // Eq. (24)
  // H_ii = lambda_i + sum_j a_ij, without forming H (O(degree)).
  double HDiagonal(int i) const;

 private:
  void Validate() const;

  int n_;
  Eigen::MatrixXd a_;
  std::vector<double> lambda_;
  std::vector<std::vector<int>> neighbours_;
};

}  // namespace swarm::core
