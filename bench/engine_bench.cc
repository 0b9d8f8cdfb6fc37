// Benchmarks of the in-process engine (docs/benchmarks.md):
//   UAV-RK4-steps per second of the point-mass plant with the paper's disturbance,
//   and the wall time of the 100 s paper scenario (5 UAVs, all controllers), no I/O.
// Run: build/bench/engine_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "core/plant.h"
#include "engine/loop/engine.h"
#include "engine/scenario/scenario_loader.h"

namespace {

using namespace swarm;

void BM_PlantRk4Steps(benchmark::State& state) {
  auto dist = std::make_shared<core::SinusoidalDisturbance>(core::Vec3::Constant(0.2), core::Vec3::Constant(0.5),
                                                            core::Vec3::Zero());
  const core::PointMassPlant plant(dist);
  core::PlantState x = core::StateFromPositionVelocity(core::Vec3(0, 0, -100), core::Vec3(45, 0, 0));
  const core::AircraftInputs trim = core::PointMassPlant::TrimInputs(x);
  double t = 0.0;
  constexpr int kSteps = 1000;
  for (auto _ : state) {
    plant.Advance(t, 0.001, kSteps, trim, &x);
    t += 1.0;
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
  state.counters["uav_rk4_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kSteps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantRk4Steps);

void BM_PaperScenario(benchmark::State& state, const std::string& controller) {
  engine::LoadedScenario s = engine::LoadScenarioFile(SWARM_SOURCE_DIR "/scenarios/paper.pbtxt");
  core::ControllerType type;
  core::ParseControllerName(controller, &type);
  engine::OverrideController(&s, type);
  long uav_steps = 0;
  for (auto _ : state) {
    engine::Engine eng(s.scenario);
    double sink = 0.0;
    eng.Run([&](const engine::StepRecord& r) { sink += r.vehicles[0].e_m.x(); });
    benchmark::DoNotOptimize(sink);
    uav_steps += static_cast<long>(s.scenario.vehicles.size()) * s.scenario.timing.control_steps() *
                 s.scenario.timing.substeps();
  }
  state.counters["uav_rk4_steps_per_s"] = benchmark::Counter(static_cast<double>(uav_steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PaperScenario, lpf_smc, std::string("lpf_smc"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, smc, std::string("smc"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, pd, std::string("pd"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
