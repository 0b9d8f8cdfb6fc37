# The local bus is header-only; its own target so that tests link it like the agent does.
add_library(swarm_local_bus INTERFACE)
target_link_libraries(swarm_local_bus INTERFACE swarm_runtime)

# What a control step has (pure: core only), unit-tested on its own.
add_library(swarm_step_assembler STATIC step_assembler.cc deferred_steps.cc)
target_include_directories(swarm_step_assembler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_step_assembler PUBLIC swarm_core)
swarm_warnings(swarm_step_assembler)

add_executable(swarm_agent main.cc agent_app.cc group_link.cc)
target_link_libraries(swarm_agent PRIVATE swarm_runtime swarm_local_bus swarm_step_assembler)
swarm_warnings(swarm_agent)
