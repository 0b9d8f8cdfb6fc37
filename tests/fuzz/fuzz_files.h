// The fuzz targets' input as a file (the readers under test take paths):
// one file per process in /dev/shm, rewritten for every input.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace swarm::fuzz {

inline const std::string& InputPath(const char* suffix) {
  // Removed when the process exits (nothing left in /dev/shm).
  static const struct Path {
    std::string name;
    ~Path() { std::remove(name.c_str()); }
  } path{"/dev/shm/swarm_fuzz_" + std::to_string(getpid()) + suffix};
  return path.name;
}

inline const std::string& WriteInput(const uint8_t* data, size_t size, const char* suffix) {
  const std::string& path = InputPath(suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return path;
}

}  // namespace swarm::fuzz
