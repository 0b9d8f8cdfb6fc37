// engine::SummaryJson / SummaryToJson / SummaryHeader: summary.json as
// nlohmann-json writes it: valid JSON that reads back to the same figures,
// members in the documented order, null for what is not a number.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/outputs/output.h"
#include "engine/outputs/summary.h"

namespace swarm::engine {
namespace {

const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/scenarios/";

Summary Figures() {
  Summary s;
  s.horizon_s = 100;
  s.steady_from_s = 60;
  s.tail_from_s = 80;
  s.band_m = 0.1;
  s.max_abs_e_tail_m = 0.0804529152765099;
  s.rms_e_steady_m = 1.0 / 3;
  s.settle_time_s = -1.0;  // never settled
  s.mean_tv_tau_per_s = std::numeric_limits<double>::quiet_NaN();
  s.edges.push_back({1, 2, 0.02, 0.01});
  VehicleFigures v;
  v.id = 1;
  v.tau[0].total_variation_per_s = std::numeric_limits<double>::infinity();
  s.vehicles.push_back(v);
  return s;
}

TEST(SummaryJsonTest, ReadsBackToTheSameFiguresWithNullForWhatIsNotANumber) {
  // GIVEN figures with a NaN, an infinity and a "never" settling time
  const LoadedScenario ls = LoadScenarioFile(kScenarios + "paper.pbtxt");
  Json header = SummaryHeader(ls, "in-process");
  header["health"] = {{"status", "ok"}};
  // WHEN written and parsed back
  const std::string text = SummaryJson(Figures(), header);
  const Json back = Json::parse(text);
  // THEN the members come in the documented order, header first
  std::vector<std::string> keys;
  for (auto it = back.begin(); it != back.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"software", "mode", "scenario", "controller", "health", "windows", "fleet",
                                            "formation", "vehicles"}));
  // AND every finite number is the same double; the others are null
  EXPECT_EQ(back["fleet"]["max_abs_e_tail_m"].get<double>(), 0.0804529152765099);
  EXPECT_EQ(back["fleet"]["rms_e_steady_m"].get<double>(), 1.0 / 3);
  EXPECT_TRUE(back["fleet"]["settle_time_s"].is_null());
  EXPECT_TRUE(back["fleet"]["mean_tv_tau_per_s"].is_null());
  EXPECT_TRUE(back["vehicles"][0]["tau"]["x"]["total_variation_per_s"].is_null());
  EXPECT_EQ(back["formation"]["edges"][0]["b"].get<int>(), 2);
  EXPECT_EQ(back["scenario"]["fnv1a64"].get<std::string>(), ls.hash);
  EXPECT_EQ(back["controller"]["type"].get<std::string>(), "lpf_smc");
  EXPECT_EQ(back["controller"]["kp"].get<double>(), 0.0625);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(SummaryJsonTest, StringsAreEscaped) {
  LoadedScenario ls = LoadScenarioFile(kScenarios + "paper.pbtxt");
  ls.path = "odd \"name\"\\\n.pbtxt";
  const Json back = Json::parse(SummaryJson(Figures(), SummaryHeader(ls, "in-process")));
  EXPECT_EQ(back["scenario"]["file"].get<std::string>(), ls.path);
}

}  // namespace
}  // namespace swarm::engine
