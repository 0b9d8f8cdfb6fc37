# The rows of timeseries.csv from the agents' telemetry (pure: engine records only), unit-tested.
add_library(swarm_row_assembler STATIC row_assembler.cc)
target_include_directories(swarm_row_assembler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_row_assembler PUBLIC swarm_outputs)
swarm_warnings(swarm_row_assembler)

add_executable(swarm_monitor main.cc monitor_app.cc)
target_link_libraries(swarm_monitor PRIVATE swarm_runtime swarm_row_assembler swarm_report)
swarm_warnings(swarm_monitor)
