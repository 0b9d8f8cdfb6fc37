add_executable(swarm_plant main.cc plant_app.cc)
target_link_libraries(swarm_plant PRIVATE swarm_runtime)
swarm_warnings(swarm_plant)
