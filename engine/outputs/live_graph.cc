#include "engine/outputs/live_graph.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>
#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>

namespace swarm::engine {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

std::vector<double> DenseSmallest(const SparseMatrix& a, int k) {
  const Eigen::MatrixXd d(a);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d, Eigen::EigenvaluesOnly).eigenvalues();
  return std::vector<double>(ev.data(), ev.data() + k);
}

// Spectra's shift-and-invert operator, y = (a - sigma I)^-1 x, by the LDL^T
// factorisation that proved the inertia (SparseSymShiftSolve would factorise
// again, by LU). Spectra calls set_shift with the sigma it was built with.
class LdltShiftSolve {
 public:
  using Scalar = double;
  explicit LdltShiftSolve(const Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>& ldlt, Eigen::Index n)
      : ldlt_(ldlt), n_(n) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double) {}
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<Eigen::VectorXd>(y_out, n_).noalias() = ldlt_.solve(Eigen::Map<const Eigen::VectorXd>(x_in, n_));
  }

 private:
  const Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>& ldlt_;
  Eigen::Index n_;
};

using Ldlt = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>;

// Factorises a - sigma I into `ldlt` and returns how many eigenvalues of a
// lie below sigma: by Sylvester's law of inertia, the negative d_i of
// P (a - sigma I) P^T = L D L^T (the ordering P is a congruence). -1 when the
// factorisation fails (a zero pivot, or not finite).
int Below(const SparseMatrix& a, double sigma, Ldlt* ldlt) {
  SparseMatrix identity(a.rows(), a.cols());
  identity.setIdentity();
  ldlt->compute(SparseMatrix(a - sigma * identity));
  if (ldlt->info() != Eigen::Success || !ldlt->vectorD().allFinite()) return -1;
  return static_cast<int>((ldlt->vectorD().array() < 0.0).count());
}

// None when it cannot answer for sure: the dense solver then does.
std::optional<std::vector<double>> SparseSmallest(const SparseMatrix& a, int k) {
  const int m = static_cast<int>(a.rows());
  // The lower triangle's diagonal and off-diagonal row sums (Gershgorin).
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(m), off = Eigen::VectorXd::Zero(m);
  for (int c = 0; c < m; ++c) {
    for (SparseMatrix::InnerIterator it(a, c); it; ++it) {
      if (it.row() == c) diag[c] = it.value();
      if (it.row() > c) off[it.row()] += std::abs(it.value()), off[c] += std::abs(it.value());
    }
  }
  const double scale = diag.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale) || !off.allFinite()) return std::nullopt;
  // The shift: below every eigenvalue, near the smallest but not too near
  // (1/(lambda - sigma) of the others must not drown in its rounding). A
  // Laplacian's 0 or a positive definite H lies above sigma = -1e-3
  // max|a_ii| (one factorisation). Otherwise bisection by the inertia, from
  // Gershgorin's bound (below which none lies), brackets the smallest within
  // 1e-3 max|a_ii|, and sigma goes that much below the bracket.
  const double step = 1e-3 * scale;
  Ldlt ldlt;
  double sigma = -step;
  const int below = Below(a, sigma, &ldlt);
  if (below < 0) return std::nullopt;
  if (below > 0) {
    double lo = (diag - off).minCoeff() - step, hi = sigma;
    for (int i = 0; i < 60 && hi - lo > step; ++i) {
      const double mid = 0.5 * (lo + hi);
      const int n = Below(a, mid, &ldlt);
      if (n < 0) return std::nullopt;
      (n == 0 ? lo : hi) = mid;
    }
    sigma = lo - step;
    if (Below(a, sigma, &ldlt) != 0) return std::nullopt;
  }
  try {
    // Every eigenvalue lies above sigma: those nearest it are the smallest
    // (the largest of (a - sigma I)^-1, which Lanczos finds first).
    LdltShiftSolve op(ldlt, m);
    Spectra::SymEigsShiftSolver<LdltShiftSolve> eig(op, k, std::min(m, std::max(2 * k + 1, 20)), sigma);
    eig.init();  // Spectra's own fixed-seed start: the same numbers in every run
    eig.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (eig.info() != Spectra::CompInfo::Successful) return std::nullopt;
    const Eigen::VectorXd ev = eig.eigenvalues();
    if (ev.size() != k || !ev.allFinite()) return std::nullopt;
    return std::vector<double>(ev.data(), ev.data() + k);
  } catch (const std::exception&) {
    return std::nullopt;  // Spectra throws for what it cannot do (a bad ncv, say)
  }
}

}  // namespace

