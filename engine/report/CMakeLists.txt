# Reports and comparisons: report.md with gnuplot figures, compare.md.
add_library(swarm_report STATIC report.cc)
target_link_libraries(swarm_report PUBLIC swarm_outputs)
swarm_warnings(swarm_report)
