// Generated scenarios for scaling studies and benchmarks: n vehicles in a
// V-shaped formation behind the paper's leader (Eq. 61), with the paper's
// disturbance, bounds, gains and timing, on a ring or a random connected graph.
#pragma once

#include <cstdint>
#include <string>

namespace swarm::engine {

struct GenerateOptions {
  int vehicles = 20;
  std::string graph = "ring";  // "ring" or "random"
  uint64_t seed = 1;           // random graph only
  double horizon_s = 20.0;
  double spacing_m = 40.0;     // between neighbouring slots of the V
};

// The scenario in Protobuf text format (idl/scenario.proto). Throws
// std::invalid_argument for fewer than 2 vehicles or an unknown graph.
std::string GenerateScenario(const GenerateOptions& o);

}  // namespace swarm::engine
