// The monitor's rows: every vehicle's telemetry of one step, assembled from
// records that arrive in batches, per vehicle in step order but vehicles in
// any order. Pure logic (engine records only; no DDS, no clock, no lock):
// MonitorApp feeds it under its own lock and logs what it refuses.
//
// A row waits only for the vehicles that control at its step
// (core::FleetModes: the scenario's faults and leader links); the others'
// samples are InactiveSample() and their links say their mode.
//
// A record is refused when its id is not its topic's vehicle, it is not
// finite, its step is before the next row to finish (stale) or beyond the
// horizon, its vehicle does not control at that step, or the row already
// has that vehicle (duplicate). A row is final when it is complete, or when
// every vehicle it lacks has already sent a later step (agents work their
// steps in order, so it can never complete: real time skips steps; lockstep
// never does). Final rows come out in step order: complete ones as records
// for timeseries.csv, the others counted as incomplete, as are steps of
// which nothing arrived at all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "core/network.h"
#include "engine/outputs/record.h"

namespace swarm::monitor {

class RowAssembler {
 public:
  enum class Verdict { kAccepted, kUnknownId, kNotFinite, kStale, kBeyondHorizon, kDuplicate, kNotControlling };
  // The run log's word for a refused record ("unknown id", "not finite", ...); null if accepted.
  static const char* Why(Verdict v);

  // `net` (the scenario's) must outlive this.
  RowAssembler(size_t vehicles, uint64_t last_step, const core::NetworkSpec& net, double period_s);

  // Vehicle `index`'s telemetry record: its id (1-based), step, time, values, links.
  Verdict Offer(size_t index, uint32_t id, uint64_t step, bool finite, double t_s, const engine::VehicleSample& v,
                const engine::VehicleLinks& links = {});

  // The rows that became final since the last call, complete ones only, in
  // step order (incomplete ones are counted, not returned).
  std::vector<engine::StepRecord> TakeFinal();

  uint64_t next() const { return next_; }  // the next step to finish
  bool done() const { return next_ > last_step_; }
  uint64_t incomplete() const { return incomplete_; }
  uint64_t received(size_t index) const { return received_[index]; }
  uint64_t missing(size_t index) const { return missing_[index]; }  // steps without this vehicle
  bool Has(uint64_t step, size_t index) const;
  bool Expected(uint64_t step, size_t index);  // it controls at that step (and is not lost)
  // Real time: the plant's state of vehicle `index` at `step`: its lost flag and how
  // many times it has counted the vehicle lost so far. A loss that began
  // and ended between two states (an agent restarted within a step of the
  // plant's loss limit) shows only in the count: it is a loss from the
  // vehicle's last telemetry on, back at `step`. Calls in step order per vehicle.
  void PlantSays(size_t index, uint64_t step, bool lost, uint64_t losses);
  struct Loss {
    size_t index;
    uint64_t from;   // first step without it
    long back = -1;  // step it is back from, -1: never
  };
  const std::vector<Loss>& losses() const { return losses_; }

 private:
  struct Row {
    engine::StepRecord rec;
    std::vector<char> have;
    size_t count = 0;
  };
  size_t n_;
  uint64_t last_step_;
  double period_;
  core::FleetModes modes_;
  uint64_t next_ = 0;
  uint64_t incomplete_ = 0;
  std::map<uint64_t, Row> rows_;
  std::vector<long> latest_;  // newest step received per vehicle, -1: none
  std::vector<std::map<uint64_t, bool>> lost_;  // per vehicle: lost from step (true) / back from step (false)
  std::vector<char> lost_now_;
  std::vector<uint64_t> losses_of_;  // per vehicle: losses recorded
  std::vector<Loss> losses_;
  bool LostAt(size_t index, uint64_t step) const;
  // Lost: not expected from its last telemetry on (not before it was last
  // back); back: expected again from `step`.
  void SetLost(size_t index, uint64_t step, bool lost);
  std::vector<uint64_t> received_, missing_;
};

}  // namespace swarm::monitor
