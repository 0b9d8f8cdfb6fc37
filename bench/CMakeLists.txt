# Benchmarks: figures printed, never asserted (docs/benchmarks.md).
if(benchmark_FOUND)
  add_executable(engine_bench engine_bench.cc)
  target_link_libraries(engine_bench PRIVATE swarm_engine benchmark::benchmark)
  target_compile_definitions(engine_bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  swarm_warnings(engine_bench)
else()
  message(STATUS "libbenchmark-dev not found: benchmarks not built")
endif()
