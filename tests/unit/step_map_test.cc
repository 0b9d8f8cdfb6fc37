// agents::StepMap: a step-keyed map over a sorted vector, checked against
// std::map over random sequences of the operations StepAssembler uses
// (in order, out of order, erase at the front and in the middle, erase
// below a step), plus the cases a controller meets: a copy of its own entry,
// a full drain that keeps the room.
#include "agents/step_map.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace swarm::agents {
namespace {

void ExpectSame(StepMap<int>& m, const std::map<uint64_t, int>& ref, uint64_t max_step) {
  ASSERT_EQ(m.size(), ref.size());
  ASSERT_EQ(m.empty(), ref.empty());
  for (uint64_t s = 0; s <= max_step; ++s) {
    const auto it = ref.find(s);
    const int* v = m.find(s);
    ASSERT_EQ(v != nullptr, it != ref.end()) << "step " << s;
    if (v != nullptr) {
      ASSERT_EQ(*v, it->second) << "step " << s;
    }
  }
  if (ref.empty()) {
    EXPECT_EQ(m.front(), nullptr);
  } else {
    ASSERT_NE(m.front(), nullptr);
    EXPECT_EQ(m.front()->first, ref.begin()->first);
    EXPECT_EQ(m.front()->second, ref.begin()->second);
  }
}

TEST(StepMapTest, MatchesStdMapOverRandomOperations) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 20; ++round) {
    StepMap<int> m;
    std::map<uint64_t, int> ref;
    uint64_t base = 0;  // steps come near a moving front, as in a run
    for (int op = 0; op < 2000; ++op) {
      const uint64_t s = base + rng() % 6;
      const int v = static_cast<int>(rng() % 1000);
      switch (rng() % 5) {
        case 0:
        case 1: {
          const bool inserted = ref.emplace(s, v).second;
          ASSERT_EQ(m.emplace(s, v), inserted);
          break;
        }
        case 2:
          ref[s] = v;
          m.set(s, v);
          break;
        case 3:
          ref.erase(s);
          m.erase(s);
          break;
        case 4:
          ref.erase(ref.begin(), ref.lower_bound(s));
          m.erase_before(s);
          base += rng() % 3;
          break;
      }
      ExpectSame(m, ref, base + 8);
    }
  }
}

TEST(StepMapTest, FrontErasesInStepOrderAndAnEntryCanBeCopiedIntoItself) {
  StepMap<int> m;
  EXPECT_TRUE(m.emplace(5, 50));
  EXPECT_TRUE(m.emplace(3, 30));  // out of order
  EXPECT_FALSE(m.emplace(5, 51));  // a duplicate keeps the first
  EXPECT_EQ(*m.find(5), 50);
  // A copy of an entry of the same map (StepAssembler::SkipTo does this),
  // with the insertion free to move the vector.
  for (uint64_t s = 6; s < 100; ++s) EXPECT_TRUE(m.emplace(s, *m.find(5)));
  EXPECT_EQ(*m.find(99), 50);
  std::vector<uint64_t> order;
  while (auto* e = m.front()) {
    order.push_back(e->first);
    m.erase(e->first);
  }
  ASSERT_EQ(order.size(), 96u);
  EXPECT_EQ(order.front(), 3u);
  EXPECT_EQ(order[1], 5u);
  EXPECT_EQ(order.back(), 99u);
  EXPECT_TRUE(m.empty());
  m.erase(3);  // nothing there: no effect
  EXPECT_TRUE(m.emplace(3, 1));  // usable again after a full drain
  m.clear();
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.find(3), nullptr);
}

}  // namespace
}  // namespace swarm::agents
