add_executable(swarm_monitor main.cc monitor_app.cc)
target_link_libraries(swarm_monitor PRIVATE swarm_runtime)
swarm_warnings(swarm_monitor)
