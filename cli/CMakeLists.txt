add_executable(swarm main.cc)
target_link_libraries(swarm PRIVATE swarm_engine)
swarm_warnings(swarm)