std::vector<double> SmallestEigenvalues(const SparseMatrix& a, int k, EigenMethod method, bool* by_sparse) {
  if (a.rows() != a.cols() || k < 1 || k > a.rows()) {
    throw std::invalid_argument("SmallestEigenvalues: " + std::to_string(k) + " of a " + std::to_string(a.rows()) +
                                "x" + std::to_string(a.cols()) + " matrix");
  }
  // Spectra wants fewer eigenvalues than rows (a 2 x 2 Laplacian's two: dense).
  const bool sparse = k < a.rows() && (method == EigenMethod::kSparse ||
                                       (method == EigenMethod::kAuto && a.rows() > kDenseEigenUpTo));
  std::optional<std::vector<double>> ev;
  if (sparse) ev = SparseSmallest(a, k);
  if (by_sparse != nullptr) *by_sparse = ev.has_value();
  return ev ? *ev : DenseSmallest(a, k);
}

LiveGraph AnalyzeLiveGraph(const core::Graph& g, const std::vector<char>& controls,
                           const std::vector<std::vector<int>>& dropped, const std::vector<char>& leader_fresh) {
  const int n = g.size();
  std::vector<int> idx;  // live vehicles, in order
  std::vector<int> pos(n, -1);
  for (int i = 0; i < n; ++i) {
    if (controls[i]) {
      pos[i] = static_cast<int>(idx.size());
      idx.push_back(i);
    }
  }
  LiveGraph out;
  out.vehicles = static_cast<int>(idx.size());
  const int m = out.vehicles;
  if (m == 0) return out;
  // hears(i, j): i uses j's error.
  const auto hears = [&](int i, int j) {
    return controls[i] && controls[j] && g.weight(i, j) > 0.0 &&
           std::find(dropped[i].begin(), dropped[i].end(), j) == dropped[i].end();
  };
  // H_live = Lambda + L_live and L of the edges heard both ways, by rows.
  std::vector<double> h_diag(m), l2_diag(m, 0.0);
  std::vector<Eigen::Triplet<double>> h_off, l2_off;
  std::vector<std::vector<int>> both(m);  // the live vehicles each one hears both ways
  for (int a = 0; a < m; ++a) {
    const int i = idx[a];
    h_diag[a] = g.lambda(i);
    for (int j : g.neighbours(i)) {
      const int b = pos[j];
      if (b < 0 || !hears(i, j)) continue;
      ++out.live_edges;
      h_diag[a] += g.weight(i, j);
      h_off.emplace_back(a, b, -g.weight(i, j));
      if (hears(j, i)) {
        l2_diag[a] += g.weight(i, j);
        l2_off.emplace_back(a, b, -g.weight(i, j));
        both[a].push_back(b);
      }
    }
  }
  const auto matrix = [m](const std::vector<double>& diag, std::vector<Eigen::Triplet<double>> entries) {
    for (int a = 0; a < m; ++a) entries.emplace_back(a, a, diag[a]);
    SparseMatrix s(m, m);
    s.setFromTriplets(entries.begin(), entries.end());  // no entry twice: nothing is summed
    return s;
  };
  const SparseMatrix h = matrix(h_diag, std::move(h_off));
  const SparseMatrix sym = 0.5 * (h + SparseMatrix(h.transpose()));
  out.min_eig_h_sym = m >= 2 ? SmallestEigenvalues(sym, 1)[0] : sym.coeff(0, 0);
  if (m >= 2) {
    // Connected by the edges heard both ways? Else lambda_2 is 0.
    std::vector<char> reached(m, 0);
    std::vector<int> todo{0};
    reached[0] = 1;
    int count = 1;
    while (!todo.empty()) {
      const int a = todo.back();
      todo.pop_back();
      for (int b : both[a]) {
        if (!reached[b]) reached[b] = 1, ++count, todo.push_back(b);
      }
    }
    out.algebraic_connectivity = count < m ? 0.0 : SmallestEigenvalues(matrix(l2_diag, std::move(l2_off)), 2)[1];
  }
  // Who is informed: hears the leader freshly, or hears someone informed.
  std::vector<char> informed(n, 0);
  for (int i : idx) informed[i] = leader_fresh[i];
  for (bool changed = true; changed;) {
    changed = false;
    for (int i : idx) {
      if (informed[i]) continue;
      for (int j : g.neighbours(i)) {
        if (informed[j] && hears(i, j)) {
          informed[i] = 1;
          changed = true;
          break;
        }
      }
    }
  }
  for (int i : idx) {
    if (!informed[i]) out.cut_off.push_back(i);
  }
  return out;
}

}  // namespace swarm::engine
