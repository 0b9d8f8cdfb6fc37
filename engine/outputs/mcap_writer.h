// A writer of MCAP files (https://mcap.dev/spec, format version 0): the log
// format that Foxglove and the ROS 2 tools open. Messages go into
// uncompressed chunks with message indexes, and the file ends with a summary
// (schemas, channels, statistics, chunk and metadata indexes, summary
// offsets), so readers can seek; every CRC is written.
//
// No MCAP library is packaged in Debian 12, so this is the project's own: it
// writes only what the spec requires of a writer, and tests/unit/mcap_test.py
// reads its files back with the `mcap` Python package (an independent reader,
// CRCs checked).
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "engine/outputs/output_file.h"

namespace swarm::engine {

class McapWriter {
 public:
  using Map = std::vector<std::pair<std::string, std::string>>;

  // Opens (truncates) path and writes the magic and the header. Throws
  // std::runtime_error if the file cannot be written.
  McapWriter(const std::string& path, const std::string& profile, const std::string& library);
  ~McapWriter();  // closes the file if Close() was not called (a file without a summary)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1. encoding e.g. "protobuf" (data: a FileDescriptorSet).
  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  // message_encoding e.g. "protobuf".
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const Map& metadata = {});
  // Times in nanoseconds. Messages may come in any time order.
  void Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns, const std::string& data);
  void AddMetadata(const std::string& name, const Map& entries);
  // Writes the last chunk, the data end, the summary and the footer; throws
  // std::runtime_error on a write error.
  void Close();

  uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex {
    uint64_t start_ns, end_ns, offset, length, index_length, size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  void Emit(const std::string& record);  // into the file, CRC of the data section kept
  void FlushChunk();

  OutputFile out_;  // lets go of the page cache behind it (output_file.h)
  std::string path_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  bool closed_ = false;
  std::vector<std::string> schemas_, channels_;  // their records, repeated in the summary
  std::vector<std::pair<uint64_t, std::string>> metadata_index_;  // (offset, record) of each Metadata
  std::vector<ChunkIndex> chunks_;
  std::map<uint16_t, uint64_t> channel_counts_;
  uint64_t message_count_ = 0, start_ns_ = UINT64_MAX, end_ns_ = 0;
  // The open chunk: its records, time range and message index per channel.
  std::string chunk_;
  uint64_t chunk_start_ns_ = UINT64_MAX, chunk_end_ns_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
};

}  // namespace swarm::engine
