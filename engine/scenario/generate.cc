#include "engine/scenario/generate.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/constants.h"
#include "core/types.h"

namespace swarm::engine {
namespace {

// A small deterministic generator (splitmix64), the same on every platform.
struct Rng {
  core::SplitMix64Stream stream;
  explicit Rng(uint64_t seed) : stream{seed} {}
  uint64_t Next() { return stream.Next(); }
  int Below(int n) { return static_cast<int>(Next() % static_cast<uint64_t>(n)); }
};

struct Slot {
  double x, y;  // clearance in the leader's course frame [m]: x ahead, y right
};

int GridColumns(int n) { return static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))); }

std::vector<Slot> Slots(const GenerateOptions& o) {
  const int n = o.vehicles;
  const double d = o.spacing_m;
  std::vector<Slot> s(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    Slot& p = s[static_cast<size_t>(i)];
    if (o.formation == "v") {
      // Slot 0 at the apex, then alternating left/right arms of the V.
      const int slot = (i + 1) / 2;
      const double side = i == 0 ? 0.0 : (i % 2 == 1 ? -1.0 : 1.0);
      p = {-d * slot, side * d * slot};
    } else if (o.formation == "line") {
      // Abreast, centred on the leader's track.
      p = {0.0, d * (i - (n - 1) / 2.0)};
    } else if (o.formation == "circle") {
      // Neighbouring slots d apart, the circle behind the leader.
      const double r = std::max(d, d * n / (2.0 * core::kPi));
      const double a = 2.0 * core::kPi * i / n;
      p = {-(r + d) + r * std::cos(a), r * std::sin(a)};
    } else {  // grid: rows behind the leader
      const int cols = GridColumns(n);
      p = {-d * (i / cols), d * (i % cols - (cols - 1) / 2.0)};
    }
  }
  return s;
}

double Distance(const Slot& a, const Slot& b) { return std::hypot(a.x - b.x, a.y - b.y); }

std::set<std::pair<int, int>> Edges(const GenerateOptions& o, const std::vector<Slot>& slots) {
  const int n = o.vehicles;
  std::set<std::pair<int, int>> e;
  const auto add = [&](int a, int b) {
    if (a != b) e.insert({std::min(a, b), std::max(a, b)});
  };
  if (o.graph == "ring") {
    for (int i = 1; i <= n; ++i) add(i, i % n + 1);
  } else if (o.graph == "grid") {
    // The ids laid out row by row (as the grid formation places them).
    const int cols = GridColumns(n);
    for (int i = 0; i < n; ++i) {
      if ((i + 1) % cols != 0 && i + 1 < n) add(i + 1, i + 2);
      if (i + cols < n) add(i + 1, i + cols + 1);
    }
  } else if (o.graph == "knn") {
    std::vector<int> order(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      std::iota(order.begin(), order.end(), 0);
      const auto closer = [&](int a, int b) {
        const double da = Distance(slots[static_cast<size_t>(i)], slots[static_cast<size_t>(a)]);
        const double db = Distance(slots[static_cast<size_t>(i)], slots[static_cast<size_t>(b)]);
        return da < db || (da == db && a < b);  // ties by id: deterministic
      };
      const int k = std::min(o.k + 1, n);  // itself first
      std::partial_sort(order.begin(), order.begin() + k, order.end(), closer);
      for (int m = 0; m < k; ++m) add(i + 1, order[static_cast<size_t>(m)] + 1);
    }
  } else if (o.graph == "geometric") {
    const double r = o.radius_m > 0.0 ? o.radius_m : 1.5 * o.spacing_m;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (Distance(slots[static_cast<size_t>(i)], slots[static_cast<size_t>(j)]) <= r + 1e-9) add(i + 1, j + 1);
      }
    }
  } else {
    Rng rng{o.seed};
    // A random spanning tree (connected by construction), plus n/2 extra edges.
    for (int i = 2; i <= n; ++i) add(1 + rng.Below(i - 1), i);
    for (int k = 0; k < n / 2; ++k) add(1 + rng.Below(n), 1 + rng.Below(n));
  }
  return e;
}

GraphFigures Figures(int n, const std::set<std::pair<int, int>>& edges) {
  GraphFigures f;
  f.edges = edges.size();
  std::vector<int> degree(static_cast<size_t>(n), 0);
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int a) {
    while (parent[static_cast<size_t>(a)] != a) a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  };
  for (const auto& [a, b] : edges) {
    ++degree[static_cast<size_t>(a - 1)];
    ++degree[static_cast<size_t>(b - 1)];
    parent[static_cast<size_t>(root(a - 1))] = root(b - 1);
  }
  f.min_degree = *std::min_element(degree.begin(), degree.end());
  f.max_degree = *std::max_element(degree.begin(), degree.end());
  f.mean_degree = 2.0 * static_cast<double>(edges.size()) / n;
  f.components = 0;
  for (int i = 0; i < n; ++i) f.components += root(i) == i ? 1 : 0;
  if (n <= kSpectrumMaxVehicles) {
    Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
    for (const auto& [a, b] : edges) {
      l(a - 1, b - 1) -= 1.0;
      l(b - 1, a - 1) -= 1.0;
      l(a - 1, a - 1) += 1.0;
      l(b - 1, b - 1) += 1.0;
    }
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l, Eigen::EigenvaluesOnly).eigenvalues();
    f.algebraic_connectivity = ev(1);
  }
  return f;
}

}  // namespace

