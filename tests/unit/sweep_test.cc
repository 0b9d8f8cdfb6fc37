// Monte Carlo campaigns (engine/sweep/sweep.h): the example campaign loads;
// a run's scenario carries its case's grid values and its seed index's draws
// (the same draws in every case); results do not depend on the number of
// workers or on sharding (merged shards equal the unsharded run byte for
// byte); bad campaigns and bad merges fail naming file, line and field.
#include "engine/sweep/sweep.h"

#include "engine/outputs/summary.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarm::engine {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt";

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  static std::string Read(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // 2 controllers x 3 seeds, 4 s each, initial positions drawn.
  std::string Small() {
    return Write("small.pbtxt", "base: \"" + kPaper + "\"\nseeds: 3\nseed: 7\n"
                 "grid { field: \"controller.type\" value: [\"LPF_SMC\", \"IMPLICIT_SUPER_TWISTING\"] }\n"
                 "draw { field: \"vehicle[*].position_m[0]\" min: -5 max: 5 add: true }\n"
                 "draw { field: \"vehicle[2].zeta\" min: 0.5 max: 2 }\n"
                 "horizon_s: 4\n");
  }
  fs::path dir_;
};

TEST_F(SweepTest, TheExampleCampaignLoads) {
  const LoadedCampaign c = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/controllers.pbtxt");
  EXPECT_EQ(c.cases, 6);
  EXPECT_EQ(c.seeds, 5);
  EXPECT_EQ(c.runs(), 30);
  ASSERT_EQ(c.columns.size(), 11u);  // controller.type, then 5 + 5 drawn positions
  EXPECT_EQ(c.columns[0], "controller.type");
  EXPECT_EQ(c.columns[1], "vehicle[0].position_m[0]");
  EXPECT_EQ(c.columns[10], "vehicle[4].position_m[1]");
  const LoadedCampaign t = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/turbulence.pbtxt");
  EXPECT_EQ(t.runs(), 5 * 4 * 100);
  const LoadedCampaign p = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/paper_1000.pbtxt");
  EXPECT_EQ(p.cases, 1);
  EXPECT_EQ(p.runs(), 1000);
  EXPECT_EQ(p.columns.size(), 15u);
  const LoadedCampaign q = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/sensors.pbtxt");
  EXPECT_EQ(q.runs(), 5 * 4 * 50);
  const LoadedCampaign a = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/realistic.pbtxt");
  EXPECT_EQ(a.runs(), 5 * 4 * 100);
}

// GIVEN the shipped link campaign (scenarios/campaigns/network.pbtxt) WHEN
// its runs are made THEN the network is a campaign axis: case 2 (LPF-SMC,
// 30% loss) sets the loss on every vehicle link and on the leader's, case 4
// adds 50 ms +- 20 ms; the links' seed is 1 + the seed index, the same in
// every case; the ideal case is perfect links.
TEST_F(SweepTest, TheLinkCampaignVariesTheNetwork) {
  const LoadedCampaign n = LoadCampaignFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/campaigns/network.pbtxt");
  ASSERT_EQ(n.runs(), 5 * 5 * 20);
  std::vector<std::string> values;
  const LoadedScenario ideal = LoadScenarioText(RunScenarioText(n, 0 * 20 + 3, &values), "run");
  EXPECT_TRUE(ideal.scenario.network.link.perfect());
  EXPECT_TRUE(ideal.scenario.network.leader.perfect());
  const LoadedScenario lossy = LoadScenarioText(RunScenarioText(n, 2 * 20 + 3, &values), "run");
  EXPECT_EQ(lossy.scenario.controller.type, core::ControllerType::kLpfSmc);
  EXPECT_EQ(lossy.scenario.network.link.loss, 0.3);
  EXPECT_EQ(lossy.scenario.network.leader.loss, 0.3);
  EXPECT_EQ(lossy.scenario.network.seed, 4u);
  const LoadedScenario both = LoadScenarioText(RunScenarioText(n, 24 * 20 + 3, &values), "run");
  EXPECT_EQ(both.scenario.controller.type, core::ControllerType::kPd);
  EXPECT_EQ(both.scenario.network.link.latency_s, 0.05);
  EXPECT_EQ(both.scenario.network.link.jitter_s, 0.02);
  EXPECT_EQ(both.scenario.network.leader.loss, 0.2);
  EXPECT_EQ(both.scenario.network.seed, 4u);
}

