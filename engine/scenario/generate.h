// Generated scenarios for scaling studies and benchmarks: n vehicles in a
// formation behind the paper's leader (Eq. 61), with the paper's
// disturbance, bounds, gains and timing, on a chosen graph.
#pragma once

#include <cstdint>
#include <string>

namespace swarm::engine {

struct GenerateOptions {
  int vehicles = 20;
  std::string graph = "ring";  // ring, grid, knn, geometric or random
  uint64_t seed = 1;           // random graph only
  double horizon_s = 20.0;
  double spacing_m = 40.0;     // between neighbouring slots of the formation
  std::string formation = "v";  // v, line, circle or grid
  int k = 4;                    // knn: each vehicle's nearest slots
  double radius_m = 0.0;        // geometric: slots within this distance (0: 1.5 x spacing)
};

// What the generated graph is like (printed by `swarm generate`).
struct GraphFigures {
  size_t edges = 0;
  int min_degree = 0, max_degree = 0;
  double mean_degree = 0.0;
  // Second smallest eigenvalue of the Laplacian (> 0: connected); -1 when
  // not computed (more than kSpectrumMaxVehicles vehicles).
  double algebraic_connectivity = -1.0;
  int components = 1;
};
inline constexpr int kSpectrumMaxVehicles = 2000;

// The scenario in Protobuf text format (idl/scenario.proto). Throws
// std::invalid_argument for fewer than 2 vehicles, an unknown formation or
// graph, bad parameters, or a graph that is not connected (with how many
// components it has and what to raise). `figures`, if given, receives the
// graph's figures.
std::string GenerateScenario(const GenerateOptions& o, GraphFigures* figures = nullptr);

}  // namespace swarm::engine
