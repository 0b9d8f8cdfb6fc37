// Fuzz target: the run-log reader (run.swlog: magic, varint-delimited
// Protobuf header and records) and the rebuilding of the timeseries from it.
// A damaged log must be refused with std::runtime_error naming the file.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <google/protobuf/stubs/logging.h>

#include "engine/outputs/runlog.h"
#include "tests/fuzz/fuzz_files.h"

// Protobuf logs every malformed string it parses: thousands of lines a
// second that slow the fuzzer and say nothing (the reader's verdict is its
// exception).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler([](google::protobuf::LogLevel, const char*, int, const std::string&) {});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = swarm::fuzz::WriteInput(data, size, ".swlog");
  try {
    swarm::runlog::Header header;
    size_t records = 0;
    swarm::engine::ReadRunLog(path, &header, [&](const swarm::runlog::Record&) { ++records; });
    (void)swarm::engine::StepRecordsFromLog(path, &header);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
