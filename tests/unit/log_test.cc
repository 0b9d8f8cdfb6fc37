// engine/cmdline/log: every process's log line is "<UTC time> <level>
// <message>", and MessageOf gives the message back (the launcher's parsers).
#include "engine/cmdline/log.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace swarm::engine::log {
namespace {

TEST(LogTest, InfoIsOneTimedLineOnStandardOutput) {
  // GIVEN standard output captured WHEN a message is logged at info
  testing::internal::CaptureStdout();
  Info("plant: done, 3 steps");
  const std::string out = testing::internal::GetCapturedStdout();
  // THEN it is one line: ISO UTC time with milliseconds, the level, the message
  EXPECT_TRUE(std::regex_match(out, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z info plant: done, 3 steps\n)")))
      << out;
  // AND MessageOf gives the message back
  EXPECT_EQ(MessageOf(out.substr(0, out.size() - 1)), "plant: done, 3 steps");
}

TEST(LogTest, ErrorsGoToStandardError) {
  testing::internal::CaptureStderr();
  Error("swarm_plant: failed: x");
  Warn("monitor: no report: y");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(std::regex_search(err, std::regex(R"(Z error swarm_plant: failed: x\n)"))) << err;
  EXPECT_TRUE(std::regex_search(err, std::regex(R"(Z warning monitor: no report: y\n)"))) << err;
}

TEST(LogTest, MessageOfLeavesOtherLinesAsTheyAre) {
  EXPECT_EQ(MessageOf("2026-12-18T13:38:32.980Z info t =   5.00 s"), "t =   5.00 s");
  EXPECT_EQ(MessageOf("2026-12-18T13:38:32.980Z warning a: b"), "a: b");
  for (const char* other : {"swarm_plant: failed: x", "", "2026-12-18T13:38:32.980Z", "2026-12-18T13:38:32.980Z loud x",
                            "2026-12-18 13:38:32.980Z info x", "abcd-12-18T13:38:32.980Z info x"}) {
    EXPECT_EQ(MessageOf(other), other);
  }
}

}  // namespace
}  // namespace swarm::engine::log
