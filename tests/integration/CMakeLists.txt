# Integration tests: whole processes, run by ctest.
add_test(NAME dds_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_run_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_integration PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS integration)
