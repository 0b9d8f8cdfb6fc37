#include "monitor/row_assembler.h"

#include <algorithm>

#include "core/types.h"

namespace swarm::monitor {

const char* RowAssembler::Why(Verdict v) {
  switch (v) {
    case Verdict::kAccepted: return nullptr;
    case Verdict::kUnknownId: return "unknown id";
    case Verdict::kNotFinite: return "not finite";
    case Verdict::kStale: return "stale";
    case Verdict::kBeyondHorizon: return "beyond the horizon";
    case Verdict::kDuplicate: return "duplicate";
  }
  return "refused";
}

RowAssembler::RowAssembler(size_t vehicles, uint64_t last_step)
    : n_(vehicles), last_step_(last_step), latest_(vehicles, -1), received_(vehicles, 0), missing_(vehicles, 0) {}

bool RowAssembler::Has(uint64_t step, size_t index) const {
  const auto it = rows_.find(step);
  return it != rows_.end() && it->second.have[index];
}

RowAssembler::Verdict RowAssembler::Offer(size_t index, uint32_t id, uint64_t step, bool finite, double t_s,
                                          const engine::VehicleSample& v) {
  SWARM_ASSERT(index < n_);
  if (id != index + 1) return Verdict::kUnknownId;
  if (!finite) return Verdict::kNotFinite;
  if (step < next_) return Verdict::kStale;
  if (step > last_step_) return Verdict::kBeyondHorizon;
  if (Has(step, index)) return Verdict::kDuplicate;
  Row& row = rows_[step];
  if (row.have.empty()) {
    row.have.assign(n_, 0);
    row.rec.vehicles.resize(n_);
    row.rec.step = static_cast<long>(step);
  }
  ++received_[index];
  latest_[index] = std::max(latest_[index], static_cast<long>(step));
  row.have[index] = 1;
  ++row.count;
  row.rec.t_s = t_s;
  row.rec.vehicles[index] = v;
  return Verdict::kAccepted;
}

std::vector<engine::StepRecord> RowAssembler::TakeFinal() {
  std::vector<engine::StepRecord> out;
  for (;;) {
    auto it = rows_.begin();
    if (it == rows_.end()) return out;
    bool final_row = true;
    for (size_t i = 0; i < n_ && final_row; ++i) {
      final_row = it->second.have[i] || (latest_[i] >= 0 && static_cast<uint64_t>(latest_[i]) > it->first);
    }
    if (!final_row) return out;
    incomplete_ += it->first - next_;  // steps of which nothing arrived at all
    for (size_t i = 0; i < n_; ++i) missing_[i] += it->first - next_;
    if (it->second.count == n_) {
      out.push_back(std::move(it->second.rec));
    } else {
      for (size_t i = 0; i < n_; ++i) missing_[i] += it->second.have[i] ? 0 : 1;
      ++incomplete_;
    }
    next_ = it->first + 1;
    rows_.erase(it);
  }
}

}  // namespace swarm::monitor
