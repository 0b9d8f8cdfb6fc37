# What every DDS process shares: converters between topic types and core,
# options (options.cc), status board (status_board.cc), signals, waits and
# main() (lifecycle.cc).
add_library(swarm_runtime STATIC convert.cc layout.cc lifecycle.cc options.cc proc_stat.cc security_grants.cc serial_queue.cc status_board.cc)
target_include_directories(swarm_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_runtime PUBLIC swarm_engine swarm_cmdline swarm_dds Threads::Threads)
swarm_warnings(swarm_runtime)