TEST_F(SweepTest, ARunCarriesItsCaseAndTheDrawsOfItsSeedIndexTheSameInEveryCase) {
  const LoadedCampaign c = LoadCampaignFile(Small());
  ASSERT_EQ(c.runs(), 6);
  const LoadedScenario base = LoadScenarioFile(kPaper);
  std::vector<std::vector<std::string>> values(6);
  for (long r = 0; r < 6; ++r) {
    const LoadedScenario s = LoadScenarioText(RunScenarioText(c, r, &values[r]), "run");
    // THEN case r / 3 sets the controller, the horizon is overridden
    EXPECT_EQ(s.scenario.controller.type,
              r < 3 ? core::ControllerType::kLpfSmc : core::ControllerType::kImplicitSuperTwisting);
    EXPECT_EQ(s.scenario.timing.horizon_s, 4.0);
    // AND the north positions are the base's plus a draw in [-5, 5], the
    // values column holding the value set
    ASSERT_EQ(values[r].size(), 1u + 5u + 1u);
    for (int i = 0; i < 5; ++i) {
      const double p = s.scenario.vehicles[i].p0_m.x();
      EXPECT_EQ(std::stod(values[r][1 + i]), p);
      EXPECT_LE(std::abs(p - base.scenario.vehicles[i].p0_m.x()), 5.0);
      EXPECT_EQ(s.scenario.vehicles[i].p0_m.y(), base.scenario.vehicles[i].p0_m.y());
    }
    EXPECT_GE(s.scenario.vehicles[2].zeta, 0.5);
    EXPECT_LE(s.scenario.vehicles[2].zeta, 2.0);
  }
  // AND seed index j draws the same in both cases, and different j differ
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(std::vector<std::string>(values[j].begin() + 1, values[j].end()),
              std::vector<std::string>(values[3 + j].begin() + 1, values[3 + j].end()));
  }
  EXPECT_NE(values[0][1], values[1][1]);
  EXPECT_NE(values[1][1], values[2][1]);
  // AND the same run gives the same text every time
  std::vector<std::string> again;
  EXPECT_EQ(RunScenarioText(c, 4, &again), RunScenarioText(c, 4, &values[4]));
}

TEST_F(SweepTest, SeedFieldsSeedOnlyTheCasesThatHaveTheirBlock) {
  // GIVEN a grid over whole disturbance blocks, calm (paper) and Dryden
  const LoadedCampaign c = LoadCampaignFile(Write(
      "seeded.pbtxt", "base: \"" + kPaper + "\"\nseeds: 2\nseed: 40\n"
                      "grid { field: \"disturbance\" value: [\"paper { amplitude_mps2: 0.2 omega_radps: 0.5 }\", "
                      "\"dryden { level: SEVERE }\"] }\nseed_field: \"disturbance.dryden.seed\"\n"));
  std::vector<std::string> v;
  for (long r = 0; r < 4; ++r) {
    const LoadedScenario s = LoadScenarioText(RunScenarioText(c, r, &v), "run");
    if (r < 2) {
      // THEN the calm case keeps its disturbance (no dryden block is made for the seed)
      EXPECT_TRUE(s.proto.disturbance().has_paper()) << r;
      EXPECT_FALSE(s.proto.disturbance().has_dryden()) << r;
    } else {
      // AND the Dryden case is severe, seeded seed + j
      ASSERT_TRUE(s.proto.disturbance().has_dryden()) << r;
      EXPECT_EQ(s.proto.disturbance().dryden().level(), config::Disturbance::Dryden::SEVERE);
      EXPECT_EQ(s.proto.disturbance().dryden().seed(), 40u + static_cast<uint64_t>(r % 2));
    }
  }
}

