// engine/generate: generated scenarios load, have the graph asked for, and
// are reproducible.
#include "engine/scenario/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {
namespace {

GenerateOptions Options(int n, const std::string& graph, uint64_t seed, double horizon_s,
                        const std::string& formation = "v") {
  GenerateOptions o;
  o.vehicles = n;
  o.graph = graph;
  o.seed = seed;
  o.horizon_s = horizon_s;
  o.formation = formation;
  return o;
}

TEST(GenerateTest, RingGivesEveryVehicleTwoNeighbours) {
  // GIVEN / WHEN a 20-vehicle ring
  const LoadedScenario s = LoadScenarioText(GenerateScenario(Options(20, "ring", 1, 5.0)), "ring.pbtxt");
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
  const std::string a = GenerateScenario(Options(50, "random", 7, 5.0));
  const std::string b = GenerateScenario(Options(50, "random", 7, 5.0));
  const std::string c = GenerateScenario(Options(50, "random", 8, 5.0));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const LoadedScenario s = LoadScenarioText(a, "random.pbtxt");
  size_t edges = 0;
  for (int i = 0; i < 50; ++i) edges += s.scenario.graph->neighbours(i).size();
  EXPECT_GE(edges / 2, 49u);  // at least a spanning tree
}

// Every formation with every graph loads (the loader refuses disconnected
// graphs), and the figures are those of the graph written.
TEST(GenerateTest, EveryFormationAndGraphLoadsConnected) {
  for (const char* formation : {"v", "line", "circle", "grid"}) {
    for (const char* graph : {"ring", "grid", "knn", "geometric", "random"}) {
      GenerateOptions o = Options(60, graph, 3, 1.0, formation);
      if (std::string(graph) == "geometric" && std::string(formation) == "v") o.radius_m = 60.0;  // the V's arms are 40 m x sqrt 2 apart
      GraphFigures f;
      std::string text;
      try {
        text = GenerateScenario(o, &f);
      } catch (const std::invalid_argument& e) {
        ADD_FAILURE() << formation << "/" << graph << ": " << e.what();
        continue;
      }
      const LoadedScenario s = LoadScenarioText(text, "g.pbtxt");
      size_t degree_sum = 0;
      int min_degree = 1 << 30;
      for (int i = 0; i < 60; ++i) {
        degree_sum += s.scenario.graph->neighbours(i).size();
        min_degree = std::min(min_degree, static_cast<int>(s.scenario.graph->neighbours(i).size()));
      }
      EXPECT_EQ(f.edges, degree_sum / 2) << formation << "/" << graph;
      EXPECT_EQ(f.min_degree, min_degree) << formation << "/" << graph;
      EXPECT_GT(f.algebraic_connectivity, 1e-9) << formation << "/" << graph;
      EXPECT_EQ(f.components, 1);
    }
  }
}

// Known spectra: a ring of n has lambda_2 = 2 - 2 cos(2 pi / n); on a grid
// formation the grid graph joins each slot to the one beside and behind it,
// so every edge is one spacing long; k nearest gives every vehicle at least k.
TEST(GenerateTest, GraphsAreTheOnesAskedFor) {
  GraphFigures f;
  GenerateScenario(Options(40, "ring", 1, 1.0), &f);
  EXPECT_NEAR(f.algebraic_connectivity, 2.0 - 2.0 * std::cos(2.0 * 3.14159265358979323846 / 40), 1e-9);
  EXPECT_EQ(f.edges, 40u);
  GenerateOptions grid = Options(36, "grid", 1, 1.0, "grid");
  GenerateScenario(grid, &f);
  EXPECT_EQ(f.edges, 2u * 6u * 5u);  // a 6 x 6 lattice
  GenerateOptions geo = Options(36, "geometric", 1, 1.0, "grid");
  geo.radius_m = 41.0;  // only the lattice's own neighbours
  GenerateScenario(geo, &f);
  EXPECT_EQ(f.edges, 60u);
  GenerateOptions knn = Options(50, "knn", 1, 1.0, "circle");
  knn.k = 2;  // on a circle: the two beside it
  GenerateScenario(knn, &f);
  EXPECT_EQ(f.min_degree, 2);
  EXPECT_EQ(f.edges, 50u);
  // Disconnected: a radius below the spacing joins nothing.
  GenerateOptions apart = Options(10, "geometric", 1, 1.0, "line");
  apart.radius_m = 10.0;
  try {
    GenerateScenario(apart);
    ADD_FAILURE() << "a graph without edges was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("10 components, not one: raise --radius"), std::string::npos) << e.what();
  }
}

TEST(GenerateTest, BadOptionsAreRefused) {
  EXPECT_THROW(GenerateScenario(Options(1, "ring", 1, 5.0)), std::invalid_argument);
  EXPECT_THROW(GenerateScenario(Options(5, "star", 1, 5.0)), std::invalid_argument);
  EXPECT_THROW(GenerateScenario(Options(5, "ring", 1, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::engine
