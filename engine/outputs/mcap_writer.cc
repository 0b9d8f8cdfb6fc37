#include "engine/outputs/mcap_writer.h"

#include <zlib.h>

#include <stdexcept>

namespace swarm::engine {
namespace {

// Opcodes (spec: Records).
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicSize = 8;
constexpr size_t kChunkTarget = 1 << 20;  // bytes of records per chunk

// Little-endian fields, as the spec's serialization section lays them out.
void U8(std::string* b, uint8_t v) { b->push_back(static_cast<char>(v)); }
template <typename T>
void Le(std::string* b, T v) {
  for (size_t i = 0; i < sizeof(T); ++i) b->push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xFF));
}
void Str(std::string* b, const std::string& s) {
  Le<uint32_t>(b, static_cast<uint32_t>(s.size()));
  b->append(s);
}
void MapOf(std::string* b, const McapWriter::Map& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    Str(&body, k);
    Str(&body, v);
  }
  Str(b, body);  // a map is its byte length, then its entries
}
std::string Record(Op op, const std::string& body) {
  std::string r;
  U8(&r, op);
  Le<uint64_t>(&r, body.size());
  r.append(body);
  return r;
}
uint32_t Crc(uint32_t crc, const std::string& bytes) {
  return static_cast<uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& profile, const std::string& library)
    : out_(path), path_(path) {
  if (!out_) throw std::runtime_error(CannotWrite(path, out_));
  Emit(std::string(kMagic, kMagicSize));
  std::string h;
  Str(&h, profile);
  Str(&h, library);
  Emit(Record(kHeader, h));
}

McapWriter::~McapWriter() = default;

void McapWriter::Emit(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = Crc(data_crc_, bytes);
  offset_ += bytes.size();
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  std::string b;
  Le<uint16_t>(&b, id);
  Str(&b, name);
  Str(&b, encoding);
  Str(&b, data);
  schemas_.push_back(Record(kSchema, b));
  Emit(schemas_.back());
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                const Map& metadata) {
  if (schema_id == 0 || schema_id > schemas_.size()) throw std::invalid_argument("mcap: unknown schema id");
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  std::string b;
  Le<uint16_t>(&b, id);
  Le<uint16_t>(&b, schema_id);
  Str(&b, topic);
  Str(&b, message_encoding);
  MapOf(&b, metadata);
  channels_.push_back(Record(kChannel, b));
  Emit(channels_.back());
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns, const std::string& data) {
  if (channel_id == 0 || channel_id > channels_.size()) throw std::invalid_argument("mcap: unknown channel id");
  std::string b;
  Le<uint16_t>(&b, channel_id);
  Le<uint32_t>(&b, static_cast<uint32_t>(channel_counts_[channel_id]));  // sequence
  Le<uint64_t>(&b, log_time_ns);
  Le<uint64_t>(&b, publish_time_ns);
  b.append(data);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_ += Record(kMessage, b);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++channel_counts_[channel_id];
  ++message_count_;
  if (chunk_.size() >= kChunkTarget) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci{};
  ci.start_ns = chunk_start_ns_;
  ci.end_ns = chunk_end_ns_;
  ci.offset = offset_;
  ci.size = chunk_.size();
  std::string b;
  Le<uint64_t>(&b, chunk_start_ns_);
  Le<uint64_t>(&b, chunk_end_ns_);
  Le<uint64_t>(&b, chunk_.size());  // uncompressed size
  Le<uint32_t>(&b, Crc(0, chunk_));
  Str(&b, "");                      // no compression
  Le<uint64_t>(&b, chunk_.size());  // the records, length-prefixed by 8 bytes
  b.append(chunk_);
  const std::string chunk = Record(kChunk, b);
  ci.length = chunk.size();
  Emit(chunk);
  const uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    Le<uint16_t>(&m, channel);
    Le<uint32_t>(&m, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      Le<uint64_t>(&m, t);
      Le<uint64_t>(&m, off);
    }
    ci.index_offsets[channel] = offset_;
    Emit(Record(kMessageIndex, m));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(ci);
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ns_ = UINT64_MAX;
  chunk_end_ns_ = 0;
}