TEST_F(SweepTest, RowsDoNotDependOnWorkersAndMergedShardsEqualTheWholeRun) {
  const std::string campaign = Small();
  const LoadedCampaign c = LoadCampaignFile(campaign);
  long last_done = -1;
  const std::vector<CampaignRow> one = RunCampaign(c, Shard{}, 1, [&](long done, long total) {
    EXPECT_EQ(total, 6);
    EXPECT_GE(done, last_done);
    last_done = done;
  });
  EXPECT_EQ(last_done, 6);
  const std::vector<CampaignRow> two = RunCampaign(c, Shard{}, 2, nullptr);
  ASSERT_EQ(one.size(), 6u);
  ASSERT_EQ(two.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(one[k].run, static_cast<long>(k));
    EXPECT_EQ(one[k].values, two[k].values);
    EXPECT_EQ(one[k].status, two[k].status);
    EXPECT_EQ(one[k].rms_e_steady_m, two[k].rms_e_steady_m);  // bit for bit
    EXPECT_EQ(one[k].mean_tv_tau_per_s, two[k].mean_tv_tau_per_s);
    EXPECT_TRUE(std::isfinite(one[k].rms_e_steady_m));
    EXPECT_GT(one[k].rms_e_steady_m, 0.0);
  }
  const std::string whole = (dir_ / "whole").string(), s1 = (dir_ / "s1").string(), s2 = (dir_ / "s2").string(),
                    merged = (dir_ / "merged").string();
  WriteCampaignResults(whole, c, Shard{}, one, /*report=*/true);
  // The report: a row per case and the two box plots (gnuplot)
  const std::string md = Read(whole + "/report.md");
  EXPECT_NE(md.find("| 0 | `LPF_SMC` | 3 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | `IMPLICIT_SUPER_TWISTING` | 3 | "), std::string::npos) << md;
  EXPECT_GT(fs::file_size(whole + "/box_rms_e.png"), 1000u);
  EXPECT_GT(fs::file_size(whole + "/box_tv_tau.png"), 1000u);
  WriteCampaignResults(s1, c, Shard{1, 2}, RunCampaign(c, Shard{1, 2}, 2, nullptr));
  WriteCampaignResults(s2, c, Shard{2, 2}, RunCampaign(c, Shard{2, 2}, 2, nullptr));
  EXPECT_NE(Read(s1 + "/runs.csv"), Read(whole + "/runs.csv"));
  MergeCampaignResults(merged, {s2, s1});
  EXPECT_EQ(Read(merged + "/runs.csv"), Read(whole + "/runs.csv"));
  EXPECT_EQ(Read(merged + "/cases.csv"), Read(whole + "/cases.csv"));
  // cases.csv: one line per case, each with its 3 runs
  const std::string cases = Read(whole + "/cases.csv");
  EXPECT_NE(cases.find("\n0,LPF_SMC,3,"), std::string::npos) << cases;
  EXPECT_NE(cases.find("\n1,IMPLICIT_SUPER_TWISTING,3,"), std::string::npos) << cases;

  // A missing, repeated or foreign shard is refused, naming it.
  auto merge_error = [&](const std::vector<std::string>& dirs) {
    try {
      MergeCampaignResults((dir_ / "bad").string(), dirs);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(merge_error({s1}).find("shards missing: 2 of 2"), std::string::npos) << merge_error({s1});
  EXPECT_NE(merge_error({s1, s1}).find("given twice"), std::string::npos);
  EXPECT_NE(merge_error({s1, whole}).find("another split"), std::string::npos);
  const std::string other = Write("other.pbtxt", Read(campaign) + "# changed\n");
  const std::string o2 = (dir_ / "o2").string();
  WriteCampaignResults(o2, LoadCampaignFile(other), Shard{2, 2}, {});
  EXPECT_NE(merge_error({s1, o2}).find("another campaign"), std::string::npos) << merge_error({s1, o2});
  // A shard whose rows are not the campaign's runs (a value edited) is refused.
  const std::string s2bad = (dir_ / "s2bad").string();
  fs::copy(s2, s2bad);
  std::string csv = Read(s2bad + "/runs.csv");
  const size_t comma = csv.find(",LPF_SMC,");
  ASSERT_NE(comma, std::string::npos);
  csv.replace(comma, 9, ",SMC,");
  std::ofstream(s2bad + "/runs.csv") << csv;
  EXPECT_NE(merge_error({s1, s2bad}).find("are not what the campaign gives for that run"), std::string::npos)
      << merge_error({s1, s2bad});
  // A campaign.json without its fields is named.
  const std::string s2json = (dir_ / "s2json").string();
  fs::copy(s2, s2json);
  std::ofstream(s2json + "/campaign.json") << "{\"shard\": 2}\n";
  EXPECT_NE(merge_error({s1, s2json}).find(s2json + "/campaign.json: expected software"), std::string::npos)
      << merge_error({s1, s2json});
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "runs.csv"));
}

