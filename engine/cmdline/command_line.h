// Command lines by CLI11 (Debian's libcli11-dev), one syntax for `swarm` and
// every process: `--opt VALUE` or `--opt=VALUE`, generated `--help`, and the
// project's own range checks (engine/cmdline/run_options.h) as CLI11 validators, so
// a bad value reads "--realtime: expected a factor in [0.001, 10000], got '0'".
// Exit codes stay 0 (help) and 2 (bad usage).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "engine/outputs/summary.h"

namespace swarm::engine {

namespace detail {
CLI::Validator Checked(const std::string& option, std::function<void(const std::string&, const std::string&)> check);
}  // namespace detail

// A validator running check(option, value), which throws
// std::invalid_argument with a message that starts with the option's name;
// what it returns is not used, so a parser serves as its own check:
// Checked("--domain", ParseDomain).
template <class F>
CLI::Validator Checked(const std::string& option, F check) {
  return detail::Checked(option, [check](const std::string& o, const std::string& v) { (void)check(o, v); });
}

// Parses args (without the program's name). Returns true if the command
// should run; false if --help was asked for (the help is printed). Throws
// std::invalid_argument with CLI11's or the check's one-line message on bad
// usage (every main maps it to exit 2).
bool ParseCommandLine(CLI::App& app, const std::vector<std::string>& args);

// The summary windows (--steady-from, --tail-from, --band) of `swarm sim`,
// `swarm run` and the monitor. raw, if given, collects them as given, to pass on.
void AddSummaryOptions(CLI::App& app, SummaryOptions* o, std::vector<std::string>* raw = nullptr);

// --out DIR, checked to be creatable (CheckOutDir).
CLI::Option* AddOutOption(CLI::App& app, std::string* dir, const std::string& what);

// The footer of every help: the exit codes.
std::string ExitCodesHelp(bool degraded);

}  // namespace swarm::engine
