#include "engine/outputs/output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/bounds.h"

namespace swarm::engine {

void MakeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
}

void MakeRunDirectories(const std::string& out, const std::string& path) {
  try {
    MakeDirectories(path);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--out " + out + ": " + e.what());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << contents;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + ": " + ec.message());
}

TimeseriesWriter::TimeseriesWriter(const std::string& dir, int vehicles, size_t max_index_bytes)
    : tmp_(dir + "/timeseries.csv.partial"), final_(dir + "/timeseries.csv"), max_index_bytes_(max_index_bytes) {
  MakeRunDirectories(dir, dir);
  out_.open(tmp_);
  if (!out_) throw std::invalid_argument("--out " + dir + ": " + CannotWrite(tmp_, out_));
  WriteCsvHeader(out_, vehicles);
  const std::streamoff header = out_.tellp();
  // Offsets within a row are 32 bits (a row is at most 25 bytes a cell).
  const uint64_t row_bytes = static_cast<uint64_t>(vehicles) * kColumnsPerVehicle * 25 + 32;
  if (header > 0 && row_bytes <= UINT32_MAX) {
    index_ = CsvIndex(vehicles);
    indexed_ = true;
  }
}

void TimeseriesWriter::Write(const StepRecord& r) {
  if (!indexed_ || static_cast<int>(r.vehicles.size()) != index_.vehicles()) {
    indexed_ = false;
    WriteCsvRow(out_, r);
    return;
  }
  const std::streamoff start = out_.tellp();  // bytes written so far, its buffer's included
  const auto [row, size] = FormatCsvRow(r, index_.NextOffsets());
  out_.write(row, static_cast<std::streamsize>(size));
  index_.AddRow(static_cast<uint64_t>(start), r.t_s);
  if (start < 0 || index_.bytes() > max_index_bytes_) {
    // A failed stream (the run fails at Close), or a very long run at every
    // row: the report reads rows whole instead.
    indexed_ = false;
    index_ = CsvIndex();
  }
}

void TimeseriesWriter::Close() {
  if (closed_) return;
  closed_ = true;
  out_.close();
  if (!out_) throw std::runtime_error(CannotWrite(tmp_, out_));
}

void TimeseriesWriter::Commit() {
  Close();
  std::error_code ec;
  std::filesystem::rename(tmp_, final_, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp_ + ": " + ec.message());
  done_ = true;
}

void TimeseriesWriter::Abort() {
  if (done_) return;
  if (!closed_) out_.close();
  closed_ = true;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
  done_ = true;
}

TimeseriesWriter::~TimeseriesWriter() { Abort(); }

Json SummaryHeader(const LoadedScenario& ls, const std::string& mode) {
  const core::Scenario& s = ls.scenario;
  Json o;
  o["software"] = {{"name", "swarm"}, {"version", SWARM_VERSION}};
  o["mode"] = mode;
  o["scenario"] = {{"name", s.name},
                   {"file", ls.path},
                   {"fnv1a64", ls.hash},
                   {"vehicles", s.vehicles.size()},
                   {"physics_step_s", s.timing.physics_step_s},
                   {"control_period_s", s.timing.control_period_s},
                   {"horizon_s", s.timing.horizon_s}};
  const core::ControllerSpec& c = s.controller;
  Json controller = {{"type", core::ControllerName(c.type)}};
  switch (c.type) {
    case core::ControllerType::kLpfSmc:
      controller["kp"] = c.kp;
      controller["kd"] = c.kd;
      controller["eta"] = c.eta_lpf;
      controller["zeta"] = s.vehicles.front().zeta;
      break;
    case core::ControllerType::kPd:
      controller["kp"] = c.kp;
      controller["kd"] = c.kd;
      break;
    case core::ControllerType::kSmc:
      controller["slope"] = c.smc_slope;
      controller["eta"] = c.smc_eta;
      break;
    case core::ControllerType::kSatSmc:
      controller["slope"] = c.sat_slope;
      controller["eta"] = c.sat_eta;
      controller["boundary_layer"] = c.sat_boundary;
      break;
    case core::ControllerType::kSuperTwisting:
    case core::ControllerType::kImplicitSuperTwisting:
      controller["slope"] = c.sta_slope;
      controller["k1"] = c.sta_k1;
      controller["k2"] = c.sta_k2;
      break;
  }
  o["controller"] = controller;
  return o;
}

SummaryOptions RunResults::WithScenario(const SummaryOptions& options, const LoadedScenario& s) {
  SummaryOptions o = options;
  o.network = &s.scenario.network;
  o.leader_max_age_steps = s.scenario.network.leader_max_age_steps;
  o.graph = s.scenario.graph.get();
  return o;
}

RunResults::RunResults(const std::string& dir, const LoadedScenario& s, const SummaryOptions& options)
    : dir_(dir),
      every_(std::max(1L, options.csv_every)),
      // t = k * period at step k, as the engine's and the plant's clocks.
      sum_(s.scenario.vehicles.size(), s.scenario.timing.control_period_s,
           static_cast<double>(s.scenario.timing.control_steps()) * s.scenario.timing.control_period_s, GraphEdges(s.scenario),
           WithScenario(options, s)),
      csv_(dir, static_cast<int>(s.scenario.vehicles.size())) {}

void RunResults::Add(const StepRecord& r) {
  sum_.Add(r);
  // timeseries.csv: every every_-th step and the last one (Finish).
  if (r.step % every_ == 0) {
    csv_.Write(r);
    last_pending_ = false;
  } else {
    last_ = r;
    last_pending_ = true;
  }
}

namespace {
// timeseries.csv closed (a failed write throws here, before any other file
// is written), summary.json and network.csv, then timeseries.csv renamed
// into place: a run whose CSV is not whole leaves no summary.json either.
void WriteSummaryFiles(const std::string& dir, const Summary& sum, const Json& header, long every, TimeseriesWriter* csv) {
  csv->Close();
  Json h = header;
  h["timeseries_every"] = every;  // timeseries.csv's rows: every N-th step and the last
  WriteFileAtomically(dir + "/summary.json", SummaryJson(sum, h));
  if (sum.network.impaired) WriteFileAtomically(dir + "/network.csv", NetworkCsv(sum.network));
  csv->Commit();
}
}  // namespace

Summary RunResults::Finish(const Json& header) {
  if (last_pending_) csv_.Write(last_);
  last_pending_ = false;
  const Summary sum = sum_.Finish();
  WriteSummaryFiles(dir_, sum, header, every_, &csv_);
  return sum;
}

Summary WriteRunResults(const std::string& dir, const LoadedScenario& s, const std::vector<StepRecord>& records,
                        const SummaryOptions& options, const Json& header) {
  const SummaryOptions o = RunResults::WithScenario(options, s);
  const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario), o);
  TimeseriesWriter csv(dir, static_cast<int>(s.scenario.vehicles.size()));
  const long every = std::max(1L, o.csv_every);
  for (size_t k = 0; k < records.size(); ++k) {
    if (records[k].step % every == 0 || k + 1 == records.size()) csv.Write(records[k]);
  }
  WriteSummaryFiles(dir, sum, header, every, &csv);
  return sum;
}

}  // namespace swarm::engine
