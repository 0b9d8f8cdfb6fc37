add_executable(swarm main.cc launcher.cc)
target_link_libraries(swarm PRIVATE swarm_engine swarm_report swarm_cmdline swarm_runtime swarm_sweep)
swarm_warnings(swarm)