std::string GenerateScenario(const GenerateOptions& o, GraphFigures* figures) {
  const int n = o.vehicles;
  if (n < 2) throw std::invalid_argument("generate: need at least 2 vehicles, got " + std::to_string(n));
  const std::set<std::string> graphs{"ring", "grid", "knn", "geometric", "random"};
  const std::set<std::string> formations{"v", "line", "circle", "grid"};
  if (!graphs.count(o.graph)) {
    throw std::invalid_argument("generate: graph must be ring, grid, knn, geometric or random, got " + o.graph);
  }
  if (!formations.count(o.formation)) {
    throw std::invalid_argument("generate: formation must be v, line, circle or grid, got " + o.formation);
  }
  if (!(o.horizon_s > 0.0)) throw std::invalid_argument("generate: horizon must be > 0");
  if (!(o.spacing_m > 0.0)) throw std::invalid_argument("generate: spacing must be > 0");
  if (o.k < 1) throw std::invalid_argument("generate: --k must be >= 1, got " + std::to_string(o.k));
  if (!(o.radius_m >= 0.0)) throw std::invalid_argument("generate: --radius must be >= 0");
  const std::vector<Slot> slots = Slots(o);
  const std::set<std::pair<int, int>> edges = Edges(o, slots);
  const GraphFigures f = Figures(n, edges);
  if (f.components > 1) {
    throw std::invalid_argument("generate: the " + o.graph + " graph of this " + o.formation + " formation has " +
                                std::to_string(f.components) + " components, not one" +
                                (o.graph == "knn" ? ": raise --k" : o.graph == "geometric" ? ": raise --radius" : ""));
  }
  if (figures != nullptr) *figures = f;
  std::ostringstream s;
  s.precision(17);
  s << "# Generated by `swarm generate --vehicles " << n << " --formation " << o.formation << " --graph " << o.graph;
  if (o.graph == "random") s << " --seed " << o.seed;
  if (o.graph == "knn") s << " --k " << o.k;
  if (o.graph == "geometric" && o.radius_m > 0.0) s << " --radius " << o.radius_m;
  s << " --spacing " << o.spacing_m << " --horizon " << o.horizon_s << "`.\n";
  s << "# Graph: " << f.edges << " edges, degree " << f.min_degree << "-" << f.max_degree << " (mean " << f.mean_degree
    << "), algebraic connectivity ";
  if (f.algebraic_connectivity >= 0.0) {
    s << f.algebraic_connectivity << "\n";
  } else {
    s << "not computed (more than " << kSpectrumMaxVehicles << " vehicles; connected)\n";
  }
  s << "name: \"gen_" << (o.formation == "v" ? "" : o.formation + "_") << o.graph << "_" << n << "\"\n";
  for (int i = 1; i <= n; ++i) {
    const Slot& p = slots[static_cast<size_t>(i - 1)];
    const double phase = 2.0 * core::kPi * (i - 1) / n;
    // Start 20 m behind the slot (leader at x = 80 m, y = 20 m at t = 0), level, at 45 m/s.
    s << "vehicle { id: " << i << " position_m: [" << 80.0 + p.x - 20.0 << ", " << 20.0 + p.y << ", -100]"
      << " velocity_mps: [45, 0, 0] clearance { x { offset: " << p.x << " } y { offset: " << p.y
      << " } z { sin { amplitude: 10 omega_radps: 0.1 phase_rad: " << phase << " } } } }\n";
  }
  for (const auto& [a, b] : edges) s << "edge { a: " << a << " b: " << b << " }\n";
  s << "leader { paper {} }\n"
       "frame: COURSE\n"
       "disturbance { paper {} }\n"
       "bounds { delta_mps2: [0.2, 0.2, 0.2] delta_dot_mps3: [0.1, 0.1, 0.1] omega_radps: 0.17 epsilon: 0.42 }\n"
       "controller {\n"
       "  type: LPF_SMC\n"
       "  gains { kp: 0.0625 kd: 0.5 }\n"
       "  lpf_smc { eta: 1.0 zeta: 1.0 }\n"
       "  smc { slope: 0.25 eta: 0.77 }\n"
       "  sat_smc { slope: 0.25 eta: 0.77 boundary_layer: 0.05 }\n"
       "  super_twisting { slope: 0.25 k1: 1.21 k2: 0.72 }\n"
       "}\n";
  s << "timing { physics_step_s: 0.001 control_period_s: 0.01 horizon_s: " << o.horizon_s << " }\n";
  return s.str();
}

}  // namespace swarm::engine
