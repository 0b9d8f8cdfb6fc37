# Everything that is not DDS, in five libraries, one per folder (namespace
# swarm::engine): scenario files, run outputs, the in-process loop, reports
# and command lines. Each DDS process links only what it uses.
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
add_subdirectory(scenario)
add_subdirectory(outputs)
add_subdirectory(loop)
add_subdirectory(report)
add_subdirectory(cmdline)
add_subdirectory(sweep)
