// Closed loops the paper does not fly, in the in-process engine: the paper
// scenario with the WIND and BODY formation frames, a helix and a waypoint
// leader, the boundary-layer SMC, both super-twisting schemes, and per-vehicle LPF cut-offs. Each must
// converge: starting 14-26 m off (the smallest initial |e| of a vehicle in
// these cases), every error component over the last 20% of the run stays
// below 0.25 m (more than 50 times less; the paper's own run reaches 0.08 m),
// and the run never leaves the plant's domain.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/loop/engine.h"
#include "engine/outputs/output.h"
#include "engine/outputs/summary.h"
#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {
namespace {

std::string PaperText() {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const std::string kPaperLeader =
    "leader { paper { x0_m: 80 vx_mps: 45 y_amplitude_m: 20 y_omega_radps: 0.1 gamma_rad: 0.087266462599716474 "
    "z0_m: -100 } }";

struct Case {
  const char* name;
  std::string text;
  const char* controller;  // "" keeps LPF_SMC
};

std::vector<Case> Cases() {
  const std::string paper = PaperText();
  return {
      {"wind_frame", Replace(paper, "frame: COURSE", "frame: WIND"), ""},
      // BODY with the leader rolling (without roll it is the WIND frame).
      {"body_frame",
       Replace(Replace(paper, "frame: COURSE", "frame: BODY"), kPaperLeader,
               kPaperLeader.substr(0, kPaperLeader.size() - 1) + "roll_rad { sin { amplitude: 0.2 omega_radps: 0.1 } } }"),
       ""},
      {"helix_leader",
       Replace(paper, kPaperLeader,
               "leader { helix { center_m: [80, 600, -100] radius_m: 600 horizontal_speed_mps: 45 gamma_rad: 0.03 "
               "direction: 1 phase_rad: -1.5707963267948966 } }"),
       ""},
      {"waypoint_leader",
       Replace(paper, kPaperLeader,
               "leader { waypoints { waypoint { t_s: 0 position_m: [80, 20, -100] } "
               "waypoint { t_s: 40 position_m: [1880, 200, -180] } waypoint { t_s: 80 position_m: [3680, -100, -260] } "
               "waypoint { t_s: 100 position_m: [4580, 0, -300] } } }"),
       ""},
      {"sat_smc", paper, "sat_smc"},
      {"super_twisting", paper, "super_twisting"},
      {"implicit_super_twisting", paper, "implicit_super_twisting"},
      {"per_vehicle_zeta",
       Replace(Replace(paper, "velocity_mps: [40, 10, 0]", "velocity_mps: [40, 10, 0] zeta: 2.0"),
               "velocity_mps: [40, -5, 0]", "velocity_mps: [40, -5, 0] zeta: 0.5"),
       ""},
  };
}

class ClosedLoopTest : public ::testing::TestWithParam<size_t> {};

TEST_P(ClosedLoopTest, TheFormationConverges) {
  const Case c = Cases()[GetParam()];
  SCOPED_TRACE(c.name);
  LoadedScenario s = LoadScenarioText(c.text, std::string(c.name) + ".pbtxt");
  if (*c.controller) {
    core::ControllerType type;
    ASSERT_TRUE(core::ParseControllerName(c.controller, &type));
    OverrideController(&s, type);
  }
  std::vector<StepRecord> records;
  Engine engine(s.scenario);
  ASSERT_NO_THROW(engine.Run([&](const StepRecord& r) { records.push_back(r); }));
  ASSERT_EQ(records.size(), 10001u);
  double initial = 1e300;
  for (const VehicleSample& v : records.front().vehicles) initial = std::min(initial, v.e_m.norm());
  const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario));
  RecordProperty("max_abs_e_tail_m", std::to_string(sum.max_abs_e_tail_m));
  std::printf("%s: initial min |e| %.1f m, max |e| over 80-100 s %.4f m, RMS 60-100 s %.4f m, TV(tau) %.3f\n", c.name,
              initial, sum.max_abs_e_tail_m, sum.rms_e_steady_m, sum.mean_tv_tau_per_s);
  EXPECT_GT(initial, 10.0);
  EXPECT_LT(sum.max_abs_e_tail_m, 0.25);
  EXPECT_TRUE(std::isfinite(sum.mean_tv_tau_per_s));
}

INSTANTIATE_TEST_SUITE_P(BeyondThePaper, ClosedLoopTest, ::testing::Range<size_t>(0, 8),
                         [](const ::testing::TestParamInfo<size_t>& info) { return Cases()[info.param].name; });

