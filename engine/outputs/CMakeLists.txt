# The run's files: the recorded signals and timeseries.csv, summary.json,
# the run log, the MCAP export (docs/output-format.md).
add_library(swarm_outputs STATIC mcap_export.cc mcap_writer.cc output.cc output_file.cc record.cc runlog.cc summary.cc)
target_link_libraries(swarm_outputs PUBLIC swarm_scenario nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
swarm_warnings(swarm_outputs)
