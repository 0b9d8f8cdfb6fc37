# The run's files: the recorded signals and timeseries.csv, summary.json,
# the run log, the MCAP export (docs/output-format.md).
# The live graph's eigenvalues (live_graph.cc): Spectra, header-only over Eigen.
find_package(spectra CONFIG REQUIRED)
add_library(swarm_outputs STATIC live_graph.cc mcap_export.cc mcap_writer.cc output.cc output_file.cc record.cc runlog.cc
                                 summary.cc)
target_link_libraries(swarm_outputs PUBLIC swarm_scenario nlohmann_json::nlohmann_json PRIVATE Spectra::Spectra ZLIB::ZLIB)
swarm_warnings(swarm_outputs)