// Remark 2: in the paper scenario the filtered robust term tau^f tends to
// minus the disturbance as it acts on the vehicle, R_i b_i (NED). The plant
// obeys p'' = tau + R b (Eqs. 9, 10), so R b is measured from the positions
// alone: p'' by central differences over one control period, minus tau (the
// method is checked: the RMS of R b it finds is the disturbance's own,
// |b| = 0.2 sqrt(3) |cos 0.5 t|, RMS 0.2 sqrt(3/2) = 0.245 m/s^2, as R is a
// rotation). THEN over 60-100 s the residual tau^f + R b, which is what the
// sliding surface still sees (e^c'' + kd e^c' + kp e^c), is below a quarter
// of R b itself, on every vehicle and axis together (measured: 0.098).
TEST(RemarkTwoTest, TheFilteredRobustTermCancelsTheDisturbance) {
  LoadedScenario s = LoadScenarioText(PaperText(), "paper.pbtxt");
  std::vector<StepRecord> r;
  Engine engine(s.scenario);
  engine.Run([&](const StepRecord& rec) { r.push_back(rec); });
  const double dt = s.scenario.timing.control_period_s;
  double residual_sq = 0.0, disturbance_sq = 0.0;
  long count = 0;
  for (size_t k = 1; k + 1 < r.size(); ++k) {
    if (r[k].t_s < 60.0) continue;
    for (size_t i = 0; i < r[k].vehicles.size(); ++i) {
      const core::Vec3 p_ddot = (r[k + 1].vehicles[i].p_m - 2.0 * r[k].vehicles[i].p_m + r[k - 1].vehicles[i].p_m) / (dt * dt);
      // tau is held over [t_k, t_k+1]: the central difference sees the mean of steps k-1 and k.
      const core::Vec3 tau = 0.5 * (r[k - 1].vehicles[i].tau_mps2 + r[k].vehicles[i].tau_mps2);
      const core::Vec3 tau_f = 0.5 * (r[k - 1].vehicles[i].tau_f_mps2 + r[k].vehicles[i].tau_f_mps2);
      const core::Vec3 rb = p_ddot - tau;
      residual_sq += (tau_f + rb).squaredNorm();
      disturbance_sq += rb.squaredNorm();
      ++count;
    }
  }
  const double ratio = std::sqrt(residual_sq / disturbance_sq);
  std::printf("Remark 2: RMS(tau_f + R b) / RMS(R b) over 60-100 s = %.4f\n", ratio);
  RecordProperty("remark2_ratio", std::to_string(ratio));
  EXPECT_NEAR(std::sqrt(disturbance_sq / count), 0.2 * std::sqrt(1.5), 0.01);
  EXPECT_LT(ratio, 0.25);
}

// ---- Imperfect networks and lost vehicles (docs/network.md) ------------------

Summary RunShipped(const std::string& name, std::vector<StepRecord>* out = nullptr) {
  const LoadedScenario s = LoadScenarioFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name);
  std::vector<StepRecord> records;
  Engine(s.scenario).Run([&](const StepRecord& r) { records.push_back(r); });
  SummaryOptions o;
  o.network = &s.scenario.network;
  o.graph = s.scenario.graph.get();
  o.leader_max_age_steps = s.scenario.network.leader_max_age_steps;
  const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario), o);
  if (out != nullptr) *out = std::move(records);
  return sum;
}

TEST(NetworkClosedLoopTest, TheFormationFliesOnAcrossA50MsLinkLosingOneMessageInFive) {
  // paper_lossy: every vehicle link 50 ms late, 20% loss. The paper's
  // figures (RMS e 60-100 s 3.5 cm, max |e| 80-100 s 8 cm) hold within a
  // few millimetres: the delay is 5 of the controller's 4 s time constant.
  const Summary sum = RunShipped("paper_lossy.pbtxt");
  std::printf("paper_lossy: RMS %.4f m, max tail %.4f m, delivered %llu, lost %llu, edge drops %llu\n",
              sum.rms_e_steady_m, sum.max_abs_e_tail_m, static_cast<unsigned long long>(sum.network.delivered),
              static_cast<unsigned long long>(sum.network.lost), static_cast<unsigned long long>(sum.network.edge_drops));
  EXPECT_TRUE(sum.network.impaired);
  EXPECT_EQ(sum.network.survivors.size(), 5u);
  EXPECT_LT(sum.rms_e_steady_m, 0.05);
  EXPECT_LT(sum.max_abs_e_tail_m, 0.12);
  // 10 directed links x 10001 steps, one in five lost (binomial: +-1%), plus 5 perfect leader links.
  const double vehicle_links = static_cast<double>(sum.network.lost) / (10.0 * 10001.0);
  EXPECT_NEAR(vehicle_links, 0.2, 0.01);
  EXPECT_EQ(sum.network.late, 0u);  // no jitter: never out of order
}

