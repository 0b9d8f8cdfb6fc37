#include "engine/outputs/runlog.h"

#include "core/network.h"
#include "engine/scenario/scenario_loader.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/util/delimited_message_util.h>

#include <cstring>
#include <limits>
#include <filesystem>
#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace swarm::engine {
namespace {

namespace pb = google::protobuf;

void AddWithDependencies(const pb::FileDescriptor* file, std::set<std::string>* seen, pb::FileDescriptorSet* set) {
  if (!seen->insert(file->name()).second) return;
  for (int i = 0; i < file->dependency_count(); ++i) AddWithDependencies(file->dependency(i), seen, set);
  file->CopyTo(set->add_file());
}

}  // namespace

std::string SchemaOf(const google::protobuf::FileDescriptor* file) {
  std::set<std::string> seen;
  pb::FileDescriptorSet set;
  AddWithDependencies(file, &seen, &set);
  return set.SerializeAsString();
}

runlog::Vec3 ToLog(const core::Vec3& v) {
  runlog::Vec3 m;
  ToLog(v, &m);
  return m;
}

core::Vec3 FromLog(const runlog::Vec3& v) { return core::Vec3(v.x(), v.y(), v.z()); }

RunLogWriter::RunLogWriter(const std::string& path, runlog::Header header)
    : path_(path), tmp_(path + ".partial") {
  out_.open(tmp_);
  if (!out_) throw std::runtime_error(CannotWrite(tmp_, out_));
  header.set_format("swarm-runlog");
  header.set_format_version(1);
  std::set<std::string> seen;
  AddWithDependencies(runlog::Header::descriptor()->file(), &seen, header.mutable_schema());
  out_.write(kRunLogMagic, 8);
  if (!pb::util::SerializeDelimitedToOstream(header, &out_)) throw std::runtime_error(CannotWrite(tmp_, out_));
}

RunLogWriter::~RunLogWriter() { Abort(); }

void RunLogWriter::Write(runlog::Record* r) {
  if (closed_) return;  // closed, or committed or aborted (see runlog.h)
  r->set_seq(seq_++);
  // Into one buffer, written out a megabyte at a time: a stream per record
  // (SerializeDelimitedToOstream) cost an allocation and a small write each,
  // two million of them for 1000 vehicles over 10 s.
  // (Not through a StringOutputStream: it grows the string to its whole
  // capacity, zeroing it, for every record.) The delimited form: the size
  // as a varint, then the message.
  const size_t size = r->ByteSizeLong();
  SWARM_ASSERT(size <= std::numeric_limits<uint32_t>::max());
  const uint32_t size32 = static_cast<uint32_t>(size);
  const size_t at = buffer_.size();
  buffer_.resize(at + pb::io::CodedOutputStream::VarintSize32(size32) + size);
  uint8_t* p = reinterpret_cast<uint8_t*>(&buffer_[at]);
  p = pb::io::CodedOutputStream::WriteVarint32ToArray(size32, p);
  r->SerializeWithCachedSizesToArray(p);
  if (buffer_.size() >= kFlushBytes) Flush();
}

void RunLogWriter::Flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void RunLogWriter::Close() {
  if (closed_) return;
  closed_ = true;
  Flush();
  out_.close();
  if (!out_) throw std::runtime_error(CannotWrite(tmp_, out_));
}

void RunLogWriter::Commit() {
  Close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp_ + ": " + ec.message());
  done_ = true;
}

void RunLogWriter::Abort() {
  if (done_) return;
  if (!closed_) {
    Flush();
    out_.close();
    closed_ = true;
  }
  // What was logged before the failure is kept, under a name that says so.
  std::error_code ec;
  std::filesystem::rename(tmp_, path_ + ".incomplete", ec);
  if (ec) std::filesystem::remove(tmp_, ec);
  done_ = true;
}

void ReadRunLog(const std::string& path, runlog::Header* header,
                const std::function<void(const runlog::Record&)>& each) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the run log");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kRunLogMagic, 8) != 0) {
    throw std::runtime_error(path + ": not a swarm run log (expected the bytes SWARMLOG at the start)");
  }
  pb::io::IstreamInputStream stream(&in);
  const std::string suffix = ".incomplete";
  const bool incomplete = path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  bool eof = false;
  if (!pb::util::ParseDelimitedFromZeroCopyStream(header, &stream, &eof) || header->format() != "swarm-runlog") {
    throw std::runtime_error(path + ": cannot read the run log's header");
  }
  runlog::Record r;
  for (uint64_t k = 0;; ++k) {
    r.Clear();
    if (!pb::util::ParseDelimitedFromZeroCopyStream(&r, &stream, &eof)) {
      if (eof) return;
      // The log of a failed run (*.incomplete) may end in the middle of a record.
      if (incomplete && in.eof()) return;
      throw std::runtime_error(path + ": record " + std::to_string(k) + " cannot be read (truncated or corrupt)");
    }
    each(r);
  }
}