TEST_F(SweepTest, ARunThatLeavesTheDomainIsCountedAsDivergedWithItsCause) {
  // GIVEN PD with kp = 1000: the first command stalls a vehicle
  const LoadedCampaign c = LoadCampaignFile(
      Write("div.pbtxt", "base: \"" + kPaper + "\"\nseeds: 1\ngrid { field: \"controller.type\" value: \"PD\" }\n"
                         "grid { field: \"controller.gains.kp\" value: [\"0.0625\", \"1000\"] }\nhorizon_s: 2\n"));
  const std::vector<CampaignRow> rows = RunCampaign(c, Shard{}, 2, nullptr);
  ASSERT_EQ(rows.size(), 2u);
  // THEN the sane case runs (2 s is too short to settle) and the other is
  // diverged, naming the vehicle, its figures not-a-number
  EXPECT_EQ(rows[0].status, "not_converged");
  EXPECT_TRUE(std::isfinite(rows[0].rms_e_steady_m));
  EXPECT_EQ(rows[1].status, "diverged");
  EXPECT_NE(rows[1].message.find("left the point-mass model's domain"), std::string::npos) << rows[1].message;
  EXPECT_TRUE(std::isnan(rows[1].rms_e_steady_m));
  // AND it reads back through merge's reader (a single shard 1/1)
  const std::string d = (dir_ / "d").string(), m = (dir_ / "m").string();
  WriteCampaignResults(d, c, Shard{}, rows, /*report=*/true);
  MergeCampaignResults(m, {d});
  // The report counts it; the diverged case has no box (no figures)
  EXPECT_NE(Read(d + "/report.md").find("| 1 | `PD` | `1000` | 1 | 0 | 0 | 1 | "), std::string::npos) << Read(d + "/report.md");
  EXPECT_TRUE(fs::exists(d + "/plot/case_0.dat"));
  EXPECT_FALSE(fs::exists(d + "/plot/case_1.dat"));
  EXPECT_EQ(Read(m + "/runs.csv"), Read(d + "/runs.csv"));
  EXPECT_NE(Read(d + "/cases.csv").find(",1000,1,0,0,1,"), std::string::npos) << Read(d + "/cases.csv");
}

TEST_F(SweepTest, BadCampaignsNameFileLineAndField) {
  struct Bad {
    const char* text;
    const char* want;
  } cases[] = {
      {"seeds: 2\n", ":1: base: missing"},
      {"base: \"X\"\nseeds: 0\n", ":2: seeds: expected an integer in [1,"},
      {"base: \"nope.pbtxt\"\nseeds: 2\n", ":1: base: "},
      {"base: \"P\"\nseeds: 2\ngrid { field: \"controller.typo\" value: \"1\" }\n",
       ":3: grid[0].field 'controller.typo': no field 'typo' in Controller"},
      {"base: \"P\"\nseeds: 2\ngrid { field: \"controller.type\" value: \"FAST\" }\n",
       ":3: grid[0].field 'controller.type': 'FAST': expected one of CONTROLLER_UNSPECIFIED, LPF_SMC"},
      {"base: \"P\"\nseeds: 2\n\ngrid { field: \"vehicle.zeta\" value: \"1\" }\n",
       ":4: grid[0].field 'vehicle.zeta': vehicle is repeated"},
      {"base: \"P\"\nseeds: 2\ngrid { field: \"vehicle[9].zeta\" value: \"1\" }\n", "the base scenario has 5 element(s)"},
      {"base: \"P\"\nseeds: 2\ndraw { field: \"controller.type\" min: 0 max: 1 }\n",
       ":3: draw[0].field 'controller.type': controller.type is of type enum; draws set doubles only"},
      {"base: \"P\"\nseeds: 2\ndraw { field: \"vehicle[0].zeta\" min: 2 max: 1 }\n", ":3: draw[0]: expected finite min <= max"},
      {"base: \"P\"\nseeds: 2\nseed_field: \"controller.lpf_smc.eta\"\n", ":3: seed_field[0] 'controller.lpf_smc.eta'"},
      // A value the scenario loader refuses: named with the case and the loader's field.
      {"base: \"P\"\nseeds: 2\ngrid { field: \"controller.lpf_smc.eta\" value: [\"1\", \"-1\"] }\n",
       ":3: case 1 (controller.lpf_smc.eta = -1), seed index 0 is not a valid scenario: controller.lpf_smc.eta: "
       "expected a number in (0, 1e+06], got -1"},
      // A draw whose range leaves the loader's: found at load, at the range's end.
      {"base: \"P\"\nseeds: 4\ndraw { field: \"vehicle[2].zeta\" min: -1 max: 2 }\n",
       ":1: case 0, seed index 0, every draw at its min is not a valid scenario: vehicle[2].zeta: "},
      {"base: \"P\"\nseeds: 2\ndraw { field: \"vehicle[2].zeta\" min: 1 }\n", ":3: draw[0]: expected both min and max"},
      // runs.csv holds one run per line.
      {"base: \"P\"\nseeds: 2\ngrid { field: \"disturbance\" value: \"paper {\\n amplitude_mps2: 0.1 }\" }\n",
       "expected one line"},
      // A draw on a block that one case replaces: the cases would draw different fields.
      {"base: \"P\"\nseeds: 2\ngrid { field: \"disturbance\" value: [\"paper { }\", \"dryden { }\"] }\n"
       "draw { field: \"disturbance.dryden.altitude_m\" min: 50 max: 60 }\n",
       "every case must have the fields a draw names"},
      // A seed field that no case has.
      {"base: \"P\"\nseeds: 2\nseed_field: \"disturbance.dryden.seed\"\n", ":3: seed_field[0] 'disturbance.dryden.seed': no case has"},
      {"base: \"P\"\nseeds: 2\nnot_a_field: 1\n", ":3:12: Message type \"swarm.config.Campaign\" has no field named"},
  };
  for (const Bad& b : cases) {
    std::string text = b.text;
    const size_t at = text.find("\"P\"");
    if (at != std::string::npos) text.replace(at, 3, "\"" + kPaper + "\"");
    const std::string path = Write("bad.pbtxt", text);
    try {
      LoadCampaignFile(path);
      ADD_FAILURE() << b.text << ": no error";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
      EXPECT_NE(msg.find(b.want), std::string::npos) << "want '" << b.want << "' in: " << msg;
    }
  }
  EXPECT_THROW(ParseShard("0/2"), std::invalid_argument);
  EXPECT_THROW(ParseShard("3/2"), std::invalid_argument);
  EXPECT_THROW(ParseShard("1-2"), std::invalid_argument);
  EXPECT_EQ(ParseShard("2/3").index, 2);
}