TEST(NetworkClosedLoopTest, SurvivorsHoldFormationWhileVehicle3IsLostAndItRejoins) {
  std::vector<StepRecord> rec;
  const Summary sum = RunShipped("paper_vehicle_loss.pbtxt", &rec);
  // Vehicles 1, 2, 4 and 5 fly on: their RMS error over 60-100 s stays at the paper's 3.5 cm.
  EXPECT_EQ(sum.network.survivors, (std::vector<int>{1, 2, 4, 5}));
  EXPECT_LT(sum.rms_e_steady_m, 0.05);
  EXPECT_LT(sum.max_abs_e_tail_m, 0.12);
  // Its neighbours 1, 2 and 5 drop its edge one age limit (0.1 s) after it fails.
  ASSERT_EQ(sum.network.faults.size(), 2u);
  EXPECT_EQ(sum.network.faults[0].kind, "fail");
  EXPECT_NEAR(sum.network.faults[0].detect_s, 0.1, 1e-9);
  EXPECT_EQ(sum.network.edge_drops, 3u);
  EXPECT_EQ(sum.network.edge_recoveries, 3u);
  // Failed from 40 s to 70 s: no samples; it rejoins 250 m behind (the plant
  // held its last command for 30 s) and closes to under 2 m by 100 s.
  EXPECT_TRUE(IsInactive(rec[4000].vehicles[2]));
  EXPECT_TRUE(IsInactive(rec[6999].vehicles[2]));
  EXPECT_FALSE(IsInactive(rec[7000].vehicles[2]));
  EXPECT_EQ(rec[5000].links[2].mode, static_cast<uint8_t>(core::VehicleMode::kFailed));
  EXPECT_GT(rec[7000].vehicles[2].e_m.norm(), 100.0);
  EXPECT_LT(rec.back().vehicles[2].e_m.norm(), 2.0);
  // Without 3 the graph splits (5's only neighbour is 3): warned.
  ASSERT_EQ(sum.network.warnings.size(), 1u);
  EXPECT_NE(sum.network.warnings[0].find("split"), std::string::npos);
  EXPECT_NEAR(sum.network.split_s, 30.0, 0.02);
}

}  // namespace
}  // namespace swarm::engine

namespace swarm::engine {
namespace {

// Issue 15's goal at the paper's 10 ms period on the paper scenario: RMS
// error under 1 cm over 60-100 s and TV(tau) under 0.1 per s. The implicit
// super-twisting meets both (measured 7.5 mm and 0.065 /s; the disturbance
// alone asks for about 0.064 /s); the explicit one is 20 times more precise
// but varies its control 60 times more (docs/conventions.md).
TEST(ControllerGoalTest, ImplicitSuperTwistingMeetsBothTargetsAndTheExplicitOneOnlyPrecision) {
  for (const char* name : {"implicit_super_twisting", "super_twisting"}) {
    SCOPED_TRACE(name);
    LoadedScenario s = LoadScenarioText(PaperText(), "paper.pbtxt");
    core::ControllerType type;
    ASSERT_TRUE(core::ParseControllerName(name, &type));
    OverrideController(&s, type);
    std::vector<StepRecord> records;
    Engine(s.scenario).Run([&](const StepRecord& r) { records.push_back(r); });
    const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario));
    EXPECT_LT(sum.rms_e_steady_m, 0.01);
    if (type == core::ControllerType::kImplicitSuperTwisting) {
      EXPECT_LT(sum.mean_tv_tau_per_s, 0.1);
    } else {
      EXPECT_GT(sum.mean_tv_tau_per_s, 1.0);  // the sampling chatter of the explicit scheme
    }
  }
}

// ---- Sensors (core/sensors.h, docs/sensors.md) --------------------------------

