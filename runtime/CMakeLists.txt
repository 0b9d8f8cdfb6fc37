# What every DDS process shares: converters between topic types and core,
# options, signals, status board.
add_library(swarm_runtime STATIC convert.cc process.cc)
target_include_directories(swarm_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_runtime PUBLIC swarm_engine swarm_dds Threads::Threads)
swarm_warnings(swarm_runtime)