void ToLog(const core::Vec3& from, runlog::Vec3* to) {
  to->set_x(from.x());
  to->set_y(from.y());
  to->set_z(from.z());
}

void ToLog(const VehicleSample& v, runlog::Telemetry* t) {
  // Into the message's own Vec3s (on its arena, if it has one): a
  // temporary per signal, copied in, showed in the monitor's profile.
#define SWARM_SIGNAL_TO_LOG(member, column, unit, meaning) ToLog(v.member, t->mutable_##member());
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_TO_LOG)
#undef SWARM_SIGNAL_TO_LOG
}

VehicleSample FromLog(const runlog::Telemetry& t) {
  VehicleSample v;
#define SWARM_SIGNAL_FROM_LOG(member, column, unit, meaning) v.member = FromLog(t.member());
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_FROM_LOG)
#undef SWARM_SIGNAL_FROM_LOG
  // A log of a version before the actuator limits has no tau_a: what was
  // flown was tau (docs/actuators.md).
  if (!t.has_tau_applied_mps2()) v.tau_applied_mps2 = v.tau_mps2;
  return v;
}

std::vector<StepRecord> StepRecordsFromLog(const std::string& path, runlog::Header* header) {
  struct Row {
    StepRecord rec;
    std::vector<char> have;
  };
  std::map<uint64_t, Row> steps;
  uint32_t n = 0;
  ReadRunLog(path, header, [&](const runlog::Record& r) {
    if (n == 0) n = header->vehicles();
    if (!r.has_telemetry() || r.has_rejected()) return;
    const runlog::Telemetry& t = r.telemetry();
    if (t.id() < 1 || t.id() > n) return;
    Row& row = steps[t.step()];
    if (row.rec.vehicles.empty()) {
      row.rec.vehicles.resize(n);
      row.rec.links.resize(n);
      row.have.assign(n, 0);
    }
    row.rec.step = static_cast<long>(t.step());
    row.rec.t_s = t.t_s();
    row.rec.vehicles[t.id() - 1] = FromLog(t);
    VehicleLinks& l = row.rec.links[t.id() - 1];
    l.dropped.assign(t.dropped_neighbours().begin(), t.dropped_neighbours().end());
    l.leader_age_steps = t.leader_age_steps();
    l.delivered = t.messages_delivered();
    l.lost = t.messages_lost();
    l.late = t.messages_late();
    row.have[t.id() - 1] = 1;
  });
  // Who controls at each step is the scenario's (its faults and leader
  // links, core::FleetModes): the others have no telemetry, and are
  // inactive samples in the rows, as in timeseries.csv.
  std::optional<LoadedScenario> s;
  if (header->has_scenario_text()) {
    try {
      s = LoadScenarioText(header->scenario_text(), header->scenario_file());
    } catch (const ScenarioError&) {
      s.reset();  // not this software's scenario: every vehicle is expected
    }
  }
  std::vector<StepRecord> out;
  if (s && s->scenario.vehicles.size() == n) {
    const double period = s->scenario.timing.control_period_s;
    core::FleetModes modes(s->scenario.network, static_cast<int>(n), period);
    const long last = s->scenario.timing.control_steps();
    for (long k = 0; k <= last; ++k) {
      auto it = steps.find(static_cast<uint64_t>(k));
      Row* row = it == steps.end() ? nullptr : &it->second;
      bool complete = true;
      for (uint32_t i = 0; i < n && complete; ++i) complete = !modes.Running(static_cast<int>(i), k) || (row && row->have[i]);
      if (!complete) continue;
      StepRecord rec;
      if (row != nullptr) {
        rec = std::move(row->rec);
      } else {
        rec.step = k;
        rec.t_s = static_cast<double>(k) * period;
        rec.vehicles.resize(n);
        rec.links.resize(n);
      }
      for (uint32_t i = 0; i < n; ++i) {
        const core::VehicleMode m = modes.Mode(static_cast<int>(i), k);
        if (m == core::VehicleMode::kRunning) continue;
        rec.vehicles[i] = InactiveSample();
        rec.links[i] = VehicleLinks{};
        rec.links[i].mode = static_cast<uint8_t>(m);
      }
      out.push_back(std::move(rec));  // a step of which nothing was logged: nobody controlled at it
      modes.Forget(k + 1);
    }
    return out;
  }
  for (auto& [step, row] : steps) {
    if (std::count(row.have.begin(), row.have.end(), 1) == static_cast<long>(n)) out.push_back(std::move(row.rec));
  }
  return out;
}

}  // namespace swarm::engine
