// What a run is called and how its options are bounded, shared by `swarm`
// (which links no DDS) and every DDS process (runtime/process.h): the run
// identity, exit codes, and the checked ranges of the run-time options.
// Everything here throws std::invalid_argument with the option and value.
#pragma once

#include <cstdint>
#include <string>

namespace swarm::engine {

// Exit codes of every process and of `swarm run`: 0 the run completed; 1 a
// runtime failure (the one-line reason is the process's last words); 2 bad
// input; 3 the run completed but degraded (the monitor and `swarm run` only;
// docs/dds.md); 128 + N stopped by signal N (130 SIGINT, 143 SIGTERM).
inline constexpr int kExitOk = 0, kExitRuntime = 1, kExitBadInput = 2, kExitDegraded = 3;

// The number in `value` of command-line option `option`; throws
// std::invalid_argument "OPTION: expected a number, got 'VALUE'" otherwise.
double ParseNumberOption(const std::string& option, const std::string& value);

// A run id: 1..64 characters of [A-Za-z0-9._-].
std::string CheckRunId(const std::string& opt, const std::string& id);
// A new run id no other run shares: "<UTC time>-<64 random bits in hex>".
std::string NewRunId();

// Ranges of the options every process takes.
inline constexpr double kTimeoutMin_s = 0.1, kTimeoutMax_s = 86400.0;
inline constexpr double kRealtimeMin = 1e-3, kRealtimeMax = 1e4;
// --realtime's value: a number in [kRealtimeMin, kRealtimeMax].
double ParseRealtimeFactor(const std::string& opt, const std::string& v);
// --step-timeout / --startup-timeout: seconds in [kTimeoutMin_s, kTimeoutMax_s].
double ParseTimeout(const std::string& opt, const std::string& v);
// A DDS domain id, 0..232 (Fast DDS's port mapping allows no more).
uint32_t ParseDomain(const std::string& opt, const std::string& v);

// A run folder to create: refuses (std::invalid_argument, exit 2) a path
// that exists as a file, or whose nearest existing ancestor is not a
// writable directory. Creates nothing.
void CheckOutDir(const std::string& opt, const std::string& dir);

}  // namespace swarm::engine
