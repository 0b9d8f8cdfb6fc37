// runtime::ParseOptions / ParseIdList: the agent's --id LIST and its test hook.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/process.h"

namespace swarm::runtime {
namespace {

Options Parse(std::vector<std::string> args) {
  args.insert(args.begin(), "swarm_agent");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return ParseOptions(static_cast<int>(argv.size()), argv.data(), "usage", /*wants_id=*/true, /*wants_out=*/false);
}

TEST(IdListTest, OneIdRangesAndLists) {
  EXPECT_EQ(ParseIdList("--id", "3"), (std::vector<uint32_t>{3}));
  EXPECT_EQ(ParseIdList("--id", "1-5"), (std::vector<uint32_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(ParseIdList("--id", "1,4,7-9"), (std::vector<uint32_t>{1, 4, 7, 8, 9}));
}

TEST(IdListTest, RejectsMalformedDescendingRepeatedAndZero) {
  for (const char* bad : {"", "0", "a", "1-", "-3", "5-2", "1,1", "3,2", "1,,2", "2.5", "1-3,3"}) {
    EXPECT_THROW(ParseIdList("--id", bad), BadUsage) << bad;
  }
}

TEST(OptionsTest, AgentIdsAndTheNanHook) {
  Options o = Parse({"--id", "2-4", "s.pbtxt"});
  EXPECT_EQ(o.ids, (std::vector<uint32_t>{2, 3, 4}));
  EXPECT_EQ(o.inject_nan_step, -1);
  o = Parse({"--id=7", "--inject-nan-at", "3:120", "s.pbtxt"});
  EXPECT_EQ(o.ids, (std::vector<uint32_t>{7}));
  EXPECT_EQ(o.inject_nan_id, 3u);
  EXPECT_EQ(o.inject_nan_step, 120);
  o = Parse({"--id", "1", "--inject-nan-at=15", "s.pbtxt"});
  EXPECT_EQ(o.inject_nan_id, 0u);  // every agent of the process
  EXPECT_EQ(o.inject_nan_step, 15);
  EXPECT_THROW(Parse({"--id", "1", "--inject-nan-at", "1-2:5", "s.pbtxt"}), BadUsage);
  EXPECT_THROW(Parse({"--id", "1", "--inject-nan-at", "-4", "s.pbtxt"}), BadUsage);
  EXPECT_THROW(Parse({"s.pbtxt"}), BadUsage);  // no --id
}

}  // namespace
}  // namespace swarm::runtime
