// Scenario loading (engine/scenario/scenario_loader.h, idl/scenario.proto): the shipped
// scenarios load with the values of Section 4, and every broken scenario is
// refused with "FILE:LINE: FIELD: what was expected". Also the exit codes of
// `swarm validate` and `swarm sim` through the built binary.
#include "engine/scenario/scenario_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "engine/outputs/summary.h"

namespace swarm::engine {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/scenarios/";

// ---- Shipped scenarios -------------------------------------------------------

TEST(ScenarioLoaderTest, ShippedScenariosLoad) {
  for (const char* name : {"paper.pbtxt", "paper_smc.pbtxt", "paper_printed_gains.pbtxt", "paper_lossy.pbtxt",
                           "paper_vehicle_loss.pbtxt", "paper_turbulence.pbtxt",
                           "paper_sensors.pbtxt", "paper_actuators.pbtxt", "paper_wind.pbtxt"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(LoadScenarioFile(kScenarios + name));
  }
}

TEST(ScenarioLoaderTest, PaperScenarioHasSection4Values) {
  // GIVEN scenarios/paper.pbtxt
  const LoadedScenario ls = LoadScenarioFile(kScenarios + "paper.pbtxt");
  const core::Scenario& s = ls.scenario;
  // THEN it has five vehicles with Eq. (63)-(64)'s initial conditions
  ASSERT_EQ(s.vehicles.size(), 5u);
  EXPECT_EQ(s.vehicles[0].p0_m, core::Vec3(60, 0, -100));
  EXPECT_EQ(s.vehicles[4].p0_m, core::Vec3(20, 80, -100));
  EXPECT_EQ(s.vehicles[1].v0_mps, core::Vec3(40, 10, 0));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.vehicles[i].id, i + 1);
  // AND the controller of Section 4 with erratum 1's gains
  EXPECT_EQ(s.controller.type, core::ControllerType::kLpfSmc);
  EXPECT_EQ(s.controller.kp, 0.0625);
  EXPECT_EQ(s.controller.kd, 0.5);
  EXPECT_EQ(s.controller.eta_lpf, 1.0);
  for (const core::VehicleSpec& v : s.vehicles) EXPECT_EQ(v.zeta, 1.0);
  // AND the baseline of erratum 10
  EXPECT_EQ(s.controller.smc_slope, 0.25);
  EXPECT_EQ(s.controller.smc_eta, 0.77);
  // AND erratum 9's timing
  EXPECT_EQ(s.timing.physics_step_s, 0.001);
  EXPECT_EQ(s.timing.control_period_s, 0.01);
  EXPECT_EQ(s.timing.horizon_s, 100.0);
  EXPECT_EQ(s.timing.substeps(), 10);
  EXPECT_EQ(s.timing.control_steps(), 10000);
  // AND the graph of Eq. (60), the course frame, the leader of Eq. (61)
  Eigen::MatrixXd l(5, 5);
  l << 2, -1, -1, 0, 0, -1, 3, -1, -1, 0, -1, -1, 3, 0, -1, 0, -1, 0, 1, 0, 0, 0, -1, 0, 1;
  EXPECT_EQ(s.graph->Laplacian(), l);
  EXPECT_EQ(s.frame, core::FrameType::kCourse);
  const core::LeaderState l0 = s.leader->Evaluate(0.0);
  EXPECT_LT((l0.k.p_m - core::Vec3(80, 20, -100)).norm(), 1e-12);
  // AND Eq. (65)'s disturbance on every vehicle
  for (const core::VehicleSpec& v : s.vehicles) {
    EXPECT_LT((v.disturbance->Evaluate(3.0) - core::Vec3::Constant(0.2 * std::cos(1.5))).norm(), 1e-15);
  }
  // AND eta = 1 satisfies Eq. (57) (0.9985), eta = 0.77 the baseline's bound (0.7664)
  EXPECT_TRUE(s.has_bounds);
  EXPECT_TRUE(core::BoundWarnings(s).empty());
  // AND the hash is the FNV-1a of the bytes
  EXPECT_EQ(ls.hash, Fnv1aHex(ls.text));
  EXPECT_EQ(ls.hash.size(), 16u);
}

TEST(ScenarioLoaderTest, ComparisonScenarios) {
  const core::Scenario smc = LoadScenarioFile(kScenarios + "paper_smc.pbtxt").scenario;
  EXPECT_EQ(smc.controller.type, core::ControllerType::kSmc);
  EXPECT_TRUE(core::BoundWarnings(smc).empty());
  const core::Scenario printed = LoadScenarioFile(kScenarios + "paper_printed_gains.pbtxt").scenario;
  EXPECT_EQ(printed.controller.kp, 0.5);  // erratum 1: the pair as printed
  EXPECT_EQ(printed.controller.kd, 0.0625);
}

TEST(ScenarioLoaderTest, Fnv1aKnownVectors) {
  EXPECT_EQ(Fnv1aHex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1aHex("a"), "af63dc4c8601ec8c");
}

// ---- Broken scenarios --------------------------------------------------------

// A small valid scenario, one statement per line so that each error has an
// unambiguous line. Line numbers are 1-based, as in the messages.
const std::vector<std::string> kBase{
    /* 1 */ "name: \"broken\"",
    /* 2 */ "vehicle {",
    /* 3 */ "  id: 1",
    /* 4 */ "  position_m: [0, 0, -100]",
    /* 5 */ "  velocity_mps: [45, 0, 0]",
    /* 6 */ "  clearance { x { offset: 0 } y { offset: 0 } z { offset: 0 } }",
    /* 7 */ "}",
    /* 8 */ "vehicle {",
    /* 9 */ "  id: 2",
    /* 10 */ "  position_m: [-40, -40, -100]",
    /* 11 */ "  velocity_mps: [45, 0, 0]",
    /* 12 */ "  clearance { x { offset: -40 } y { offset: -40 } z { offset: 0 } }",
    /* 13 */ "}",
    /* 14 */ "vehicle {",
    /* 15 */ "  id: 3",
    /* 16 */ "  position_m: [-40, 40, -100]",
    /* 17 */ "  velocity_mps: [45, 0, 0]",
    /* 18 */ "  clearance { x { offset: -40 } y { offset: 40 } z { offset: 0 } }",
    /* 19 */ "}",
    /* 20 */ "edge { a: 1 b: 2 }",
    /* 21 */ "edge { a: 1 b: 3 }",
    /* 22 */ "leader { paper {} }",
    /* 23 */ "frame: COURSE",
    /* 24 */ "controller {",
    /* 25 */ "  type: LPF_SMC",
    /* 26 */ "  gains { kp: 0.0625 kd: 0.5 }",
    /* 27 */ "  lpf_smc { eta: 1.0 zeta: 1.0 }",
    /* 28 */ "  smc { slope: 0.25 eta: 0.77 }",
    /* 29 */ "}",
    /* 30 */ "timing {",
    /* 31 */ "  physics_step_s: 0.001",
    /* 32 */ "  control_period_s: 0.01",
    /* 33 */ "  horizon_s: 1",
    /* 34 */ "}",
};

std::string WithLine(int line, const std::string& replacement) {
  std::string text;
  for (size_t i = 0; i < kBase.size(); ++i) text += (static_cast<int>(i) + 1 == line ? replacement : kBase[i]) + "\n";
  return text;
}

TEST(ScenarioLoaderTest, BaseOfTheBrokenCasesIsValid) {
  // Guard: each broken case below differs from a valid file by one line.
  const LoadedScenario s = LoadScenarioText(WithLine(0, ""), "broken.pbtxt");
  EXPECT_EQ(s.scenario.vehicles.size(), 3u);
}

struct BrokenCase {
  const char* what;
  int line;                 // the line replaced
  const char* replacement;  // its new text
  int reported_line;        // the line the message must name
  const char* field;        // the field the message must name (path as printed)
  const char* problem;      // a word of the explanation
};

const BrokenCase kBroken[] = {
    {"syntax error (missing colon)", 23, "frame COURSE", 23, "COURSE", "Expected \":\""},
    {"unknown field", 11, "  speed_mps: 45", 11, "speed_mps", "no field named"},
    {"unknown top-level field", 30, "timingg {", 30, "timingg", "no field named"},
    {"missing vehicle id", 9, "", 8, "vehicle[1]", "missing id"},
    {"vehicle ids out of order", 9, "  id: 3", 9, "vehicle[1].id", "expected id 2"},
    {"position with 2 values", 10, "  position_m: [-40, -40]", 10, "vehicle[1].position_m", "3 values"},
    {"edge naming vehicle 9", 21, "edge { a: 1 b: 9 }", 21, "edge[1].b", "got 9"},
    // Connectivity is a property of the whole edge list: reported at its first edge.
    {"disconnected graph", 21, "", 20, "edge", "disconnected"},
    {"negative weight", 21, "edge { a: 1 b: 3 weight: -0.5 }", 21, "edge[1].weight", "-0.5"},
    {"physics step 0", 31, "  physics_step_s: 0", 31, "timing.physics_step_s", "in [1e-06, 1]"},
    {"control period not a multiple of the physics step", 32, "  control_period_s: 0.0105", 32,
     "timing.control_period_s", "whole multiple"},
    {"horizon not a multiple of the control period", 33, "  horizon_s: 1.005", 33, "timing.horizon_s",
     "whole multiple"},
    {"missing lpf_smc block for LPF_SMC", 27, "", 25, "controller.type", "lpf_smc {"},
    {"missing sat_smc block for SAT_SMC", 25, "  type: SAT_SMC", 25, "controller.type", "sat_smc {"},
    {"missing super_twisting block for SUPER_TWISTING", 25, "  type: SUPER_TWISTING", 25, "controller.type",
     "super_twisting {"},
    {"missing super_twisting block for IMPLICIT_SUPER_TWISTING", 25, "  type: IMPLICIT_SUPER_TWISTING", 25,
     "controller.type", "super_twisting {"},
    {"missing gains for LPF_SMC", 26, "", 25, "controller.type", "gains {"},
    // A missing top-level field has no line of its own: the scenario (line 1) is named.
    {"missing leader", 22, "", 1, "leader", "missing"},
    {"missing frame", 23, "", 1, "frame", "missing"},
    {"zero lambda", 11, "  velocity_mps: [45, 0, 0] lambda: 0", 11, "vehicle[1].lambda", "in (0, 1e+06]"},
    {"stationary vehicle", 17, "  velocity_mps: [0, 0, -5]", 17, "vehicle[2].velocity_mps", "horizontal speed"},
    {"negative kp", 26, "  gains { kp: -0.0625 kd: 0.5 }", 26, "controller.gains.kp", "in (0, 1e+06]"},
};

TEST(ScenarioLoaderTest, BrokenScenariosNameFileLineAndField) {
  for (const BrokenCase& c : kBroken) {
    SCOPED_TRACE(c.what);
    // GIVEN the valid base with one line changed WHEN loaded
    try {
      LoadScenarioText(WithLine(c.line, c.replacement), "broken.pbtxt");
      ADD_FAILURE() << "loaded without error";
    } catch (const ScenarioError& e) {
      // THEN the message starts with FILE:LINE: and names the field and the problem
      const std::string msg = e.what();
      const std::string where = "broken.pbtxt:" + std::to_string(c.reported_line) + ":";
      EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
      EXPECT_NE(msg.find(c.field), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.problem), std::string::npos) << msg;
    }
  }
}

