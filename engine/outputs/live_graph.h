// The graph the controllers couple over at one step (docs/network.md), as
// the summary and the monitor judge it: the vehicles that control and the
// edges they hear, its connectivity, H's definiteness and who is cut off
// from the leader. An analysis of a run's records, not part of its
// simulation: it lives here rather than in core/, and its sparse
// eigensolver (Spectra) with it.
#pragma once

#include <vector>

#include <Eigen/SparseCore>

#include "core/graph.h"

namespace swarm::engine {

// Agent i's coupled error (Eq. 46) keeps lambda_i and a_ij of the edges it
// hears and leaves the dropped ones out, so its row of H_live = Lambda +
// L_live loses a_ij on the diagonal and -a_ij off it. H_live is no longer
// symmetric when only one direction of an edge is dropped; its symmetric
// part must stay positive definite for the Lyapunov argument of Section 3
// (H > 0).
struct LiveGraph {
  int vehicles = 0;                    // that control
  int live_edges = 0;                  // directed: j -> i heard by i
  double algebraic_connectivity = 0;   // lambda_2 of L of the edges heard both ways (exactly 0: split)
  double min_eig_h_sym = 0;            // smallest eigenvalue of (H_live + H_live^T) / 2
  std::vector<int> cut_off;            // indices that neither hear the leader nor anyone who does (transitively)
};

// `controls[i]`: vehicle i controls; `dropped[i]`: the indices whose edge
// to i is dropped; `leader_fresh[i]`: its leader state is within the age
// limit. Whether the edges heard both ways connect the live vehicles is
// found by a search (a split graph's lambda_2 is 0, not the solver's
// rounding of it); the eigenvalues are SmallestEigenvalues'.
LiveGraph AnalyzeLiveGraph(const core::Graph& g, const std::vector<char>& controls,
                           const std::vector<std::vector<int>>& dropped, const std::vector<char>& leader_fresh);

// How SmallestEigenvalues solves. kAuto: dense up to kDenseEigenUpTo rows
// (where the two cost about the same, some 50 us), sparse above. A dense
// solve is O(m^3): 0.5 ms at 100 rows against the sparse one's 0.1 ms,
// some 0.2 s at 1000 against a few milliseconds; the live graph needs two
// at every step whose links changed.
enum class EigenMethod { kAuto, kDense, kSparse };
inline constexpr int kDenseEigenUpTo = 48;

// The k smallest eigenvalues, ascending, of the symmetric matrix `a` (its
// lower triangle is read), 1 <= k <= a.rows(). Sparse (k < a.rows()):
// Lanczos in shift-and-invert mode (Spectra) about a shift sigma below every
// eigenvalue and near the smallest, on a sparse LDL^T factorisation of
// a - sigma I whose D proves, by Sylvester's law of inertia, that no
// eigenvalue lies below sigma: sigma = -1e-3 max|a_ii| when that holds (a
// Laplacian, a positive definite H), else found by bisection on that count
// from Gershgorin's lower bound. Where the factorisation or Lanczos fails,
// the dense solver answers. Both agree within about 1e-14 of the largest
// |a_ii| (tests/unit/live_graph_test.cc). `by_sparse`, when given: whether
// the sparse solver answered. Throws std::invalid_argument for a k out of
// range or a matrix that is not square.
std::vector<double> SmallestEigenvalues(const Eigen::SparseMatrix<double>& a, int k,
                                        EigenMethod method = EigenMethod::kAuto, bool* by_sparse = nullptr);

}  // namespace swarm::engine