// GIVEN the paper scenario with an empty sensors block WHEN run THEN it is
// the paper's run bit for bit (perfect sensors).
// GIVEN the same accelerometer bias b = 0.02 m/s^2 down on every vehicle
// THEN each vehicle's steady error is the offset the second-order surface
// predicts: s = e'' + b + kd e' + kp e held at 0 gives e_z = -b / kp =
// -0.32 m (kp = 0.0625; every vehicle the same, so the coupling (H e) adds
// nothing), within 10 % (measured -0.30 to -0.31: the cosine disturbance's
// residue), and no offset along x.
// GIVEN paper_sensors (RTK GNSS at 10 Hz, a biased MEMS accelerometer) THEN
// the logged error is the true one (exactly p - p_d of the true position),
// the noise costs precision and smoothness (RMS error and TV(tau) above the
// perfect run's), and the formation stays within 1 m.
TEST(SensorsClosedLoopTest, PerfectSensorsChangeNothingABiasGivesThePredictedOffsetAndTheTruthIsLogged) {
  const auto run = [](const std::string& text, std::vector<StepRecord>* out) {
    const LoadedScenario s = LoadScenarioText(text, "sensors.pbtxt");
    std::vector<StepRecord> records;
    Engine(s.scenario).Run([&](const StepRecord& r) { records.push_back(r); });
    const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario));
    *out = std::move(records);
    return sum;
  };
  const auto with = [](const std::string& block) {
    std::string text = PaperText();
    text.replace(text.find("timing {"), 8, block + " timing {");
    return text;
  };
  std::vector<StepRecord> perfect, empty, biased, noisy;
  const Summary sp = run(PaperText(), &perfect);
  run(with("sensors { seed: 4 }"), &empty);
  ASSERT_EQ(perfect.size(), empty.size());
  for (size_t k = 0; k < perfect.size(); k += 97) {
    for (size_t i = 0; i < perfect[k].vehicles.size(); ++i) {
      EXPECT_EQ(perfect[k].vehicles[i].tau_mps2, empty[k].vehicles[i].tau_mps2);
      EXPECT_EQ(perfect[k].vehicles[i].p_m, empty[k].vehicles[i].p_m);
    }
  }
  run(with("sensors { accel_bias_mps2: [0, 0, 0.02] }"), &biased);
  for (size_t i = 0; i < biased.front().vehicles.size(); ++i) {
    double ez = 0.0, ex = 0.0;
    long count = 0;
    for (const StepRecord& r : biased) {
      if (r.t_s < 60.0) continue;
      ez += r.vehicles[i].e_m.z();
      ex += r.vehicles[i].e_m.x();
      ++count;
    }
    EXPECT_NEAR(ez / count, -0.02 / 0.0625, 0.1 * 0.32) << "vehicle " << i + 1;
    EXPECT_LT(std::abs(ex / count), 0.02) << "vehicle " << i + 1;
  }
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper_sensors.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  const Summary sn = run(ss.str(), &noisy);
  for (const StepRecord& r : noisy) {
    for (const VehicleSample& v : r.vehicles) ASSERT_EQ(v.e_m, v.p_m - v.pd_m) << r.step;
  }
  EXPECT_GT(sn.rms_e_steady_m, sp.rms_e_steady_m);
  EXPECT_GT(sn.mean_tv_tau_per_s, sp.mean_tv_tau_per_s);
  EXPECT_LT(sn.max_abs_e_tail_m, 1.0);
}

// ---- Actuators (core/actuators.h, docs/actuators.md) ---------------------------

std::vector<StepRecord> RunText(const std::string& text, const char* controller, Summary* sum) {
  LoadedScenario s = LoadScenarioText(text, "actuators.pbtxt");
  if (*controller) {
    core::ControllerType type;
    EXPECT_TRUE(core::ParseControllerName(controller, &type));
    OverrideController(&s, type);
  }
  std::vector<StepRecord> records;
  Engine(s.scenario).Run([&](const StepRecord& r) { records.push_back(r); });
  *sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario));
  return records;
}

// The last time a limit cut some vehicle's command (tau_a != tau), -1: never.
double LastCut(const std::vector<StepRecord>& records) {
  double last = -1.0;
  for (const StepRecord& r : records) {
    for (const VehicleSample& v : r.vehicles) {
      if (v.tau_applied_mps2 != v.tau_mps2) last = r.t_s;
    }
  }
  return last;
}

// GIVEN the paper scenario with ideal actuators THEN nothing is ever cut
// (tau_a is tau, bit for bit, and no saturation time). GIVEN
// scenarios/paper_actuators.pbtxt (a small fixed-wing UAV's bounds and
// rates) THEN the LPF-SMC's initial transient is cut (it asks for more bank
// and bank rate than the vehicle has; measured: the first 0.5 s, 0.26 s per
// vehicle on average), nothing after the first 2 s, and the formation
// converges as well as with ideal actuators (tail error 0.079 m, ideal 0.08).
TEST(ActuatorsClosedLoopTest, IdealActuatorsCutNothingAndTheUavsLimitsOnlyCutTheTransient) {
  Summary ideal, limited;
  EXPECT_EQ(LastCut(RunText(PaperText(), "", &ideal)), -1.0);
  EXPECT_EQ(ideal.mean_saturated_s, 0.0);
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper_actuators.pbtxt");
  std::stringstream text;
  text << in.rdbuf();
  const double last = LastCut(RunText(text.str(), "", &limited));
  std::printf("paper_actuators: last cut at %.2f s, mean saturated %.2f s, tail error %.4f m (ideal %.4f)\n", last,
              limited.mean_saturated_s, limited.max_abs_e_tail_m, ideal.max_abs_e_tail_m);
  EXPECT_GE(last, 0.0);
  EXPECT_LT(last, 2.0);
  EXPECT_GT(limited.mean_saturated_s, 0.0);
  EXPECT_LT(limited.max_abs_e_tail_m, 0.25);
}