TEST(ScenarioLoaderTest, GraphErrorsNameTheEdge) {
  // Self loops and duplicates are reported at the offending edge's line and
  // name the edge by its vehicles.
  for (const auto& [replacement, problem] :
       std::vector<std::pair<std::string, std::string>>{{"edge { a: 1 b: 1 }", "(1, 1) is a self loop"},
                                                        {"edge { a: 2 b: 1 }", "(2, 1) is listed twice"}}) {
    try {
      LoadScenarioText(WithLine(21, replacement), "broken.pbtxt");
      ADD_FAILURE() << replacement << " loaded";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("broken.pbtxt:21:", 0), 0u) << msg;
      EXPECT_NE(msg.find("edge"), std::string::npos) << msg;
      EXPECT_NE(msg.find(problem), std::string::npos) << msg;
    }
  }
}

// ---- Network and faults (docs/network.md) -------------------------------------

TEST(ScenarioLoaderTest, NetworkAndFaultsBlocksLoadInSteps) {
  const LoadedScenario s = LoadScenarioText(
      WithLine(0, "") +
          "network { seed: 9 link { latency_s: 0.05 jitter_s: 0.01 loss: 0.2 range_m: 500 }\n"
          "  edge { from: 2 to: 1 link { bursty { p_good_bad: 0.01 p_bad_good: 0.2 } } }\n"
          "  leader { latency_s: 0.02 } leader_to { to: 3 link { loss: 0.5 } } max_age_s: 0.2 leader_max_age_s: 0.5 }\n"
          "faults { fail { vehicle: 2 t_s: 0.4 } rejoin { vehicle: 2 t_s: 0.7 } freeze { vehicle: 3 from_s: 0.1 to_s: 0.2 }\n"
          "  cut { a: 1 b: 3 from_s: 0.5 } leader_loss { vehicle: 1 from_s: 0.3 to_s: 0.35 } }\n",
      "net.pbtxt");
  const core::NetworkSpec& n = s.scenario.network;
  EXPECT_TRUE(n.enabled());
  EXPECT_EQ(n.seed, 9u);
  EXPECT_EQ(n.link.latency_s, 0.05);
  EXPECT_EQ(n.link.range_m, 500);
  EXPECT_TRUE(n.Link(1, 0).bursty);   // 2 -> 1, by index
  EXPECT_FALSE(n.Link(0, 1).bursty);  // the other direction keeps the default
  EXPECT_EQ(n.Link(0, 1).loss, 0.2);
  EXPECT_EQ(n.LeaderLink(2).loss, 0.5);
  EXPECT_EQ(n.LeaderLink(0).latency_s, 0.02);
  EXPECT_EQ(n.max_age_steps, 20);
  EXPECT_EQ(n.leader_max_age_steps, 50);
  ASSERT_EQ(n.faults.size(), 5u);
  EXPECT_EQ(core::ScheduledMode(n, 1, 39), core::VehicleMode::kRunning);
  EXPECT_EQ(core::ScheduledMode(n, 1, 40), core::VehicleMode::kFailed);
  EXPECT_EQ(core::ScheduledMode(n, 1, 70), core::VehicleMode::kRunning);
  EXPECT_EQ(core::ScheduledMode(n, 2, 15), core::VehicleMode::kFrozen);
  EXPECT_TRUE(core::LinkCut(n, 2, 0, 100));
  EXPECT_TRUE(core::LeaderLost(n, 0, 34));
  EXPECT_FALSE(core::LeaderLost(n, 0, 35));
  // Without the blocks: perfect.
  EXPECT_FALSE(LoadScenarioText(WithLine(0, ""), "p.pbtxt").scenario.network.enabled());
}

