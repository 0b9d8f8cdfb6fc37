# When which steps are published (pure: the batching constants of dds/topics.h only), unit-tested.
add_library(swarm_lead_schedule STATIC lead_schedule.cc)
target_include_directories(swarm_lead_schedule PUBLIC ${PROJECT_SOURCE_DIR})
swarm_warnings(swarm_lead_schedule)

add_executable(swarm_leader main.cc leader_app.cc)
target_link_libraries(swarm_leader PRIVATE swarm_runtime swarm_lead_schedule)
swarm_warnings(swarm_leader)
