add_executable(swarm_agent main.cc agent_app.cc)
target_link_libraries(swarm_agent PRIVATE swarm_runtime)
swarm_warnings(swarm_agent)
