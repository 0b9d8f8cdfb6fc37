# The in-process engine, scenario loading, and the run outputs (CSV, summary)
# shared by `swarm sim` and the DDS monitor.
add_library(swarm_engine STATIC
  command_line.cc
  engine.cc
  generate.cc
  mcap_export.cc
  mcap_writer.cc
  output.cc
  record.cc
  report.cc
  run_options.cc
  runlog.cc
  scenario_loader.cc
  summary.cc
)
target_include_directories(swarm_engine PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
target_link_libraries(swarm_engine PUBLIC swarm_core swarm_proto nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE ZLIB::ZLIB)
target_compile_definitions(swarm_engine PUBLIC SWARM_VERSION="${PROJECT_VERSION}")
swarm_warnings(swarm_engine)
