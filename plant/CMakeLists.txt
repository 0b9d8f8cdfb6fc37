# Which command each vehicle flies (pure: core only), unit-tested on its own.
add_library(swarm_command_gate STATIC command_gate.cc)
target_include_directories(swarm_command_gate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_command_gate PUBLIC swarm_core)
swarm_warnings(swarm_command_gate)

add_executable(swarm_plant main.cc plant_app.cc)
target_link_libraries(swarm_plant PRIVATE swarm_runtime swarm_command_gate)
swarm_warnings(swarm_plant)
