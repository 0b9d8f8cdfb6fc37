// Fuzz target: the timeseries.csv reader (`swarm report`, `compare`,
// `export`). A malformed file must be refused with std::runtime_error naming
// the file and line.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "engine/outputs/record.h"
#include "tests/fuzz/fuzz_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = swarm::fuzz::WriteInput(data, size, ".csv");
  try {
    (void)swarm::engine::ReadTimeseriesCsv(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