TEST(ScenarioLoaderTest, BrokenNetworkAndFaultsNameFileLineAndField) {
  const std::vector<std::array<std::string, 3>> cases{
      {"network { link { loss: 1.5 } }", "network.link.loss", "in [0, 1]"},
      {"network { link { latency_s: -0.01 } }", "network.link.latency_s", "in [0, 60]"},
      {"network { link { loss: 0.1 bursty { p_good_bad: 0.1 p_bad_good: 0.1 } } }", "network.link.bursty", "not both"},
      {"network { link { bursty { p_good_bad: 0.1 } } }", "network.link.bursty.p_bad_good", "missing"},
      {"network { leader { range_m: 100 } }", "network.leader.range_m", "virtual"},
      {"network { edge { from: 2 to: 3 link { loss: 0.1 } } }", "network.edge[0]", "not an edge"},
      {"network { edge { from: 1 to: 2 } }", "network.edge[0].link", "missing"},
      {"network { edge { from: 1 to: 7 link {} } }", "network.edge[0].to", "1..3"},
      {"network { leader_to { to: 2 link {} } leader_to { to: 2 link {} } }", "network.leader_to[1]", "twice"},
      {"faults { fail { vehicle: 4 t_s: 0.5 } }", "faults.fail[0].vehicle", "1..3"},
      {"faults { fail { vehicle: 1 t_s: 2 } }", "faults.fail[0].t_s", "in [0, 1]"},
      {"faults { fail { vehicle: 1 } }", "faults.fail[0].t_s", "missing"},
      {"faults { rejoin { vehicle: 1 t_s: 0.5 } }", "faults.rejoin[0]", "expected a fail"},
      {"faults { fail { vehicle: 1 t_s: 0.6 } rejoin { vehicle: 1 t_s: 0.5 } }", "faults.rejoin[0]", "expected a fail"},
      {"faults { fail { vehicle: 1 t_s: 0.2 } fail { vehicle: 1 t_s: 0.4 } }", "faults.fail[1]", "already failed"},
      {"faults { fail { vehicle: 1 t_s: 0.2 } rejoin { vehicle: 1 t_s: 0.6 } rejoin { vehicle: 1 t_s: 0.4 } }",
       "faults.rejoin[0]", "expected a fail"},
      {"faults { fail { vehicle: 1 t_s: 0.2 } rejoin { vehicle: 1 t_s: 0.2 } }", "faults.rejoin[0]", "expected a fail"},
      {"faults { freeze { vehicle: 1 from_s: 0.5 } }", "faults.freeze[0].to_s", "missing"},
      {"faults { freeze { vehicle: 1 from_s: 0.5 to_s: 0.5 } }", "faults.freeze[0].to_s", "after from_s"},
      {"faults { cut { a: 2 b: 3 from_s: 0.1 } }", "faults.cut[0]", "not an edge"},
  };
  for (const auto& [block, field, problem] : cases) {
    SCOPED_TRACE(block);
    try {
      LoadScenarioText(WithLine(0, "") + block + "\n", "broken.pbtxt");
      ADD_FAILURE() << "loaded without error";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("broken.pbtxt:35:", 0), 0u) << msg;
      EXPECT_NE(msg.find(field), std::string::npos) << msg;
      EXPECT_NE(msg.find(problem), std::string::npos) << msg;
    }
  }
}

