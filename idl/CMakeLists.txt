# Protobuf schemas (scenario files, run logs), generated at build time.
protobuf_generate_cpp(SWARM_PROTO_SRCS SWARM_PROTO_HDRS scenario.proto runlog.proto foxglove_scene.proto
                      campaign.proto)
add_library(swarm_proto STATIC ${SWARM_PROTO_SRCS} ${SWARM_PROTO_HDRS})
target_include_directories(swarm_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(swarm_proto PUBLIC protobuf::libprotobuf)
target_compile_features(swarm_proto PUBLIC cxx_std_17)

# DDS topic types (fastddsgen at build time).
if(SWARM_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds_types.cmake)
  include(dds_types.cmake)
endif()
