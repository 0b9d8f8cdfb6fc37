# Unit tests (GoogleTest, run by ctest). Core tests link swarm_core only, so
# they cannot reach Protobuf or the engine; engine and loader tests link
# swarm_engine. Each file is its own executable, listed explicitly (no GLOB).

# swarm_unit_test(NAME LIBRARY source...)
function(swarm_unit_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  swarm_warnings(${name})
  # The paper reproduction runs three 100 s simulations: allow it time on a busy machine.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# Pure math (core).
swarm_unit_test(leader_test swarm_core leader_test.cc)
swarm_unit_test(formation_test swarm_core formation_test.cc)
swarm_unit_test(graph_test swarm_core graph_test.cc)
swarm_unit_test(errors_test swarm_core errors_test.cc)
swarm_unit_test(nldi_test swarm_core nldi_test.cc)
swarm_unit_test(controller_test swarm_core controller_test.cc)
swarm_unit_test(super_twisting_test swarm_core super_twisting_test.cc)
swarm_unit_test(sensors_test swarm_core sensors_test.cc)
swarm_unit_test(actuators_test swarm_core actuators_test.cc)
swarm_unit_test(bounds_test swarm_core bounds_test.cc)
swarm_unit_test(rk4_test swarm_core rk4_test.cc)
swarm_unit_test(disturbance_test swarm_core disturbance_test.cc)
swarm_unit_test(wind_test swarm_core wind_test.cc)
swarm_unit_test(wind_field_test swarm_core wind_field_test.cc)
swarm_unit_test(assumption_check_test swarm_core assumption_check_test.cc)
swarm_unit_test(chattering_test swarm_core chattering_test.cc)
swarm_unit_test(network_test swarm_core network_test.cc)
swarm_unit_test(core_purity_test swarm_core core_purity_test.cc)

# Engine, scenario loader and CLI.
swarm_unit_test(scenario_loader_test swarm_engine scenario_loader_test.cc)
target_compile_definitions(scenario_loader_test PRIVATE SWARM_CLI_PATH="$<TARGET_FILE:swarm>")
add_dependencies(scenario_loader_test swarm)
swarm_unit_test(paper_reproduction_test swarm_engine paper_reproduction_test.cc)
swarm_unit_test(generate_test swarm_engine generate_test.cc)
swarm_unit_test(runlog_test swarm_engine runlog_test.cc)
swarm_unit_test(output_file_test swarm_engine output_file_test.cc)
swarm_unit_test(signals_test swarm_engine signals_test.cc)
swarm_unit_test(log_test swarm_cmdline log_test.cc)
swarm_unit_test(summary_json_test swarm_engine summary_json_test.cc)
swarm_unit_test(run_results_test swarm_engine run_results_test.cc)
target_link_libraries(run_results_test PRIVATE swarm_report)
swarm_unit_test(closed_loop_test swarm_engine closed_loop_test.cc)
swarm_unit_test(sweep_test swarm_sweep sweep_test.cc)
target_compile_definitions(sweep_test PRIVATE SWARM_CLI_PATH="$<TARGET_FILE:swarm>")
add_dependencies(sweep_test swarm)
swarm_unit_test(assumptions_test swarm_engine assumptions_test.cc)

# The processes' logic: the leader's schedule, the agent's steps, the plant's command gate, the monitor's rows
# (pure: no DDS; built with the DDS processes).
if(SWARM_BUILD_DDS)
  swarm_unit_test(step_assembler_test swarm_step_assembler step_assembler_test.cc)
  swarm_unit_test(command_gate_test swarm_command_gate command_gate_test.cc)
  swarm_unit_test(workers_test swarm_command_gate workers_test.cc)
  swarm_unit_test(row_assembler_test swarm_row_assembler row_assembler_test.cc)
  swarm_unit_test(lead_schedule_test swarm_lead_schedule lead_schedule_test.cc)
  swarm_unit_test(serial_queue_test swarm_runtime serial_queue_test.cc)
  swarm_unit_test(layout_test swarm_runtime layout_test.cc)
endif()