TEST(ScenarioLoaderTest, LowEtaGivesABoundWarning) {
  // GIVEN eta below Eq. (57)'s 0.9985 for the paper's bounds
  std::string text = WithLine(27, "  lpf_smc { eta: 0.9 zeta: 1.0 }");
  text += "bounds { delta_mps2: [0.2, 0.2, 0.2] delta_dot_mps3: [0.1, 0.1, 0.1] omega_radps: 0.17 epsilon: 0.42 }\n";
  const std::vector<std::string> w = core::BoundWarnings(LoadScenarioText(text, "low.pbtxt").scenario);
  // THEN every vehicle is warned about, with the numbers
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("0.9"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("0.998505"), std::string::npos) << w[0];
}

TEST(ScenarioLoaderTest, OverrideControllerNeedsItsBlock) {
  LoadedScenario s = LoadScenarioText(WithLine(0, ""), "base.pbtxt");
  OverrideController(&s, core::ControllerType::kSmc);
  EXPECT_EQ(s.scenario.controller.type, core::ControllerType::kSmc);
  OverrideController(&s, core::ControllerType::kPd);
  EXPECT_EQ(s.scenario.controller.type, core::ControllerType::kPd);
  try {
    OverrideController(&s, core::ControllerType::kSatSmc);  // no sat_smc block
    ADD_FAILURE() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("sat_smc"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("base.pbtxt"), std::string::npos) << e.what();
  }
  for (core::ControllerType t : {core::ControllerType::kSuperTwisting, core::ControllerType::kImplicitSuperTwisting}) {
    EXPECT_THROW(OverrideController(&s, t), ScenarioError) << core::ControllerName(t);  // no super_twisting block
  }
}

// ---- Files and the CLI -------------------------------------------------------

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("swarm_loader_test_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

TEST(ScenarioLoaderTest, FileErrorsNameThePath) {
  const TempDir dir;
  const std::string path = dir.Write("ids.pbtxt", WithLine(9, "  id: 3"));
  try {
    LoadScenarioFile(path);
    ADD_FAILURE() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":9: vehicle[1].id", 0), 0u) << e.what();
  }
  EXPECT_THROW(LoadScenarioFile((dir.path() / "absent.pbtxt").string()), ScenarioError);
}

