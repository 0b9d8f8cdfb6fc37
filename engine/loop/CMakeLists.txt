# The in-process engine: every vehicle, controller and the leader in one
# loop (`swarm sim`), the reference every DDS run equals.
add_library(swarm_engine STATIC engine.cc)
target_link_libraries(swarm_engine PUBLIC swarm_outputs swarm_scenario)
swarm_warnings(swarm_engine)
