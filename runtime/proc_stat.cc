#include "runtime/proc_stat.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarm::runtime {

std::optional<ProcessCpu> ParseProcStat(const std::string& line, long ticks_per_s) {
  const size_t close = line.rfind(')');
  if (close == std::string::npos || ticks_per_s <= 0) return std::nullopt;
  std::istringstream in(line.substr(close + 1));
  // Fields from the third (state): utime, stime, cutime, cstime are the 14th to 17th.
  std::vector<std::string> f;
  std::string token;
  while (f.size() < 15 && in >> token) f.push_back(token);
  if (f.size() < 15) return std::nullopt;
  try {
    size_t used = 0;
    double ticks[4];
    for (int k = 0; k < 4; ++k) {
      const std::string& s = f[11 + k];
      ticks[k] = static_cast<double>(std::stoull(s, &used));
      if (used != s.size()) return std::nullopt;
    }
    return ProcessCpu{(ticks[0] + ticks[1]) / ticks_per_s, (ticks[2] + ticks[3]) / ticks_per_s};
  } catch (const std::exception&) {  // not a number
    return std::nullopt;
  }
}

std::optional<ProcessCpu> ReadProcessCpu(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  return ParseProcStat(line, sysconf(_SC_CLK_TCK));
}

}  // namespace swarm::runtime