void McapWriter::AddMetadata(const std::string& name, const Map& entries) {
  std::string b;
  Str(&b, name);
  MapOf(&b, entries);
  const std::string r = Record(kMetadata, b);
  std::string index;
  Le<uint64_t>(&index, offset_);
  Le<uint64_t>(&index, r.size());
  Str(&index, name);
  metadata_index_.emplace_back(offset_, Record(kMetadataIndex, index));
  Emit(r);
}

void McapWriter::Close() {
  if (closed_) return;
  FlushChunk();
  std::string de;
  Le<uint32_t>(&de, data_crc_);
  const std::string data_end = Record(kDataEnd, de);
  out_.write(data_end.data(), static_cast<std::streamsize>(data_end.size()));
  offset_ += data_end.size();

  // The summary: each group of records, then an offset record per group.
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Op, uint64_t, uint64_t>> groups;
  const auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const std::string& r : records) summary += r;
    groups.emplace_back(op, start, summary_start + summary.size() - start);
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  {
    std::string s;
    Le<uint64_t>(&s, message_count_);
    Le<uint16_t>(&s, static_cast<uint16_t>(schemas_.size()));
    Le<uint32_t>(&s, static_cast<uint32_t>(channels_.size()));
    Le<uint32_t>(&s, 0);  // attachments
    Le<uint32_t>(&s, static_cast<uint32_t>(metadata_index_.size()));
    Le<uint32_t>(&s, static_cast<uint32_t>(chunks_.size()));
    Le<uint64_t>(&s, message_count_ ? start_ns_ : 0);
    Le<uint64_t>(&s, message_count_ ? end_ns_ : 0);
    std::string counts;
    for (const auto& [channel, n] : channel_counts_) {
      Le<uint16_t>(&counts, channel);
      Le<uint64_t>(&counts, n);
    }
    Le<uint32_t>(&s, static_cast<uint32_t>(counts.size()));
    s += counts;
    group(kStatistics, {Record(kStatistics, s)});
  }
  std::vector<std::string> chunk_indexes;
  for (const ChunkIndex& c : chunks_) {
    std::string b;
    Le<uint64_t>(&b, c.start_ns);
    Le<uint64_t>(&b, c.end_ns);
    Le<uint64_t>(&b, c.offset);
    Le<uint64_t>(&b, c.length);
    Le<uint32_t>(&b, static_cast<uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [channel, off] : c.index_offsets) {
      Le<uint16_t>(&b, channel);
      Le<uint64_t>(&b, off);
    }
    Le<uint64_t>(&b, c.index_length);
    Str(&b, "");
    Le<uint64_t>(&b, c.size);  // compressed size: stored as is
    Le<uint64_t>(&b, c.size);
    chunk_indexes.push_back(Record(kChunkIndex, b));
  }
  group(kChunkIndex, chunk_indexes);
  std::vector<std::string> metadata_indexes;
  for (const auto& m : metadata_index_) metadata_indexes.push_back(m.second);
  group(kMetadataIndex, metadata_indexes);
  const uint64_t offsets_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string b;
    U8(&b, op);
    Le<uint64_t>(&b, start);
    Le<uint64_t>(&b, length);
    summary += Record(kSummaryOffset, b);
  }
  // Footer: its CRC covers the summary and the footer up to this field.
  std::string footer;
  U8(&footer, kFooter);
  Le<uint64_t>(&footer, 8 + 8 + 4);
  Le<uint64_t>(&footer, summary_start);
  Le<uint64_t>(&footer, offsets_start);
  Le<uint32_t>(&footer, Crc(Crc(0, summary), footer));
  summary += footer;
  summary.append(kMagic, kMagicSize);
  out_.write(summary.data(), static_cast<std::streamsize>(summary.size()));
  out_.close();
  closed_ = true;
  if (!out_) throw std::runtime_error(CannotWrite(path_, out_));
}

}  // namespace swarm::engine
