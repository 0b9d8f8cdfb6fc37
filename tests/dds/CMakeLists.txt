# DDS layer tests. Loopback profile only, private domain ids (see
# dds_test_util.h); added by tests/CMakeLists.txt with add_subdirectory(dds).

if(NOT TARGET swarm_dds)
  return()
endif()

include(GoogleTest)

add_executable(dds_test
  dds_test_main.cc
  dds_test_util.h
  exchange_test.cc
  participant_test.cc
  security_test.cc
  status_board_test.cc
  topics_test.cc
  writer_reader_test.cc)
target_include_directories(dds_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(dds_test PRIVATE swarm_dds swarm_runtime GTest::gtest Threads::Threads)
target_compile_definitions(dds_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarm_warnings(dds_test)
# One process per test case (gtest_discover_tests), so each gets its own
# domain id; DISCOVERY_TIMEOUT because listing needs the Fast DDS libraries.
gtest_discover_tests(dds_test
  DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 120 LABELS dds)

# runtime/convert: bit-exact round trips and validity checks; agents::LocalBus
# (no participant).
add_executable(runtime_convert_test convert_test.cc local_bus_test.cc options_test.cc)
target_link_libraries(runtime_convert_test PRIVATE swarm_runtime swarm_local_bus GTest::gtest_main)
swarm_warnings(runtime_convert_test)
gtest_discover_tests(runtime_convert_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds)

# A helper the integration test runs beside a swarm: it publishes invalid samples.
add_executable(rogue_publisher rogue_publisher.cc)
target_include_directories(rogue_publisher PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(rogue_publisher PRIVATE swarm_dds)
swarm_warnings(rogue_publisher)
