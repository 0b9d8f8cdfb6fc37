// runtime/layout.h: vehicle ids written as ranges, for --id (IdRanges) and
// for messages (IdsInProse: a lost host of 500 controllers is one range).
#include "runtime/layout.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace swarm::runtime {
namespace {

TEST(LayoutTest, IdsInProseGiveThreeOrMoreInARowAsARange) {
  EXPECT_EQ(IdsInProse({}), "");
  EXPECT_EQ(IdsInProse({3}), "3");
  EXPECT_EQ(IdsInProse({3, 4}), "3, 4");
  EXPECT_EQ(IdsInProse({3, 4, 5}), "3-5");
  EXPECT_EQ(IdsInProse({1, 3, 4, 5, 9, 10, 12}), "1, 3-5, 9, 10, 12");
  std::vector<uint32_t> host(500);
  std::iota(host.begin(), host.end(), 501u);
  EXPECT_EQ(IdsInProse(host), "501-1000");
}

TEST(LayoutTest, IdRangesGiveTheFormIdTakes) {
  EXPECT_EQ(IdRanges({3}), "3");
  EXPECT_EQ(IdRanges({3, 4}), "3-4");
  EXPECT_EQ(IdRanges({1, 3, 4, 5, 9}), "1,3-5,9");
}

}  // namespace
}  // namespace swarm::runtime
