// What a scenario is, in words and as a graph: `swarm validate`'s text and
// the edges the summaries measure the formation error over.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {

// The scenario graph's edges as (id_a, id_b), ids from 1, a < b.
std::vector<std::pair<int, int>> GraphEdges(const core::Scenario& s);

// Human-readable description for `swarm validate`.
std::string DescribeScenario(const LoadedScenario& s);

}  // namespace swarm::engine
