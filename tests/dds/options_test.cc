// runtime::ParseOptions / ParseIdList: the agent's --id LIST and its test hook.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/process.h"

namespace swarm::runtime {
namespace {

Options Parse(std::vector<std::string> args, bool with_run_id = true) {
  if (with_run_id) args.insert(args.begin(), {"--run-id", "test-run"});
  args.insert(args.begin(), "swarm_agent");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return ParseOptions(static_cast<int>(argv.size()), argv.data(), "swarm_agent", "test", /*wants_id=*/true, /*wants_out=*/false);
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

TEST(OptionsTest, EveryProcessNeedsAValidRunId) {
  EXPECT_EQ(Parse({"--id", "1", "s.pbtxt"}).run_id, "test-run");
  EXPECT_THROW(Parse({"--id", "1", "s.pbtxt"}, /*with_run_id=*/false), BadUsage);
  for (const char* bad : {"", "a b", "x/y", "r;rm", "\xc3\xa9"}) {
    EXPECT_THROW(Parse({"--id", "1", "--run-id", bad, "s.pbtxt"}, false), BadUsage) << bad;
  }
  EXPECT_THROW(Parse({"--id", "1", "--run-id", std::string(65, 'a'), "s.pbtxt"}, false), BadUsage);
  EXPECT_EQ(Parse({"--id", "1", "--run-id=A.b_c-9", "s.pbtxt"}, false).run_id, "A.b_c-9");
  // Two new ids differ, and each is a valid id.
  const std::string a = engine::NewRunId(), b = engine::NewRunId();
  EXPECT_NE(a, b);
  EXPECT_EQ(CheckRunId("x", a), a);
  EXPECT_EQ(RunPartition("r1"), "swarm.run.r1");
}

TEST(OptionsTest, NumericFlagsAreCheckedAgainstTheirRanges) {
  struct Case {
    std::vector<std::string> args;
    bool ok;
  };
  const std::vector<Case> cases = {
      {{"--realtime"}, true},           {{"--realtime=2"}, true},          {{"--realtime=0.001"}, true},
      {{"--realtime=0"}, false},        {{"--realtime=-1"}, false},        {{"--realtime=abc"}, false},
      {{"--realtime=1e9"}, false},      {{"--realtime=nan"}, false},       {{"--realtime=inf"}, false},
      {{"--step-timeout", "5"}, true},  {{"--step-timeout", "0"}, false},  {{"--step-timeout", "-3"}, false},
      {{"--step-timeout", "1e9"}, false}, {{"--startup-timeout=0.05"}, false}, {{"--startup-timeout=x"}, false},
      {{"--domain", "0"}, true},        {{"--domain", "232"}, true},       {{"--domain", "233"}, false},
      {{"--domain", "-1"}, false},      {{"--domain", "1.5"}, false},      {{"--domain", "abc"}, false},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--id", "1", "s.pbtxt"});
    if (c.ok) {
      EXPECT_NO_THROW(Parse(args)) << c.args[0] << " " << (c.args.size() > 1 ? c.args[1] : "");
    } else {
      EXPECT_THROW(Parse(args), BadUsage) << c.args[0] << " " << (c.args.size() > 1 ? c.args[1] : "");
    }
  }
}

TEST(OptionsTest, TheDomainFromTheEnvironmentIsCheckedToo) {
  setenv("SWARM_DDS_DOMAIN", "7", 1);
  EXPECT_EQ(Parse({"--id", "1", "s.pbtxt"}).domain, 7u);
  for (const char* bad : {"abc", "300", "-2", ""}) {
    setenv("SWARM_DDS_DOMAIN", bad, 1);
    EXPECT_THROW(Parse({"--id", "1", "s.pbtxt"}), BadUsage) << bad;
  }
  unsetenv("SWARM_DDS_DOMAIN");
}

// PastTheEndS: when the plant's last step was due by the clock, for an agent
// that woke late (frozen, starved) and must tell "the run is over" from
// "the others are gone".
TEST(OptionsTest, PastTheEndCountsFromTheFirstStateHeardAtTheRunsPace) {
  Options o;
  o.realtime_factor = 1.0;
  // GIVEN 3000 steps of 10 ms at 1x, the first state heard at step 0
  // THEN the last step is due 30 s after it
  EXPECT_NEAR(PastTheEndS(o, 0.01, 0, 3000, 29.0), -1.0, 1e-12);
  EXPECT_NEAR(PastTheEndS(o, 0.01, 0, 3000, 32.5), 2.5, 1e-12);
  // AND a first state heard at step 1000 leaves 20 s
  EXPECT_NEAR(PastTheEndS(o, 0.01, 1000, 3000, 21.0), 1.0, 1e-12);
  // AND at 4x the same steps take a quarter of the wall time
  o.realtime_factor = 4.0;
  EXPECT_NEAR(PastTheEndS(o, 0.01, 0, 3000, 8.0), 0.5, 1e-12);
  // AND in lockstep the clock never says the run is over
  o.realtime_factor = 0.0;
  EXPECT_LT(PastTheEndS(o, 0.01, 0, 3000, 1e6), 0.0);
}

// The agents' threads look at the others: a large process's threads less
// often each, so that the process looks about as often whatever its size.
TEST(OptionsTest, TheWatchPeriodSpreadsOverAProcesssControllersWithinATenthOfTheStallTimeout) {
  using std::chrono::milliseconds;
  Options o;
  o.step_timeout_s = 10.0;  // the waiters' limit: 11 s
  // GIVEN lockstep: 250 ms up to 100 controllers, then 2.5 ms a controller
  EXPECT_EQ(WatchPeriod(o, 1), milliseconds(250));
  EXPECT_EQ(WatchPeriod(o, 100), milliseconds(250));
  EXPECT_EQ(WatchPeriod(o, 200), milliseconds(500));
  // AND never beyond a tenth of the waiters' stall limit
  EXPECT_EQ(WatchPeriod(o, 500), milliseconds(1100));
  EXPECT_EQ(WatchPeriod(o, 100000), milliseconds(1100));
  o.step_timeout_s = 1.0;  // 2 s: a tenth is below the floor, which holds
  EXPECT_EQ(WatchPeriod(o, 500), milliseconds(250));
  // AND in real time every 50 ms, whatever the size (silent neighbours, the clock)
  o.realtime_factor = 2.0;
  EXPECT_EQ(WatchPeriod(o, 1), milliseconds(50));
  EXPECT_EQ(WatchPeriod(o, 500), milliseconds(50));
}

}  // namespace
}  // namespace swarm::runtime
