# swarm_dds: the DDS infrastructure layer (participant, typed writer/reader,
# topic names, XML QoS profiles). No process logic here.

add_library(swarm_dds STATIC
  loopback_guard.cc participant.cc security.cc
  participant.h
  security.h
  reader.h
  topics.h
  writer.h)
# "dds/participant.h" style includes, from the source tree root.
target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(OpenSSL REQUIRED)
target_link_libraries(swarm_dds PUBLIC swarm_dds_types fastrtps fastcdr PRIVATE OpenSSL::Crypto)
# The profiles file of the source tree, as an absolute path (overridable at
# run time by Participant::Config::profiles_file or SWARM_DDS_PROFILES_FILE).
set(SWARM_DDS_PROFILES_FILE ${CMAKE_CURRENT_SOURCE_DIR}/profiles/swarm_profiles.xml
    CACHE INTERNAL "Fast DDS XML profiles of the swarm")
target_compile_definitions(swarm_dds PRIVATE
  SWARM_DDS_DEFAULT_PROFILES_FILE="${SWARM_DDS_PROFILES_FILE}")
swarm_warnings(swarm_dds)
