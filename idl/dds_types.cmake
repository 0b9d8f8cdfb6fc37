# Generates the C++ types of swarm_topics.idl with fastddsgen at BUILD time and
# builds them into the static library swarm_dds_types. Nothing generated is
# committed: the files land in ${CMAKE_CURRENT_BINARY_DIR}/generated.
#
# fastddsgen 2.3.0 writes exactly four files per IDL file (checked):
#   <name>.h  <name>.cxx  <name>PubSubTypes.h  <name>PubSubTypes.cxx
# (no TypeObject files, since -typeobject is not passed).
#
# Included from idl/CMakeLists.txt. Only does anything when SWARM_BUILD_DDS is ON.

if(NOT SWARM_BUILD_DDS)
  return()
endif()

# The top-level CMakeLists looks for Fast DDS only after add_subdirectory(idl);
# find it here too (find_package is idempotent; the imported targets are
# directory-scoped, so this is what makes them visible in this directory).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(SWARM_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/swarm_topics.idl)
set(SWARM_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SWARM_IDL_GEN_SOURCES
  ${SWARM_IDL_GEN_DIR}/swarm_topics.cxx
  ${SWARM_IDL_GEN_DIR}/swarm_topicsPubSubTypes.cxx)
set(SWARM_IDL_GEN_HEADERS
  ${SWARM_IDL_GEN_DIR}/swarm_topics.h
  ${SWARM_IDL_GEN_DIR}/swarm_topicsPubSubTypes.h)

add_custom_command(
  OUTPUT ${SWARM_IDL_GEN_SOURCES} ${SWARM_IDL_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SWARM_IDL_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${SWARM_IDL_GEN_DIR} ${SWARM_IDL_FILE}
  DEPENDS ${SWARM_IDL_FILE}
  COMMENT "fastddsgen: generating DDS types from swarm_topics.idl"
  VERBATIM)

# Generated code: no swarm_warnings() here, on purpose.
add_library(swarm_dds_types STATIC ${SWARM_IDL_GEN_SOURCES} ${SWARM_IDL_GEN_HEADERS})
# SYSTEM: our own targets compile with -Wall -Wextra -Wpedantic and include
# these headers; warnings in generated code are not ours to fix.
target_include_directories(swarm_dds_types SYSTEM PUBLIC ${SWARM_IDL_GEN_DIR})
target_link_libraries(swarm_dds_types PUBLIC fastcdr fastrtps)
target_compile_features(swarm_dds_types PUBLIC cxx_std_11)
set_target_properties(swarm_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
