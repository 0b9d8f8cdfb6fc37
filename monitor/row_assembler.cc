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
    case Verdict::kNotControlling: return "not controlling at that step";
  }
  return "refused";
}

RowAssembler::RowAssembler(size_t vehicles, uint64_t last_step, const core::NetworkSpec& net, double period_s)
    : n_(vehicles),
      last_step_(last_step),
      period_(period_s),
      modes_(net, static_cast<int>(vehicles), period_s),
      latest_(vehicles, -1),
      lost_(vehicles),
      lost_now_(vehicles, 0),
      losses_of_(vehicles, 0),
      received_(vehicles, 0),
      missing_(vehicles, 0) {}

bool RowAssembler::Expected(uint64_t step, size_t index) {
  return modes_.Running(static_cast<int>(index), static_cast<long>(step)) && !LostAt(index, step);
}

bool RowAssembler::LostAt(size_t index, uint64_t step) const {
  const auto& m = lost_[index];
  auto it = m.upper_bound(step);
  if (it == m.begin()) return false;
  return std::prev(it)->second;
}

void RowAssembler::SetLost(size_t index, uint64_t step, bool lost) {
  SWARM_ASSERT(index < n_);
  if ((lost_now_[index] != 0) == lost) return;
  lost_now_[index] = lost ? 1 : 0;
  if (lost) {
    // Gone since its last sign of life: the rows after its last telemetry,
    // but not before it was last back (it was expected again from there);
    // the rows already final (learnt late) stay as they are.
    uint64_t gone = std::min<uint64_t>(step, static_cast<uint64_t>(latest_[index] + 1));
    if (!lost_[index].empty()) gone = std::max(gone, lost_[index].rbegin()->first);
    lost_[index][std::max(gone, next_)] = true;
    losses_.push_back({index, gone, -1});
    ++losses_of_[index];
  } else {
    lost_[index][std::max<uint64_t>(step, next_)] = false;
    for (auto it = losses_.rbegin(); it != losses_.rend(); ++it) {
      if (it->index == index && it->back < 0) {
        it->back = static_cast<long>(step);
        break;
      }
    }
  }
}

void RowAssembler::PlantSays(size_t index, uint64_t step, bool lost, uint64_t losses) {
  SWARM_ASSERT(index < n_);
  // The losses the plant counted that this has not seen begin (all of them
  // but the one still open if it says lost): each one ended by `step`.
  const uint64_t open = lost ? 1 : 0;
  if (lost_now_[index] != 0 && losses > losses_of_[index]) SetLost(index, step, false);  // the one seen ended
  while (losses > losses_of_[index] + open) {
    SetLost(index, step, true);
    SetLost(index, step, false);
  }
  SetLost(index, step, lost);
}

bool RowAssembler::Has(uint64_t step, size_t index) const {
  const auto it = rows_.find(step);
  return it != rows_.end() && it->second.have[index];
}

RowAssembler::Verdict RowAssembler::Offer(size_t index, uint32_t id, uint64_t step, bool finite, double t_s,
                                          const engine::VehicleSample& v, const engine::VehicleLinks& links) {
  SWARM_ASSERT(index < n_);
  if (id != index + 1) return Verdict::kUnknownId;
  if (!finite) return Verdict::kNotFinite;
  if (step < next_) return Verdict::kStale;
  if (step > last_step_) return Verdict::kBeyondHorizon;
  if (Has(step, index)) return Verdict::kDuplicate;
  if (!Expected(step, index)) return Verdict::kNotControlling;
  Row& row = rows_[step];
  if (row.have.empty()) {
    row.have.assign(n_, 0);
    row.rec.vehicles.resize(n_);
    row.rec.links.resize(n_);
    row.rec.step = static_cast<long>(step);
  }
  ++received_[index];
  latest_[index] = std::max(latest_[index], static_cast<long>(step));
  row.have[index] = 1;
  ++row.count;
  row.rec.t_s = t_s;
  row.rec.vehicles[index] = v;
  row.rec.links[index] = links;
  row.rec.links[index].mode = 0;
  return Verdict::kAccepted;
}

std::vector<engine::StepRecord> RowAssembler::TakeFinal() {
  std::vector<engine::StepRecord> out;
  std::vector<char> expected(n_);
  while (next_ <= last_step_) {
    const uint64_t k = next_;
    size_t count = 0;
    for (size_t i = 0; i < n_; ++i) count += (expected[i] = Expected(k, i) ? 1 : 0);
    const auto it = rows_.find(k);
    const Row* row = it == rows_.end() ? nullptr : &it->second;
    bool final_row = true;
    for (size_t i = 0; i < n_ && final_row; ++i) {
      final_row = !expected[i] || (row != nullptr && row->have[i]) ||
                  (latest_[i] >= 0 && static_cast<uint64_t>(latest_[i]) > k);
    }
    if (!final_row) break;
    if ((row != nullptr ? row->count : 0) == count) {
      // Complete: the vehicles that do not control at k are inactive samples.
      engine::StepRecord rec;
      if (row != nullptr) {
        rec = std::move(it->second.rec);
      } else {
        rec.step = static_cast<long>(k);
        rec.t_s = static_cast<double>(k) * period_;  // as the plant's clock: nobody sent one
        rec.vehicles.resize(n_);
        rec.links.resize(n_);
      }
      for (size_t i = 0; i < n_; ++i) {
        if (expected[i]) continue;
        rec.vehicles[i] = engine::InactiveSample();
        rec.links[i] = engine::VehicleLinks{};
        rec.links[i].mode = LostAt(i, k) ? static_cast<uint8_t>(core::VehicleMode::kLost)
                                         : static_cast<uint8_t>(modes_.Mode(static_cast<int>(i), static_cast<long>(k)));
      }
      out.push_back(std::move(rec));
    } else {
      for (size_t i = 0; i < n_; ++i) missing_[i] += expected[i] && !(row != nullptr && row->have[i]) ? 1 : 0;
      ++incomplete_;
    }
    if (row != nullptr) rows_.erase(it);
    ++next_;
    modes_.Forget(static_cast<long>(next_));
  }
  return out;
}

}  // namespace swarm::monitor
