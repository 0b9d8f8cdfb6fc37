# Scenario files: loading and checking (Protobuf text format), describing,
# generating.
add_library(swarm_scenario STATIC describe.cc generate.cc scenario_loader.cc)
target_include_directories(swarm_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_scenario PUBLIC swarm_core swarm_proto)
target_compile_definitions(swarm_scenario PUBLIC SWARM_VERSION="${PROJECT_VERSION}")
swarm_warnings(swarm_scenario)
