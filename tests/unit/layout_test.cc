// runtime/layout.h: vehicle ids written as ranges, for --id (IdRanges) and
// for messages (IdsInProse: a lost host of 500 controllers is one range).
#include "runtime/layout.h"

#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <string>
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

TEST(LayoutTest, NamesSeveralForAGroupOfControllersOrAList) {
  // The names AgentGroupNames gives a process of several controllers, and
  // lists of names, take the plural; one process of one controller, the
  // plant or one named process do not.
  const Layout l = Layout::Parse("--layout", "1-3/4", 4);
  const std::map<uint32_t, std::string> names = AgentGroupNames(l);
  ASSERT_EQ(names.size(), 1u);
  EXPECT_EQ(names.at(1), "agents 1-3");
  EXPECT_TRUE(NamesSeveral(names.at(1)));
  EXPECT_TRUE(NamesSeveral("the plant, the monitor"));
  EXPECT_TRUE(NamesSeveral("agent 3, agents 5-9"));
  EXPECT_FALSE(NamesSeveral("agent 4"));
  EXPECT_FALSE(NamesSeveral("the plant"));
  EXPECT_FALSE(NamesSeveral(""));
}

}  // namespace
}  // namespace swarm::runtime
