# What every process of the project shares, DDS or not: command lines
# (CLI11), the log (spdlog), the run's identity, exit codes, option ranges.
find_package(spdlog REQUIRED)
add_library(swarm_cmdline STATIC command_line.cc log.cc run_options.cc)
target_link_libraries(swarm_cmdline PUBLIC swarm_outputs CLI11::CLI11 PRIVATE spdlog::spdlog)
swarm_warnings(swarm_cmdline)
