// The log of every DDS process (spdlog, Debian's libspdlog-dev): one line
// per message, "<UTC time> <level> <message>", e.g.
//   2026-12-18T13:40:01.123Z info plant: done, 10001 steps in 4.3 s wall
// written whole by one call (lines of concurrent threads never interleave);
// info to standard output, warnings and errors to standard error, each line
// flushed. The launcher and the tests read the message part (MessageOf).
#pragma once

#include <string>
#include <string_view>

namespace swarm::engine::log {

void Info(const std::string& message);
void Warn(const std::string& message);
void Error(const std::string& message);

// The message of a log line: the line without its time and level; a line
// of another form is returned as it is.
std::string_view MessageOf(std::string_view line);

}  // namespace swarm::engine::log