// Runs the swarm binary with `args`; returns its exit code.
int RunCli(const std::string& args) {
  const int status = std::system((std::string(SWARM_CLI_PATH) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// GIVEN the small campaign WHEN `swarm sweep --print-run 3` prints run 3's
// scenario and `swarm sim` runs that text THEN its steady RMS error and
// TV(tau) are the campaign row's, exactly; a run index out of range, a
// sweep with neither --out nor --print-run, and --print-run with --out are
// refused (exit 2, nothing written).
TEST_F(SweepTest, PrintRunGivesAScenarioThatRepeatsTheRun) {
  const std::string campaign = Small();
  const std::string quiet = " > " + (dir_ / "cli.log").string() + " 2>&1";
  ASSERT_EQ(RunCli("sweep " + campaign + " --out " + (dir_ / "sw").string() + quiet), 0);
  const std::string run3 = (dir_ / "run3.pbtxt").string();
  ASSERT_EQ(RunCli("sweep " + campaign + " --print-run 3 > " + run3), 0);
  ASSERT_EQ(RunCli("sim " + run3 + " --out " + (dir_ / "sim3").string() + quiet), 0);
  std::ifstream in(dir_ / "sim3" / "summary.json");
  const Json summary = Json::parse(in);
  const std::vector<CampaignRow> rows =
      ParseRunsCsv((dir_ / "sw" / "runs.csv").string(), LoadCampaignFile(campaign).columns.size());
  ASSERT_EQ(rows.size(), 6u);
  ASSERT_EQ(rows[3].run, 3);
  EXPECT_EQ(rows[3].rms_e_steady_m, summary["fleet"]["rms_e_steady_m"].get<double>());
  EXPECT_EQ(rows[3].mean_tv_tau_per_s, summary["fleet"]["mean_tv_tau_per_s"].get<double>());
  EXPECT_EQ(summary["controller"]["type"], "implicit_super_twisting");  // run 3: case 1, seed index 0
  EXPECT_EQ(RunCli("sweep " + campaign + " --print-run 6" + quiet), 2);
  EXPECT_EQ(RunCli("sweep " + campaign + quiet), 2);
  EXPECT_EQ(RunCli("sweep " + campaign + " --print-run 1 --out " + (dir_ / "x").string() + quiet), 2);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

}  // namespace
}  // namespace swarm::engine
