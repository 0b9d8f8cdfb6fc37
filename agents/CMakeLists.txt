# The local bus is header-only; its own target so that tests link it like the agent does.
add_library(swarm_local_bus INTERFACE)
target_link_libraries(swarm_local_bus INTERFACE swarm_runtime)

add_executable(swarm_agent main.cc agent_app.cc)
target_link_libraries(swarm_agent PRIVATE swarm_runtime swarm_local_bus)
swarm_warnings(swarm_agent)
