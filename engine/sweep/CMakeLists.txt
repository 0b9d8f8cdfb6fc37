# Monte Carlo campaigns (`swarm sweep`): many in-process runs of one scenario
# with varied fields, summarised one row per run.
find_package(Threads REQUIRED)
add_library(swarm_sweep STATIC sweep.cc)
target_link_libraries(swarm_sweep PUBLIC swarm_engine swarm_outputs swarm_report swarm_scenario Threads::Threads)
swarm_warnings(swarm_sweep)
