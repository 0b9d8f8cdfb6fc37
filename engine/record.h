// One control step of a run, as logged by the in-process engine and by the
// DDS monitor, and the writers of timeseries.csv (docs/output-format.md).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/types.h"

namespace swarm::engine {

struct VehicleSample {
  core::Vec3 p, pd, e, ec, s, tau, tau_s, tau_f, u;
};

struct StepRecord {
  long step = 0;
  double t_s = 0.0;
  std::vector<VehicleSample> vehicles;
};

// Signal names in column order, as in "<signal><i>_<axis>".
const std::vector<std::string>& SignalNames();
const core::Vec3& SignalOf(const VehicleSample& v, size_t signal);

void WriteCsvHeader(std::ostream& out, int vehicles);
void WriteCsvRow(std::ostream& out, const StepRecord& r);

}  // namespace swarm::engine
