// StepMap<T>: what a controller has received for its coming steps, keyed by
// step (StepAssembler's own states, leader states, each neighbour's errors,
// its own positions). Samples come in step order or nearly, a few steps
// ahead at most in lockstep, and go in step order: a sorted vector whose
// front is dropped by moving an index, and which keeps its room, so a
// sample costs no allocation (a std::map allocated and freed a node per
// sample and scattered a controller's state over the heap: some fifteen
// nodes per controller and step).
//
// References and pointers into it stay valid until the next insertion or
// erasure.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.h"

namespace swarm::agents {

template <class T>
class StepMap {
 public:
  using Entry = std::pair<uint64_t, T>;

  bool empty() const { return head_ == entries_.size(); }
  // A hint to the memory (no effect): the lowest entries are read next.
  void Prefetch() const {
    if (head_ < entries_.size()) core::PrefetchBytes(entries_.data() + head_, sizeof(Entry));
  }
  size_t size() const { return entries_.size() - head_; }
  bool contains(uint64_t step) const { return find(step) != nullptr; }

  T* find(uint64_t step) {
    const auto it = LowerBound(step);
    return it != entries_.end() && it->first == step ? &it->second : nullptr;
  }
  const T* find(uint64_t step) const { return const_cast<StepMap*>(this)->find(step); }

  // The entry of the lowest step, or null when empty.
  Entry* front() { return empty() ? nullptr : &entries_[head_]; }

  // Inserts `value` at `step` unless the step has one: false then. `value`
  // is taken by value, so it may be a copy of one of this map's entries.
  bool emplace(uint64_t step, T value) {
    const auto it = LowerBound(step);
    if (it != entries_.end() && it->first == step) return false;
    entries_.insert(it, Entry{step, std::move(value)});
    return true;
  }
  // Sets the value at `step`, inserting it if needed.
  void set(uint64_t step, T value) {
    if (T* v = find(step)) {
      *v = std::move(value);
    } else {
      emplace(step, std::move(value));
    }
  }

  // Erases the entry of `step` if there is one.
  void erase(uint64_t step) {
    const auto it = LowerBound(step);
    if (it == entries_.end() || it->first != step) return;
    if (it == entries_.begin() + static_cast<long>(head_)) {
      ++head_;
      Compact();
    } else {
      entries_.erase(it);
    }
  }
  // Erases every entry of a step below `step`.
  void erase_before(uint64_t step) {
    head_ = static_cast<size_t>(LowerBound(step) - entries_.begin());
    Compact();
  }
  void clear() {
    entries_.clear();
    head_ = 0;
  }

 private:
  typename std::vector<Entry>::iterator LowerBound(uint64_t step) {
    return std::lower_bound(entries_.begin() + static_cast<long>(head_), entries_.end(), step,
                            [](const Entry& e, uint64_t s) { return e.first < s; });
  }
  // The dropped front is removed in bulk once it is as long as the rest:
  // each entry moves at most once (as core::Inbox does).
  void Compact() {
    if (head_ == entries_.size()) {
      entries_.clear();
      head_ = 0;
    } else if (2 * head_ >= entries_.size()) {
      entries_.erase(entries_.begin(), entries_.begin() + static_cast<long>(head_));
      head_ = 0;
    }
  }

  std::vector<Entry> entries_;  // sorted by step; [0, head_) are erased
  size_t head_ = 0;
};

}  // namespace swarm::agents