// GIVEN tight limits (30 deg of bank at 20 deg/s, n at 0.5 /s, (T-D)/m up
// to 2 m/s^2) and a super-twisting controller, whose integral term v winds
// up while the command is cut, THEN with the anti-windup (conditional
// integration) the formation settles within 0.1 m at least 5 s earlier
// than without (measured: explicit 31.9 s against 43.0 s, implicit 32.1 s
// against 42.8 s), and it converges either way.
TEST(ActuatorsClosedLoopTest, AntiWindupShortensTheSuperTwistingsRecoveryFromSaturation) {
  const auto tight = [](bool anti_windup) {
    return PaperText() + "actuators { bank_max_deg: 30 bank_rate_degps: 20 load_factor_rate_per_s: 0.5 "
                         "thrust_minus_drag_max_mps2: 2 anti_windup: " +
           std::string(anti_windup ? "true" : "false") + " }\n";
  };
  for (const char* controller : {"super_twisting", "implicit_super_twisting"}) {
    SCOPED_TRACE(controller);
    Summary on, off;
    RunText(tight(true), controller, &on);
    RunText(tight(false), controller, &off);
    std::printf("%s: settled at %.2f s with anti-windup, %.2f s without; saturated %.2f s, %.2f s\n", controller,
                on.settle_time_s, off.settle_time_s, on.mean_saturated_s, off.mean_saturated_s);
    ASSERT_GE(on.settle_time_s, 0.0);
    ASSERT_GE(off.settle_time_s, 0.0);
    EXPECT_LT(on.settle_time_s, off.settle_time_s - 5.0);
    EXPECT_LT(on.max_abs_e_tail_m, 0.25);
  }
}

// ---- Wind fixed in NED (core/wind_field.h, docs/wind.md) -----------------------

// GIVEN scenarios/paper_wind.pbtxt (a steady 8 m/s crosswind, and a 1.5 m/s
// downward 1-cosine gust whose front lies across the north axis at 1500 m)
// THEN every vehicle meets the gust where the front is, at its own time:
// its vertical acceleration (second differences of its logged position)
// first exceeds 1 m/s^2 within 10 m past the front (the gust's rise: about
// 4 m to get there; measured 4.4-7.0 m), the vehicles further back later;
// and the formation holds within 0.25 m over the tail (measured 0.113 m;
// 0.080 m in still air).
TEST(WindClosedLoopTest, EachVehicleMeetsTheGustWhereItsFrontIsAndTheFormationHolds) {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper_wind.pbtxt");
  std::stringstream text;
  text << in.rdbuf();
  Summary sum;
  const std::vector<StepRecord> records = RunText(text.str(), "", &sum);
  ASSERT_EQ(records.size(), 10001u);
  EXPECT_LT(sum.max_abs_e_tail_m, 0.25);
  const double period = 0.01;
  std::vector<double> met_at(records.front().vehicles.size(), -1.0);
  for (size_t i = 0; i < met_at.size(); ++i) {
    for (size_t k = 2000; k + 1 < records.size(); ++k) {  // from 20 s: converged, before the front
      const double a_z = (records[k + 1].vehicles[i].p_m.z() - 2.0 * records[k].vehicles[i].p_m.z() +
                          records[k - 1].vehicles[i].p_m.z()) /
                         (period * period);
      if (std::abs(a_z) > 1.0) {
        const double north = records[k].vehicles[i].p_m.x();
        EXPECT_GE(north, 1500.0) << "vehicle " << i + 1;
        EXPECT_LE(north, 1510.0) << "vehicle " << i + 1;
        met_at[i] = records[k].t_s;
        break;
      }
    }
    ASSERT_GT(met_at[i], 0.0) << "vehicle " << i + 1 << " never felt the gust";
  }
  // Vehicle 1 flies at the leader's station, 2 and 3 40 m behind, 4 and 5 80 m.
  EXPECT_LT(met_at[0], met_at[1]);
  EXPECT_LT(met_at[1], met_at[3]);
  EXPECT_LT(met_at[2], met_at[4]);
}

}  // namespace
}  // namespace swarm::engine
