// The CPU time of a process, split into its own threads' and that of the
// children it waited for, from /proc/PID/stat. wait4() gives only their sum
// (the monitor's with its report's gnuplot): the launcher reads the split
// while the exited child is still a zombie (waitid with WNOWAIT), then reaps it.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>

namespace swarm::runtime {

struct ProcessCpu {
  double own_s = 0.0;       // utime + stime: the process's own threads
  double children_s = 0.0;  // cutime + cstime: the children it waited for
};

// One line of /proc/PID/stat ("PID (COMM) STATE ..."; COMM may hold spaces
// and parentheses), with `ticks_per_s` clock ticks a second. Empty if the
// line does not have the fields.
std::optional<ProcessCpu> ParseProcStat(const std::string& line, long ticks_per_s);

// /proc/PID/stat of `pid` read now; empty if it cannot be read.
std::optional<ProcessCpu> ReadProcessCpu(pid_t pid);

}  // namespace swarm::runtime