// Runs the swarm binary; returns its exit code (output goes to a log file).
int RunCli(const std::string& args, const TempDir& dir) {
  const std::string log = (dir.path() / "cli.log").string();
  const int status = std::system((std::string(SWARM_CLI_PATH) + " " + args + " > " + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CliTest, ValidateExitCodes) {
  const TempDir dir;
  EXPECT_EQ(RunCli("validate " + kScenarios + "paper.pbtxt", dir), 0);
  EXPECT_EQ(RunCli("validate " + dir.Write("bad.pbtxt", WithLine(10, "  position_m: [1, 2]")), dir), 2);
  EXPECT_EQ(RunCli("validate " + (dir.path() / "absent.pbtxt").string(), dir), 2);
  EXPECT_EQ(RunCli("validate", dir), 2);
  EXPECT_EQ(RunCli("frobnicate", dir), 2);
  EXPECT_EQ(RunCli("validate --help", dir), 0);
}

TEST(CliTest, SimRefusesBadInputWithoutWritingOutput) {
  const TempDir dir;
  const std::string bad = dir.Write("bad.pbtxt", WithLine(21, "edge { a: 1 b: 9 }"));
  const fs::path out = dir.path() / "out";
  // GIVEN a broken scenario, an unknown controller, or a controller without its block
  EXPECT_EQ(RunCli("sim " + bad + " --out " + out.string(), dir), 2);
  EXPECT_EQ(RunCli("sim " + kScenarios + "paper.pbtxt --out " + out.string() + " --controller bogus", dir), 2);
  const std::string no_sat = dir.Write("nosat.pbtxt", WithLine(0, ""));
  EXPECT_EQ(RunCli("sim " + no_sat + " --out " + out.string() + " --controller sat_smc", dir), 2);
  EXPECT_EQ(RunCli("sim " + kScenarios + "paper.pbtxt", dir), 2);  // no --out
  // THEN nothing was written
  EXPECT_FALSE(fs::exists(out));
}

// A file system of its own, `size` big, mounted on `dir` for the life of
// this object (root only: mounted() is false elsewhere).
class SmallDisk {
 public:
  SmallDisk(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir_);
    mounted_ = std::system(("mount -t tmpfs -o size=" + size + " swarm-small-disk " + dir_.string() + " 2>/dev/null").c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) {
      EXPECT_EQ(std::system(("umount " + dir_.string()).c_str()), 0);
    }
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

TEST(CliTest, SimOnAFullDiskFailsNamingTheCauseAndLeavesNoResult) {
  const TempDir dir;
  // GIVEN a run folder on a 1 MiB disk (the paper's timeseries.csv is some 28 MB)
  const SmallDisk disk(dir.path() / "disk", "1m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const fs::path out = dir.path() / "disk" / "run";
  // WHEN the paper is simulated into it
  const int code = RunCli("sim " + kScenarios + "paper.pbtxt --out " + out.string(), dir);
  std::ifstream in(dir.path() / "cli.log");
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // THEN it fails, saying which file and why, and leaves no result behind:
  // no timeseries.csv (whole or partial) and no summary.json of a run whose
  // series is not whole
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("cannot write " + (out / "timeseries.csv.partial").string() + ": No space left on device"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(CliTest, SimWritesTheRunFolder) {
  const TempDir dir;
  const fs::path out = dir.path() / "run";
  // GIVEN the small base scenario (1 s) WHEN simulated
  ASSERT_EQ(RunCli("sim " + dir.Write("ok.pbtxt", WithLine(0, "")) + " --out " + out.string(), dir), 0);
  // THEN the CSV (header + 101 rows) and the summary are there, with no partial files
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "timeseries.csv"));
  std::ifstream csv(out / "timeseries.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 101);
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
  }
}

// --csv-every N thins timeseries.csv for large runs: every N-th step and the
// last, each row the same bytes as in the full file; summary.json's figures
// are those of every step and say how the CSV was thinned.
TEST(CliTest, CsvEveryKeepsEveryNthRowAndTheLastWithTheSameFigures) {
  const TempDir dir;
  const std::string scenario = dir.Write("ok.pbtxt", WithLine(0, ""));  // 1 s, 101 rows
  const fs::path all = dir.path() / "all", thin = dir.path() / "thin";
  ASSERT_EQ(RunCli("sim " + scenario + " --out " + all.string(), dir), 0);
  ASSERT_EQ(RunCli("sim " + scenario + " --out " + thin.string() + " --csv-every 7", dir), 0);
  const auto lines = [](const fs::path& f) {
    std::ifstream in(f);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const std::vector<std::string> a = lines(all / "timeseries.csv"), t = lines(thin / "timeseries.csv");
  ASSERT_EQ(a.size(), 1u + 101u);
  std::vector<std::string> expected{a[0]};
  for (size_t k = 0; k <= 100; ++k) {
    if (k % 7 == 0 || k == 100) expected.push_back(a[1 + k]);
  }
  EXPECT_EQ(t, expected);  // steps 0, 7, ..., 98 and 100
  const auto summary = [](const fs::path& f) {
    std::ifstream in(f);
    std::stringstream b;
    b << in.rdbuf();
    return b.str();
  };
  const std::string sa = summary(all / "summary.json"), st = summary(thin / "summary.json");
  EXPECT_NE(sa.find("\"timeseries_every\": 1,"), std::string::npos);
  EXPECT_NE(st.find("\"timeseries_every\": 7,"), std::string::npos);
  const auto figures = [](const std::string& j) { return j.substr(j.find("\"windows\"")); };
  EXPECT_EQ(figures(sa), figures(st));  // every figure from every step
  EXPECT_EQ(RunCli("sim " + scenario + " --out " + (dir.path() / "x").string() + " --csv-every 0", dir), 2);
  EXPECT_EQ(RunCli("sim " + scenario + " --out " + (dir.path() / "x").string() + " --csv-every 2.5", dir), 2);
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

// A large fleet's report draws 16 vehicles in its per-vehicle figures, evenly
// spread and with the worst tail error among them, and says which.
TEST(CliTest, ALargeFleetsReportDrawsSixteenVehiclesAndNamesThem) {
  const TempDir dir;
  const fs::path scenario = dir.path() / "g40.pbtxt", out = dir.path() / "g40";
  ASSERT_EQ(RunCli("generate --vehicles 40 --graph ring --horizon 0.5 --out " + scenario.string(), dir), 0);
  ASSERT_EQ(RunCli("sim " + scenario.string() + " --out " + out.string() + " --report", dir), 0);
  size_t plotted = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out / "plot")) {
    plotted += e.path().filename().string().rfind("full_", 0) == 0;
  }
  EXPECT_EQ(plotted, 16u);
  std::ifstream md(out / "report.md");
  std::stringstream b;
  b << md.rdbuf();
  EXPECT_NE(b.str().find("show 16 of the 40 vehicles (UAV 1, "), std::string::npos);
  EXPECT_NE(b.str().find("| UAV 40 |"), std::string::npos);  // the table has all
  EXPECT_GT(fs::file_size(out / "fig5_errors.png"), 1000u);
}

// A run of a few steps still gets its whole report: gnuplot's marker
// interval was int(rows / 10) = 0 below 10 rows, and the report failed,
// leaving an empty figure.
TEST(CliTest, AReportOfAFewStepsIsComplete) {
  const TempDir dir;
  std::ifstream in(kScenarios + "paper.pbtxt");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const size_t at = s.find("horizon_s: 100");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 14, "horizon_s: 0.03");
  const fs::path scenario = dir.path() / "tiny.pbtxt", out = dir.path() / "tiny";
  std::ofstream(scenario) << s;
  ASSERT_EQ(RunCli("sim " + scenario.string() + " --out " + out.string() + " --report", dir), 0);
  EXPECT_TRUE(fs::exists(out / "report.md"));
  for (const char* png : {"fig4_trajectory_3d.png", "fig5_errors.png", "fig7_control_steady.png"}) {
    ASSERT_TRUE(fs::exists(out / png)) << png;
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
  }
}

TEST(CliTest, SimRunsThePaperScenario) {
  // GIVEN the paper scenario WHEN `swarm sim --out=DIR` runs it
  const TempDir dir;
  const fs::path out = dir.path() / "paper";
  ASSERT_EQ(RunCli("sim " + kScenarios + "paper.pbtxt --out=" + out.string(), dir), 0);
  // THEN timeseries.csv has the header and one row per step, 0..10000
  std::ifstream csv(out / "timeseries.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,p1_x,p1_y,p1_z,pd1_x", 0), 0u) << line.substr(0, 60);
  size_t rows = 0;
  std::string last;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, 10001u);
  EXPECT_EQ(last.rfind("100,", 0), 0u) << last.substr(0, 20);
  // AND summary.json says what ran and the paper's outcome (Section 4: the
  // formation converges; LPF-SMC max |e| over 80-100 s is centimetres)
  std::ifstream in(out / "summary.json");
  const Json summary = Json::parse(in);
  EXPECT_EQ(summary["mode"], "in-process");
  EXPECT_EQ(summary["controller"]["type"], "lpf_smc");
  EXPECT_EQ(summary["scenario"]["vehicles"], 5);
  EXPECT_LT(summary["fleet"]["max_abs_e_tail_m"].get<double>(), 0.15);
  EXPECT_GT(summary["fleet"]["max_abs_e_tail_m"].get<double>(), 0.0);
  EXPECT_FALSE(summary["fleet"]["settle_time_s"].is_null());
  EXPECT_EQ(summary["vehicles"].size(), 5u);
}

}  // namespace
}  // namespace swarm::engine

