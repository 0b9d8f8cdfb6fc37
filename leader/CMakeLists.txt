add_executable(swarm_leader main.cc leader_app.cc)
target_link_libraries(swarm_leader PRIVATE swarm_runtime)
swarm_warnings(swarm_leader)
