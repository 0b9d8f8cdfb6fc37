// One control step of a run, as logged by the in-process engine and by the
// DDS monitor, and the writers of timeseries.csv (docs/output-format.md).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "core/agent.h"
#include "core/types.h"
#include "engine/outputs/signals.h"

namespace swarm::engine {

// One vehicle at one control step: the signals of engine/outputs/signals.h.
struct VehicleSample {
#define SWARM_SIGNAL_MEMBER(member, column, unit, meaning) core::Vec3 member = core::Vec3::Zero();
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_MEMBER)
#undef SWARM_SIGNAL_MEMBER
};

// The signals by position, in column order: SignalId::e_m is e.
enum class SignalId : size_t {
#define SWARM_SIGNAL_ID(member, column, unit, meaning) member,
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_ID)
#undef SWARM_SIGNAL_ID
};

struct SignalInfo {
  const char* member;   // field name in VehicleSample, Telemetry (IDL) and runlog.Telemetry
  const char* column;   // name in timeseries.csv: "<column><i>_<axis>"
  const char* unit;
  const char* meaning;
  core::Vec3 VehicleSample::*field;
};

inline constexpr SignalInfo kSignals[] = {
#define SWARM_SIGNAL_INFO(member, column, unit, meaning) {#member, column, unit, meaning, &VehicleSample::member},
    SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_INFO)
#undef SWARM_SIGNAL_INFO
};
inline constexpr size_t kSignalCount = sizeof kSignals / sizeof kSignals[0];
inline constexpr size_t kColumnsPerVehicle = 3 * kSignalCount;  // x, y, z of each signal

inline const core::Vec3& SignalOf(const VehicleSample& v, size_t k) { return v.*kSignals[k].field; }
inline core::Vec3& SignalOf(VehicleSample& v, size_t k) { return v.*kSignals[k].field; }
inline constexpr size_t Index(SignalId id) { return static_cast<size_t>(id); }

// The sample of one vehicle's control step, as the engine and the agent
// processes record it.
VehicleSample SampleOf(const core::Measurement& own, const core::TrackResult& track, const core::ControlResult& c);

// A sample of a vehicle that does not control at its step (failed, frozen,
// no leader yet): every signal NaN (docs/network.md).
VehicleSample InactiveSample();
bool IsInactive(const VehicleSample& v);

// One vehicle's links at one control step (core/network.h).
struct VehicleLinks {
  uint8_t mode = 0;               // core::VehicleMode: 0 running, 1 failed, 2 frozen, 3 no leader yet, 4 lost (real time)
  std::vector<uint32_t> dropped;  // running: ids of the neighbours whose edge is dropped
  int64_t leader_age_steps = -1;  // running: steps since the leader state in use was sent
  uint64_t delivered = 0, lost = 0, late = 0;  // running: incoming messages so far, leader's included
};

struct StepRecord {
  long step = 0;
  double t_s = 0.0;
  std::vector<VehicleSample> vehicles;
  std::vector<VehicleLinks> links;  // per vehicle
};

// Where the rows of a timeseries.csv and each vehicle's cells in them lie,
// noted as TimeseriesWriter writes them: a report that lacks a vehicle's
// curves reads just its cells back (a few hundred bytes a row), not every row
// whole (for 100 vehicles at every step, 550 MB that the kernel copied at the
// end of the run: a fifth of the monitor's CPU, docs/benchmarks.md). It costs
// 4 bytes per vehicle and row, and 16 per row (under 1% of the CSV: a
// vehicle's cells are some 550 bytes a row).
class CsvIndex {
 public:
  explicit CsvIndex(int vehicles = 0) : n_(vehicles) {}
  int vehicles() const { return n_; }
  size_t rows() const { return t_.size(); }
  double t(size_t row) const { return t_[row]; }  // its first cell, as written
  // The bytes [first, last) of vehicle index i's cells in `row`: from the
  // comma before its first cell to the end of its last one.
  std::pair<uint64_t, uint64_t> Cells(size_t row, int i) const;
  // For the writer: room for one row's n + 1 offsets (vehicle i's comma,
  // then the newline, from the row's start), filled by FormatCsvRow; then
  // AddRow with where the row starts in the file.
  uint32_t* NextOffsets();
  void AddRow(uint64_t start, double t_s);
  size_t bytes() const {  // held, capacity included
    return offsets_.capacity() * sizeof(uint32_t) + t_.capacity() * sizeof(double) + start_.capacity() * sizeof(uint64_t);
  }

 private:
  int n_;
  std::vector<double> t_;
  std::vector<uint64_t> start_;    // per row: its first byte in the file
  std::vector<uint32_t> offsets_;  // n_ + 1 per row
};

void WriteCsvHeader(std::ostream& out, int vehicles);
void WriteCsvRow(std::ostream& out, const StepRecord& r);
// The row WriteCsvRow writes, in a buffer of this thread (valid until its
// next call); if `offsets` is not null, it gets where each vehicle's cells
// and the newline begin in the row (r.vehicles.size() + 1 entries).
std::pair<const char*, size_t> FormatCsvRow(const StepRecord& r, uint32_t* offsets = nullptr);

// Reads a timeseries.csv written by WriteCsvRow. Throws std::runtime_error
// naming the file and line on malformed input.
std::vector<StepRecord> ReadTimeseriesCsv(const std::string& path);

}  // namespace swarm::engine