namespace swarm::engine {
namespace {

// Every numeric field out of its range (docs/conventions.md, "Input ranges"):
// GIVEN scenarios/paper.pbtxt with one text replaced, WHEN loaded, THEN a
// ScenarioError names FILE:LINE and the field; never an abort, an overflow
// or a huge allocation later.
struct RangeCase {
  const char* from;   // text in paper.pbtxt
  const char* to;     // its replacement
  const char* field;  // the field path the message must name
};

const RangeCase kOutOfRange[] = {
    {"physics_step_s: 0.001", "physics_step_s: 1e-300", "timing.physics_step_s"},
    {"physics_step_s: 0.001", "physics_step_s: 2", "timing.physics_step_s"},
    {"physics_step_s: 0.001", "physics_step_s: nan", "timing.physics_step_s"},
    {"control_period_s: 0.01", "control_period_s: 1e300", "timing.control_period_s"},
    {"control_period_s: 0.01", "control_period_s: -0.01", "timing.control_period_s"},
    {"horizon_s: 100", "horizon_s: 1e308", "timing.horizon_s"},
    {"horizon_s: 100", "horizon_s: inf", "timing.horizon_s"},
    {"horizon_s: 100", "horizon_s: 200000", "timing.horizon_s"},   // 2e7 control steps
    {"physics_step_s: 0.001 control_period_s: 0.01 horizon_s: 100",
     "physics_step_s: 0.000001 control_period_s: 1 horizon_s: 2000", "timing.physics_step_s"},  // 2e9 physics steps
    {"physics_step_s: 0.001 control_period_s: 0.01 horizon_s: 100",
     "physics_step_s: 0.001 control_period_s: 0.01 horizon_s: 50000", "vehicle"},  // 5e6 steps x 5 vehicles
    {"position_m: [60, 0, -100]", "position_m: [1e300, 0, -100]", "vehicle[0].position_m[0]"},
    {"position_m: [60, 0, -100]", "position_m: [60, -2e7, -100]", "vehicle[0].position_m[1]"},
    {"velocity_mps: [50, 5, 0]", "velocity_mps: [50, 5, 1e4]", "vehicle[0].velocity_mps[2]"},
    {"x { offset: 0 }", "x { offset: 1e9 }", "vehicle[0].clearance.x.offset"},
    {"y { offset: 0 }", "y { offset: 0 rate: 1e5 }", "vehicle[0].clearance.y.rate"},
    {"amplitude: 10 omega_radps: 0.1 phase_rad: 0 }", "amplitude: 1e300 omega_radps: 0.1 phase_rad: 0 }",
     "vehicle[0].clearance.z.sin[0].amplitude"},
    {"amplitude: 10 omega_radps: 0.1 phase_rad: 0 }", "amplitude: 10 omega_radps: 1e6 phase_rad: 0 }",
     "vehicle[0].clearance.z.sin[0].omega_radps"},
    {"amplitude: 10 omega_radps: 0.1 phase_rad: 0 }", "amplitude: 10 omega_radps: 0.1 phase_rad: -1e20 }",
     "vehicle[0].clearance.z.sin[0].phase_rad"},
    {"velocity_mps: [50, 5, 0]", "velocity_mps: [50, 5, 0] lambda: 1e300", "vehicle[0].lambda"},
    {"velocity_mps: [50, 5, 0]", "velocity_mps: [50, 5, 0] zeta: 1e9", "vehicle[0].zeta"},
    {"velocity_mps: [50, 5, 0]", "velocity_mps: [50, 5, 0] zeta: -1", "vehicle[0].zeta"},
    {"edge { a: 1 b: 2 }", "edge { a: 1 b: 2 weight: 1e300 }", "edge[0].weight"},
    {"x0_m: 80", "x0_m: 1e300", "leader.paper.x0_m"},
    {"vx_mps: 45", "vx_mps: 1e6", "leader.paper.vx_mps"},
    {"vx_mps: 45", "vx_mps: 0", "leader.paper.vx_mps"},
    {"y_amplitude_m: 20", "y_amplitude_m: 1e300", "leader.paper.y_amplitude_m"},
    {"y_omega_radps: 0.1", "y_omega_radps: 1e300", "leader.paper.y_omega_radps"},
    {"gamma_rad: 0.087266462599716474", "gamma_rad: 1.6", "leader.paper.gamma_rad"},
    {"z0_m: -100", "z0_m: -1e300", "leader.paper.z0_m"},
    {"leader { paper {", "leader { straight { start_m: [0, 0, -100] speed_mps: 2e3 } } xleader { paper {",
     "leader.straight.speed_mps"},
    {"leader { paper {", "leader { straight { start_m: [0, 0, -100] speed_mps: 40 gamma_rad: -1.55 } } xleader { paper {",
     "leader.straight.gamma_rad"},
    {"leader { paper {", "leader { straight { start_m: [0, 0, -100] speed_mps: 40 course_rad: 1e30 } } xleader { paper {",
     "leader.straight.course_rad"},
    {"leader { paper {", "leader { straight { start_m: [0, 0, 1e300] speed_mps: 40 } } xleader { paper {",
     "leader.straight.start_m[2]"},
    {"leader { paper {",
     "leader { helix { center_m: [0, 0, -100] radius_m: 200 horizontal_speed_mps: 40 gamma_rad: 1.56 } } xleader { paper {",
     "leader.helix.gamma_rad"},
    {"leader { paper {",
     "leader { helix { center_m: [0, 0, -100] radius_m: 1e300 horizontal_speed_mps: 40 } } xleader { paper {",
     "leader.helix.radius_m"},
    {"leader { paper {",
     "leader { helix { center_m: [0, 0, -100] radius_m: 200 horizontal_speed_mps: 40 phase_rad: 1e300 } } xleader { paper {",
     "leader.helix.phase_rad"},
    {"leader { paper {",
     "leader { waypoints { waypoint { t_s: 0 position_m: [0, 0, -100] } waypoint { t_s: 1e300 position_m: [1, 0, -100] } } } "
     "xleader { paper {",
     "leader.waypoints.waypoint[1].t_s"},
    {"leader { paper {",
     "leader { waypoints { waypoint { t_s: 0 position_m: [0, 0, -100] } waypoint { t_s: 200 position_m: [1e300, 0, -100] } } } "
     "xleader { paper {",
     "leader.waypoints.waypoint[1].position_m[0]"},
    {"amplitude_mps2: 0.2 omega_radps: 0.5", "amplitude_mps2: 1e300 omega_radps: 0.5", "disturbance.paper.amplitude_mps2"},
    {"amplitude_mps2: 0.2 omega_radps: 0.5", "amplitude_mps2: 0.2 omega_radps: nan", "disturbance.paper.omega_radps"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }", "disturbance { constant { b_mps2: [0, 1e300, 0] } }",
     "disturbance.constant.b_mps2[1]"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { sinusoidal { amplitude_mps2: [1, 1, 1] omega_radps: [1, 1, 1e300] phase_rad: [0, 0, 0] } }",
     "disturbance.sinusoidal.omega_radps[2]"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { bounded_random { bound_mps2: [0.2, 0.2, 0.2] knot_interval_s: 1e300 } }",
     "disturbance.bounded_random.knot_interval_s"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }", "disturbance { dryden { altitude_m: 25000 } }",
     "disturbance.dryden.altitude_m"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }", "disturbance { dryden { airspeed_mps: 0 } }",
     "disturbance.dryden.airspeed_mps"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { dryden { sigma_mps: [1, 1, 1] } }", "disturbance.dryden.scale_length_m"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { dryden { sigma_mps: [1, -1, 1] scale_length_m: [100, 100, 100] } }", "disturbance.dryden.sigma_mps"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { dryden { sigma_mps: [1, 1, 1] scale_length_m: [100, 0, 100] } }", "disturbance.dryden.scale_length_m"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }",
     "disturbance { dryden { airspeed_mps: 1e-300 sigma_mps: [1, 1, 1] scale_length_m: [1e6, 1e6, 1e6] } }",
     "disturbance.dryden"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }", "disturbance { dryden { sample_interval_s: 0 } }",
     "disturbance.dryden.sample_interval_s"},
    {"disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }", "disturbance { dryden { side_force_slope_per_rad: 1 } }",
     "disturbance.dryden.side_force_slope_per_rad"},
    {"delta_mps2: [0.2, 0.2, 0.2]", "delta_mps2: [0.2, -0.2, 0.2]", "bounds.delta_mps2"},
    {"delta_dot_mps3: [0.1, 0.1, 0.1]", "delta_dot_mps3: [0.1, 0.1, 1e300]", "bounds.delta_dot_mps3[2]"},
    {"omega_radps: 0.17", "omega_radps: -0.17", "bounds.omega_radps"},
    {"epsilon: 0.42", "epsilon: 1e300", "bounds.epsilon"},
    {"gains { kp: 0.0625 kd: 0.5 }", "gains { kp: 0.0625 kd: 1e300 }", "controller.gains.kd"},
    {"lpf_smc { eta: 1.0 zeta: 1.0 }", "lpf_smc { eta: 1e300 zeta: 1.0 }", "controller.lpf_smc.eta"},
    {"lpf_smc { eta: 1.0 zeta: 1.0 }", "lpf_smc { eta: 1.0 zeta: 0 }", "controller.lpf_smc.zeta"},
    {"smc { slope: 0.25 eta: 0.77 }", "smc { slope: 1e300 eta: 0.77 }", "controller.smc.slope"},
    {"smc { slope: 0.25 eta: 0.77 }", "smc { slope: 0.25 eta: -1 }", "controller.smc.eta"},
    {"boundary_layer: 0.05", "boundary_layer: 1e300", "controller.sat_smc.boundary_layer"},
    {"k1: 1.21", "k1: 0", "controller.super_twisting.k1"},
    {"k2: 0.72", "k2: nan", "controller.super_twisting.k2"},
    {"super_twisting { slope: 0.25", "super_twisting { slope: -1", "controller.super_twisting.slope"},
    {"timing {", "sensors { position_sigma_m: -1 } timing {", "sensors.position_sigma_m"},
    {"timing {", "sensors { velocity_sigma_mps: nan } timing {", "sensors.velocity_sigma_mps"},
    {"timing {", "sensors { accel_sigma_mps2: 1e300 } timing {", "sensors.accel_sigma_mps2"},
    {"timing {", "sensors { accel_interval_s: 0.015 } timing {", "sensors.accel_interval_s"},
    {"timing {", "sensors { position_interval_s: 0.005 } timing {", "sensors.position_interval_s"},
    {"timing {", "sensors { velocity_interval_s: 0 } timing {", "sensors.velocity_interval_s"},
    {"timing {", "sensors { accel_bias_sigma_mps2: 0.1 accel_bias_mps2: [0, 0, 0.1] } timing {", "sensors.accel_bias_mps2"},
    {"timing {", "sensors { accel_bias_mps2: [0, 0] } timing {", "sensors.accel_bias_mps2"},
    {"timing {", "actuators { thrust_minus_drag_min_mps2: nan } timing {", "actuators.thrust_minus_drag_min_mps2"},
    {"timing {", "actuators { thrust_minus_drag_max_mps2: -4 } timing {", "actuators.thrust_minus_drag_max_mps2"},
    {"timing {", "actuators { load_factor_min: -0.5 } timing {", "actuators.load_factor_min"},
    {"timing {", "actuators { load_factor_max: 0 } timing {", "actuators.load_factor_max"},
    {"timing {", "actuators { bank_max_deg: 95 } timing {", "actuators.bank_max_deg"},
    {"timing {", "actuators { bank_max_deg: 0 } timing {", "actuators.bank_max_deg"},
    {"timing {", "actuators { bank_rate_degps: 0 } timing {", "actuators.bank_rate_degps"},
    {"timing {", "actuators { load_factor_rate_per_s: -1 } timing {", "actuators.load_factor_rate_per_s"},
    {"timing {", "actuators { thrust_minus_drag_rate_mps3: nan } timing {", "actuators.thrust_minus_drag_rate_mps3"},
    // The vehicles start level: trim is (T-D)/m = 0, n = 1, which the bounds must admit.
    {"timing {", "actuators { thrust_minus_drag_min_mps2: 0.5 } timing {", "actuators.thrust_minus_drag_min_mps2"},
    {"timing {", "actuators { load_factor_min: 1.5 } timing {", "actuators.load_factor_min"},
    {"timing {", "wind { steady_mps: [0, 8] } timing {", "wind.steady_mps"},
    {"timing {", "wind { steady_mps: [0, nan, 0] } timing {", "wind.steady_mps[1]"},
    {"timing {", "wind { steady_mps: [45, 0, 0] } timing {", "wind.steady_mps"},  // vehicle 5: no air over its wings
    {"timing {", "wind { gust { amplitude_mps: [0, 0, 1] } } timing {", "wind.gust[0].normal"},
    {"timing {", "wind { gust { normal: [0, 0, 0] amplitude_mps: [0, 0, 1] } } timing {", "wind.gust[0].normal"},
    {"timing {", "wind { gust { normal: [1, 0, 0] } } timing {", "wind.gust[0].amplitude_mps"},
    {"timing {", "wind { gust { normal: [1, 0, 0] gradient_m: 0 amplitude_mps: [0, 0, 1] } } timing {",
     "wind.gust[0].gradient_m"},
    {"timing {", "wind { gust { normal: [1, 0, 0] start_m: inf amplitude_mps: [0, 0, 1] } } timing {",
     "wind.gust[0].start_m"},
    {"timing {", "wind { mass_kg: 0 } timing {", "wind.mass_kg"},
};

