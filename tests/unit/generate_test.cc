// engine/generate: generated scenarios load, have the graph asked for, and
// are reproducible.
#include "engine/scenario/generate.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {
namespace {

TEST(GenerateTest, RingGivesEveryVehicleTwoNeighbours) {
  // GIVEN / WHEN a 20-vehicle ring
  const LoadedScenario s = LoadScenarioText(GenerateScenario({20, "ring", 1, 5.0, 40.0}), "ring.pbtxt");
  // THEN it loads, with 20 vehicles, each next to i-1 and i+1
  ASSERT_EQ(s.scenario.vehicles.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    const auto& nb = s.scenario.graph->neighbours(i);
    ASSERT_EQ(nb.size(), 2u) << "vehicle " << i + 1;
    EXPECT_NE(std::find(nb.begin(), nb.end(), (i + 1) % 20), nb.end());
    EXPECT_NE(std::find(nb.begin(), nb.end(), (i + 19) % 20), nb.end());
  }
  EXPECT_DOUBLE_EQ(s.scenario.timing.horizon_s, 5.0);
}

TEST(GenerateTest, RandomGraphIsConnectedAndSeeded) {
  // The loader refuses disconnected graphs, so loading proves connectivity.
  const std::string a = GenerateScenario({50, "random", 7, 5.0, 40.0});
  const std::string b = GenerateScenario({50, "random", 7, 5.0, 40.0});
  const std::string c = GenerateScenario({50, "random", 8, 5.0, 40.0});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const LoadedScenario s = LoadScenarioText(a, "random.pbtxt");
  size_t edges = 0;
  for (int i = 0; i < 50; ++i) edges += s.scenario.graph->neighbours(i).size();
  EXPECT_GE(edges / 2, 49u);  // at least a spanning tree
}

TEST(GenerateTest, BadOptionsAreRefused) {
  EXPECT_THROW(GenerateScenario({1, "ring", 1, 5.0, 40.0}), std::invalid_argument);
  EXPECT_THROW(GenerateScenario({5, "star", 1, 5.0, 40.0}), std::invalid_argument);
  EXPECT_THROW(GenerateScenario({5, "ring", 1, 0.0, 40.0}), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::engine
