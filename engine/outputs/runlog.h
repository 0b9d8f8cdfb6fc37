// Run logs: a self-describing binary file of every sample the monitor saw
// (idl/runlog.proto), written to FILE.partial and renamed when complete.
#pragma once

#include <fstream>
#include <functional>
#include <string>

#include "engine/outputs/output_file.h"
#include "engine/outputs/record.h"
#include "runlog.pb.h"

namespace swarm::engine {

inline constexpr char kRunLogMagic[] = "SWARMLOG";  // 8 bytes at the start of the file

class RunLogWriter {
 public:
  // Writes the magic and the header (with the schema filled in). Throws std::runtime_error.
  RunLogWriter(const std::string& path, runlog::Header header);
  ~RunLogWriter();
  // Assigns record->seq. After Commit() or Abort() a record is dropped: the
  // log is complete (the monitor's own "done", which says its outputs are
  // complete, and any status heard after it are not in it).
  void Write(runlog::Record* record);
  // Writes what is buffered and closes the file; throws std::runtime_error
  // naming the file and the reason if any write failed (a full disk). Later
  // records are dropped, as after Commit(), which renames it into place.
  void Close();
  void Commit();
  // A failed run: what was written so far is kept as PATH.incomplete.
  void Abort();
  uint64_t written() const { return seq_; }

 private:
  void Flush();  // buffer_ to the file
  static constexpr size_t kFlushBytes = 1 << 20;
  std::string path_, tmp_;
  OutputFile out_;  // lets go of the page cache behind it (output_file.h)
  std::string buffer_;  // delimited records not yet written
  uint64_t seq_ = 0;
  bool closed_ = false;
  bool done_ = false;
};

// Reads a run log: the header, then each record in order. Throws
// std::runtime_error naming the file and the record that cannot be read; a
// log of a failed run (*.incomplete) may end in a cut record, which is not read.
void ReadRunLog(const std::string& path, runlog::Header* header,
                const std::function<void(const runlog::Record&)>& each);

// The telemetry records of a log as complete per-step records, in step order
// (what the monitor wrote to timeseries.csv).
std::vector<StepRecord> StepRecordsFromLog(const std::string& path, runlog::Header* header);

runlog::Vec3 ToLog(const core::Vec3& v);
void ToLog(const core::Vec3& from, runlog::Vec3* to);
// A file's schema with every file it imports, as a serialized
// FileDescriptorSet (the run log's header, MCAP's protobuf schemas).
std::string SchemaOf(const google::protobuf::FileDescriptor* file);
core::Vec3 FromLog(const runlog::Vec3& v);
// The recorded signals (engine/outputs/signals.h) into and out of a logged Telemetry.
void ToLog(const VehicleSample& v, runlog::Telemetry* t);
VehicleSample FromLog(const runlog::Telemetry& t);

}  // namespace swarm::engine