TEST(ScenarioLoaderTest, EveryNumericFieldOutOfItsRangeIsRefusedWithFileLineAndField) {
  std::ifstream in(kScenarios + "paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = ss.str();
  for (const RangeCase& c : kOutOfRange) {
    SCOPED_TRACE(c.to);
    std::string text = base;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, std::strlen(c.from), c.to);
    // The stand-in "xleader" turns the original leader line into an error of
    // its own: drop it when a case replaces the leader.
    const size_t x = text.find("xleader { paper {");
    if (x != std::string::npos) text.erase(x, text.find('\n', x) - x);
    try {
      LoadScenarioText(text, "range.pbtxt");
      ADD_FAILURE() << "loaded without error";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("range.pbtxt:", 0), 0u) << msg;
      EXPECT_NE(msg.find(std::string(": ") + c.field + ":"), std::string::npos) << msg;
    }
  }
}

TEST(ScenarioLoaderTest, DrydenTurbulenceLoadsPerVehicleFromTheSeed) {
  std::ifstream in(kScenarios + "paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const char* paper = "disturbance { paper { amplitude_mps2: 0.2 omega_radps: 0.5 } }";
  const size_t at = text.find(paper);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen(paper), "disturbance { dryden { level: LIGHT altitude_m: 100 seed: 5 } }");
  const LoadedScenario a = LoadScenarioText(text, "dryden.pbtxt");
  const LoadedScenario b = LoadScenarioText(text, "dryden.pbtxt");
  ASSERT_GE(a.scenario.vehicles.size(), 2u);
  const auto& d1 = a.scenario.vehicles[0].disturbance;
  const auto& d2 = a.scenario.vehicles[1].disturbance;
  // Each vehicle its own turbulence; the same file gives the same numbers.
  EXPECT_NE(d1->Evaluate(3.0), d2->Evaluate(3.0));
  EXPECT_EQ(d1->Evaluate(3.0), b.scenario.vehicles[0].disturbance->Evaluate(3.0));
  // Light turbulence at 100 m: sigma_w = 1.5 knots, gains about 3.5/s on z:
  // a few m/s^2, nothing like the paper's 0.2.
  double peak = 0.0;
  for (int k = 0; k < 10000; ++k) peak = std::max(peak, std::abs(d1->Evaluate(k * 0.01).z()));
  EXPECT_GT(peak, 0.5);
  EXPECT_LT(peak, 30.0);
}

TEST(ScenarioLoaderTest, AFolderIsNotAScenario) {
  try {
    LoadScenarioFile(kScenarios);
    ADD_FAILURE() << "a folder loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarm::engine
