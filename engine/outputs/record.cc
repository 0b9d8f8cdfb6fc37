#include "engine/outputs/record.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace swarm::engine {

VehicleSample SampleOf(const core::Measurement& own, const core::TrackResult& track, const core::ControlResult& c) {
  VehicleSample v;
  v.p_m = own.p_m;
  v.pd_m = track.desired.p_m;
  v.e_m = track.error.e;
  v.ec_m = c.coupled.e;
  v.s = c.out.s;
  v.tau_mps2 = c.out.tau_mps2;
  v.tau_s_mps2 = c.out.tau_s_mps2;
  v.tau_f_mps2 = c.out.tau_f_mps2;
  v.u_mps2 = c.out.u_mps2;
  v.tau_applied_mps2 = c.tau_applied_mps2;
  return v;
}

VehicleSample InactiveSample() {
  VehicleSample v;
  const core::Vec3 nan = core::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  for (const SignalInfo& s : kSignals) v.*s.field = nan;
  return v;
}

bool IsInactive(const VehicleSample& v) { return std::isnan(v.p_m.x()); }

void WriteCsvHeader(std::ostream& out, int vehicles) {
  out << "t";
  const char* axes[] = {"x", "y", "z"};
  for (int i = 1; i <= vehicles; ++i) {
    for (const SignalInfo& s : kSignals) {
      for (const char* a : axes) out << ',' << s.column << i << '_' << a;
    }
  }
  out << '\n';
}

std::pair<const char*, size_t> FormatCsvRow(const StepRecord& r, uint32_t* offsets) {
  // Shortest round-trip form (std::to_chars): strtod reads back the very
  // same double, in about a third of the bytes and a tenth of the time of
  // printf's %.17g.
  // One buffer per thread, grown once: a row of 100 vehicles is 77 kB, and
  // allocating and zeroing it per row showed in the monitor's profile.
  thread_local std::string line;
  line.resize(std::max(line.size(), r.vehicles.size() * kColumnsPerVehicle * 25 + 32));
  char* const begin = line.data();
  char* p = begin;
  char* const end = line.data() + line.size();
  p = std::to_chars(p, end, r.t_s).ptr;
  for (const VehicleSample& v : r.vehicles) {
    if (offsets != nullptr) *offsets++ = static_cast<uint32_t>(p - begin);
    for (const SignalInfo& s : kSignals) {
      const core::Vec3& x = v.*s.field;
      for (int a = 0; a < 3; ++a) {
        *p++ = ',';
        p = std::to_chars(p, end, x[a]).ptr;  // at most 24 characters
      }
    }
  }
  if (offsets != nullptr) *offsets = static_cast<uint32_t>(p - begin);
  *p++ = '\n';
  return {begin, static_cast<size_t>(p - begin)};
}

void WriteCsvRow(std::ostream& out, const StepRecord& r) {
  const auto [row, size] = FormatCsvRow(r);
  out.write(row, static_cast<std::streamsize>(size));
}

std::pair<uint64_t, uint64_t> CsvIndex::Cells(size_t row, int i) const {
  const uint32_t* o = &offsets_[row * (static_cast<size_t>(n_) + 1) + static_cast<size_t>(i)];
  return {start_[row] + o[0], start_[row] + o[1]};
}

uint32_t* CsvIndex::NextOffsets() {
  offsets_.resize((t_.size() + 1) * (static_cast<size_t>(n_) + 1));
  return &offsets_[t_.size() * (static_cast<size_t>(n_) + 1)];
}

void CsvIndex::AddRow(uint64_t start, double t_s) {
  start_.push_back(start);
  t_.push_back(t_s);
}

std::vector<StepRecord> ReadTimeseriesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,", 0) != 0) throw std::runtime_error(path + ":1: expected the header t,p1_x,...");
  const size_t cols = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  if ((cols - 1) % kColumnsPerVehicle != 0 || cols < 1 + kColumnsPerVehicle) {
    throw std::runtime_error(path + ":1: expected 1 + " + std::to_string(kColumnsPerVehicle) + " n columns, got " +
                             std::to_string(cols));
  }
  const size_t n = (cols - 1) / kColumnsPerVehicle;
  {
    // The very header WriteCsvHeader writes for n vehicles: a file of
    // another signal list (an older version's) is refused, not misread.
    std::ostringstream expected;
    WriteCsvHeader(expected, static_cast<int>(n));
    if (line + "\n" != expected.str()) {
      std::istringstream got(line), want(expected.str());
      std::string g, w;
      size_t k = 0;
      while (std::getline(got, g, ',') && std::getline(want, w, ',') && g == w) ++k;
      throw std::runtime_error(path + ":1: column " + std::to_string(k + 1) + ": expected '" + w.substr(0, w.find('\n')) +
                               "' (this version's signals, docs/output-format.md), got '" + g + "'");
    }
  }
  std::vector<StepRecord> out;
  std::vector<double> v(cols);
  for (long lineno = 2; std::getline(in, line); ++lineno) {
    const char* p = line.c_str();
    for (size_t k = 0; k < cols; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(p, &end);
      if (end == p || (k + 1 < cols && *end != ',') || (k + 1 == cols && *end != '\0')) {
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": column " + std::to_string(k + 1) +
                                 ": expected a number");
      }
      p = end + 1;
    }
    StepRecord r;
    r.step = static_cast<long>(out.size());
    r.t_s = v[0];
    r.vehicles.resize(n);
    for (size_t i = 0; i < n; ++i) {
      for (size_t s = 0; s < kSignalCount; ++s) {
        const size_t c = 1 + i * kColumnsPerVehicle + s * 3;
        SignalOf(r.vehicles[i], s) = core::Vec3(v[c], v[c + 1], v[c + 2]);
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace swarm::engine
