// `swarm run`: starts the leader, the plant, one agent per vehicle and the
// monitor as separate OS processes, shows progress, stops every child on
// Ctrl-C or on any child's failure, and leaves the run folder behind.
#pragma once

#include <string>
#include <vector>

namespace swarm::cli {

int RunCommand(const std::vector<std::string>& args, const std::string& self_exe);

}  // namespace swarm::cli
