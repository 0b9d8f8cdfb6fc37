# Integration tests: whole processes, run by ctest.
add_test(NAME dds_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_run_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_integration PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS integration)

# Processes spread over network namespaces made by the test (needs root, ip, nft; skips otherwise).
add_test(NAME multihost_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(multihost_integration PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS integration)

# docker compose: builds the images and runs the paper scenario in containers (skips without Docker).
add_test(NAME compose_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(compose_integration PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE LABELS integration)

# The delay/loss sweep (tools/sweep-network.sh --quick): in-process, a few seconds.
add_test(NAME network_sweep
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/sweep_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(network_sweep PROPERTIES TIMEOUT 300 LABELS integration)

# DDS-Security (docs/security.md): secure runs, outsiders kept out, tampering and narrow grants refused.
add_test(NAME security_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(security_integration PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS integration)
