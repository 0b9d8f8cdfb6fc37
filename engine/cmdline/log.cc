#include "engine/cmdline/log.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <memory>

namespace swarm::engine::log {
namespace {

constexpr const char* kPattern = "%Y-%m-%dT%H:%M:%S.%eZ %l %v";

std::shared_ptr<spdlog::logger> Make(const char* name, bool to_stderr) {
  std::shared_ptr<spdlog::logger> l = spdlog::get(name);
  if (l) return l;
  l = to_stderr ? spdlog::stderr_logger_mt(name) : spdlog::stdout_logger_mt(name);
  l->set_pattern(kPattern, spdlog::pattern_time_type::utc);
  l->set_level(spdlog::level::info);
  l->flush_on(spdlog::level::trace);  // every line, at once: the launcher reads the logs as they grow
  return l;
}

spdlog::logger& Out() {
  static const std::shared_ptr<spdlog::logger> l = Make("swarm.out", false);
  return *l;
}
spdlog::logger& Err() {
  static const std::shared_ptr<spdlog::logger> l = Make("swarm.err", true);
  return *l;
}

}  // namespace

void Info(const std::string& message) { Out().info(message); }
void Warn(const std::string& message) { Err().warn(message); }
void Error(const std::string& message) { Err().error(message); }

std::string_view MessageOf(std::string_view line) {
  // "YYYY-MM-DDTHH:MM:SS.mmmZ " then a level word and a space.
  constexpr size_t kTime = 24;
  if (line.size() < kTime + 2 || line[4] != '-' || line[10] != 'T' || line[kTime - 1] != 'Z' || line[kTime] != ' ') {
    return line;
  }
  for (size_t i = 0; i < 4; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(line[i]))) return line;
  }
  const size_t level_end = line.find(' ', kTime + 1);
  if (level_end == std::string_view::npos) return line;
  const std::string_view level = line.substr(kTime + 1, level_end - kTime - 1);
  for (const char* l : {"trace", "debug", "info", "warning", "error", "critical"}) {
    if (level == l) return line.substr(level_end + 1);
  }
  return line;
}

}  // namespace swarm::engine::log
