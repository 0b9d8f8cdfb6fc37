# Pure math: Eigen only. No I/O library, no Fast DDS, no Protobuf may be linked
# here; tests/unit/core_purity_test checks that no such header is included.
add_library(swarm_core STATIC
  actuators.cc
  agent.cc
  assumptions.cc
  bounds.cc
  chattering.cc
  controller.cc
  disturbance.cc
  errors.cc
  formation.cc
  graph.cc
  implicit_super_twisting.cc
  leader.cc
  network.cc
  nldi.cc
  plant.cc
  scenario.cc
  signal.cc
  sensors.cc
  super_twisting.cc
  wind.cc
  wind_field.cc
)
target_include_directories(swarm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_core PUBLIC Eigen3::Eigen)
swarm_warnings(swarm_core)
