# Command lines (CLI11), the run's identity, exit codes and option ranges:
# shared by `swarm` and every DDS process.
add_library(swarm_cmdline STATIC command_line.cc run_options.cc)
target_link_libraries(swarm_cmdline PUBLIC swarm_outputs CLI11::CLI11)
swarm_warnings(swarm_cmdline)
