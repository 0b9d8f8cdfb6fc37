#include "engine/cmdline/run_options.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>
#include <stdexcept>


namespace swarm::engine {

double ParseNumberOption(const std::string& option, const std::string& value) {
  size_t used = 0;
  double d = 0.0;
  try {
    d = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size()) {
    throw std::invalid_argument(option + ": expected a number, got '" + value + "'");
  }
  return d;
}

std::string CheckRunId(const std::string& opt, const std::string& id) {
  if (id.empty() || id.size() > 64 ||
      id.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") != std::string::npos) {
    throw std::invalid_argument(opt + ": expected a run id of 1..64 characters A-Z a-z 0-9 . _ -, got '" + id + "'");
  }
  return id;
}

std::string NewRunId() {
  std::random_device rd;  // /dev/urandom: two runs started in the same second still differ
  const uint64_t bits = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  char id[64];
  std::snprintf(id, sizeof id, "%s-%016llx", stamp, static_cast<unsigned long long>(bits));
  return id;
}

double ParseRealtimeFactor(const std::string& opt, const std::string& v) {
  const double f = ParseNumberOption(opt, v);
  if (!(f >= kRealtimeMin && f <= kRealtimeMax)) {
    throw std::invalid_argument(opt + ": expected a factor in [0.001, 10000], got '" + v + "'");
  }
  return f;
}

double ParseTimeout(const std::string& opt, const std::string& v) {
  const double t = ParseNumberOption(opt, v);
  if (!(t >= kTimeoutMin_s && t <= kTimeoutMax_s)) {
    throw std::invalid_argument(opt + ": expected seconds in [0.1, 86400], got '" + v + "'");
  }
  return t;
}

uint32_t ParseDomain(const std::string& opt, const std::string& v) {
  const double d = ParseNumberOption(opt, v);
  if (!(d >= 0 && d <= 232) || d != static_cast<double>(static_cast<uint32_t>(d))) {
    throw std::invalid_argument(opt + ": expected a DDS domain id 0..232, got '" + v + "'");
  }
  return static_cast<uint32_t>(d);
}

void CheckOutDir(const std::string& opt, const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw std::invalid_argument(opt + ": expected a folder, got ''");
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (ec) throw std::invalid_argument(opt + ": " + dir + ": " + ec.message());
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
    throw std::invalid_argument(opt + ": " + dir + ": exists and is not a folder");
  }
  // The nearest existing ancestor must be a folder we may write into.
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec)) {
    throw std::invalid_argument(opt + ": " + dir + ": " + p.string() + " is not a folder");
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0) {
    throw std::invalid_argument(opt + ": " + dir + ": " + p.string() + " is not writable");
  }
}

}  // namespace swarm::engine
