#include "core/graph.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {

Graph::Graph(int n, const std::vector<Edge>& edges, const std::vector<double>& lambda)
    : n_(n), a_(Eigen::MatrixXd::Zero(n, n)), lambda_(lambda), neighbours_(n) {
  if (n < 1) throw std::invalid_argument("graph: need at least one vehicle, got " + std::to_string(n));
  for (const Edge& e : edges) {
    const std::string name = "edge (" + std::to_string(e.a + 1) + ", " + std::to_string(e.b + 1) + ")";
    if (e.a < 0 || e.a >= n || e.b < 0 || e.b >= n) {
      throw std::invalid_argument("graph: " + name + " names a vehicle outside 1.." + std::to_string(n));
    }
    if (e.a == e.b) throw std::invalid_argument("graph: " + name + " is a self loop");
    if (!(e.weight > 0.0) || !std::isfinite(e.weight)) {
      throw std::invalid_argument("graph: " + name + " has weight " + std::to_string(e.weight) +
                                  ", expected a finite weight > 0");
    }
    if (a_(e.a, e.b) != 0.0) throw std::invalid_argument("graph: " + name + " is listed twice");
    a_(e.a, e.b) = e.weight;
    a_(e.b, e.a) = e.weight;
  }
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (a_(i, j) > 0.0) neighbours_[i].push_back(j);
    }
  }
  Validate();
}

Graph Graph::FromAdjacency(const Eigen::MatrixXd& adjacency, const std::vector<double>& lambda) {
  const int n = static_cast<int>(adjacency.rows());
  if (adjacency.cols() != n) throw std::invalid_argument("graph: adjacency matrix is not square");
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i) {
    if (adjacency(i, i) != 0.0) {
      throw std::invalid_argument("graph: adjacency has a non-zero diagonal at " + std::to_string(i + 1));
    }
    for (int j = 0; j < n; ++j) {
      if (adjacency(i, j) != adjacency(j, i)) {
        throw std::invalid_argument("graph: adjacency is not symmetric at (" + std::to_string(i + 1) +
                                    ", " + std::to_string(j + 1) + "): the graph must be undirected");
      }
      if (adjacency(i, j) < 0.0) {
        throw std::invalid_argument("graph: negative weight at (" + std::to_string(i + 1) + ", " +
                                    std::to_string(j + 1) + ")");
      }
      if (j > i && adjacency(i, j) > 0.0) edges.push_back({i, j, adjacency(i, j)});
    }
  }
  return Graph(n, edges, lambda);
}

void Graph::Validate() const {
  if (static_cast<int>(lambda_.size()) != n_) {
    throw std::invalid_argument("graph: " + std::to_string(lambda_.size()) + " own weights (lambda) for " +
                                std::to_string(n_) + " vehicles");
  }
  for (int i = 0; i < n_; ++i) {
    if (!(lambda_[i] > 0.0) || !std::isfinite(lambda_[i])) {
      throw std::invalid_argument("graph: lambda of vehicle " + std::to_string(i + 1) + " is " +
                                  std::to_string(lambda_[i]) + ", expected > 0");
    }
  }
  // Connected (Section 3 assumes it): breadth-first search from vehicle 1.
  std::vector<char> seen(n_, 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  for (size_t q = 0; q < queue.size(); ++q) {
    for (int j : neighbours_[queue[q]]) {
      if (!seen[j]) {
        seen[j] = 1;
        queue.push_back(j);
      }
    }
  }
  for (int i = 0; i < n_; ++i) {
    if (!seen[i]) {
      throw std::invalid_argument("graph: disconnected, vehicle " + std::to_string(i + 1) +
                                  " cannot be reached from vehicle 1");
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(H());
  if (llt.info() != Eigen::Success) throw std::invalid_argument("graph: H = Lambda + L is not positive definite");
}

Eigen::MatrixXd Graph::Laplacian() const {
  Eigen::MatrixXd l = -a_;
  for (int i = 0; i < n_; ++i) l(i, i) = a_.row(i).sum();
  return l;
}

double Graph::HDiagonal(int i) const {
  double h = lambda_[i];
  for (int j : neighbours_[i]) h += a_(i, j);
  return h;
}

Eigen::MatrixXd Graph::H() const {
  Eigen::MatrixXd h = Laplacian();
  for (int i = 0; i < n_; ++i) h(i, i) += lambda_[i];
  return h;
}

}  // namespace swarm::core
