// Section 4 of the paper in the in-process engine: the proposed LPF-SMC holds
// the formation, chatters far less than the unfiltered SMC of Reference [18]
// (erratum 10), and is far more accurate than PD alone. Also determinism, and
// decentralization: an agent's coupled error ignores non-neighbours.
//
// The figures are printed (and recorded as test properties) for the docs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/chattering.h"
#include "engine/loop/engine.h"
#include "engine/outputs/summary.h"
#include "engine/scenario/scenario_loader.h"
#include "test_util.h"

namespace swarm::engine {
namespace {

const std::string kPaper = std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt";

std::vector<StepRecord> RunPaper(core::ControllerType type) {
  LoadedScenario s = LoadScenarioFile(kPaper);
  OverrideController(&s, type);
  std::vector<StepRecord> records;
  Engine engine(s.scenario);  // holds a reference: s outlives the run
  engine.Run([&](const StepRecord& r) { records.push_back(r); });
  return records;
}

// One run per controller per process (the tests below share them).
const std::vector<StepRecord>& Records(core::ControllerType type) {
  static std::map<core::ControllerType, std::vector<StepRecord>> cache;
  auto it = cache.find(type);
  if (it == cache.end()) it = cache.emplace(type, RunPaper(type)).first;
  return it->second;
}

// The figures of Section 4, computed here directly from the records (and
// compared with engine/outputs/summary.h's below).
struct Figures {
  double max_abs_e_80_100_m = 0.0;   // every component of every vehicle, t in [80, 100]
  double rms_e_60_100_m = 0.0;       // all components, t in [60, 100]
  double mean_tv_tau_60_100 = 0.0;   // TV of tau per second, mean over vehicles and axes
};

Figures Measure(const std::vector<StepRecord>& rec, double dt_s) {
  Figures f;
  const size_t n = rec.front().vehicles.size();
  double sum_sq = 0.0;
  long count = 0;
  std::vector<std::vector<double>> tau(3 * n);
  for (const StepRecord& r : rec) {
    for (size_t i = 0; i < n; ++i) {
      const VehicleSample& v = r.vehicles[i];
      if (r.t_s >= 80.0 - 1e-9) f.max_abs_e_80_100_m = std::max(f.max_abs_e_80_100_m, v.e_m.cwiseAbs().maxCoeff());
      if (r.t_s >= 60.0 - 1e-9) {
        sum_sq += v.e_m.squaredNorm();
        count += 3;
        for (int a = 0; a < 3; ++a) tau[3 * i + a].push_back(v.tau_mps2[a]);
      }
    }
  }
  f.rms_e_60_100_m = std::sqrt(sum_sq / count);
  for (const auto& x : tau) f.mean_tv_tau_60_100 += core::TotalVariationPerSecond(x, dt_s) / tau.size();
  return f;
}

void Print(const char* name, const Figures& f) {
  std::printf("[paper figures] %-8s max|e| 80-100 s = %.4f m, RMS e 60-100 s = %.4f m, "
              "mean TV(tau) 60-100 s = %.4f m/s^2/s\n",
              name, f.max_abs_e_80_100_m, f.rms_e_60_100_m, f.mean_tv_tau_60_100);
  std::fflush(stdout);
  const std::string p = std::string(name) + "_";
  ::testing::Test::RecordProperty(p + "max_abs_e_80_100_m", std::to_string(f.max_abs_e_80_100_m));
  ::testing::Test::RecordProperty(p + "rms_e_60_100_m", std::to_string(f.rms_e_60_100_m));
  ::testing::Test::RecordProperty(p + "mean_tv_tau_60_100", std::to_string(f.mean_tv_tau_60_100));
}

constexpr double kDt = 0.01;

TEST(PaperReproductionTest, RecordsCoverTheHorizon) {
  const std::vector<StepRecord>& r = Records(core::ControllerType::kLpfSmc);
  ASSERT_EQ(r.size(), 10001u);  // steps 0..10000 at 10 ms
  EXPECT_EQ(r.front().t_s, 0.0);
  EXPECT_NEAR(r.back().t_s, 100.0, 1e-9);
  for (const StepRecord& s : r) {
    ASSERT_EQ(s.vehicles.size(), 5u);
    for (const VehicleSample& v : s.vehicles) ASSERT_LT((v.e_m - (v.p_m - v.pd_m)).norm(), 1e-9);  // Eq. (26)
  }
  // The vehicles start far from their slots (Eq. 63 vs 62): tens of metres.
  double e0 = 0.0;
  for (const VehicleSample& v : r.front().vehicles) e0 = std::max(e0, v.e_m.norm());
  EXPECT_GT(e0, 10.0);
}

TEST(PaperReproductionTest, RecordedCoupledErrorsAreEq46) {
  // The engine wires each agent to its neighbours' errors: at every logged
  // step, e^c_i = sum_j H_ij e_j (Eq. 46) across the records, and tau = tau_s + tau_f.
  const LoadedScenario ls = LoadScenarioFile(kPaper);
  const Eigen::MatrixXd h = ls.scenario.graph->H();
  for (core::ControllerType t : {core::ControllerType::kLpfSmc, core::ControllerType::kSmc}) {
    for (const StepRecord& r : Records(t)) {
      for (int i = 0; i < 5; ++i) {
        core::Vec3 ec = core::Vec3::Zero();
        for (int j = 0; j < 5; ++j) ec += h(i, j) * r.vehicles[j].e_m;
        // |e| <= ~100 m early on: round-off of the 4-term sums ~1e-13
        ASSERT_LT((r.vehicles[i].ec_m - ec).norm(), 1e-10) << "t = " << r.t_s << " vehicle " << i + 1;
        const VehicleSample& v = r.vehicles[i];
        ASSERT_LT((v.tau_mps2 - (v.tau_s_mps2 + v.tau_f_mps2)).norm(), 1e-12) << "t = " << r.t_s;
      }
    }
  }
}

TEST(PaperReproductionTest, LpfSmcHoldsTheFormation) {
  // GIVEN Section 4 with the proposed LPF-SMC
  const Figures f = Measure(Records(core::ControllerType::kLpfSmc), kDt);
  Print("lpf_smc", f);
  // THEN every error component stays within 0.15 m over 80-100 s, and the RMS
  // over 60-100 s is below 0.06 m (Figure 5 shows the errors at zero on the
  // plot's metre scale; these bounds leave about a factor 2 over our run).
  EXPECT_LT(f.max_abs_e_80_100_m, 0.15);
  EXPECT_LT(f.rms_e_60_100_m, 0.06);
}

TEST(PaperReproductionTest, LpfSmcChattersFarLessThanSmc) {
  // GIVEN the proposed controller and the unfiltered baseline (erratum 10)
  const Figures lpf = Measure(Records(core::ControllerType::kLpfSmc), kDt);
  const Figures smc = Measure(Records(core::ControllerType::kSmc), kDt);
  Print("lpf_smc", lpf);
  Print("smc", smc);
  std::printf("[paper figures] TV(tau) ratio smc / lpf_smc = %.1f\n", smc.mean_tv_tau_60_100 / lpf.mean_tv_tau_60_100);
  // THEN the LPF-SMC's control varies at least 50 times less (Figure 7: smooth vs chattering)
  EXPECT_GE(smc.mean_tv_tau_60_100, 50.0 * lpf.mean_tv_tau_60_100);
  // AND the baseline, being robust too, also holds the formation (Section 4:
  // "both controllers completely compensate for the added input disturbance")
  EXPECT_LT(smc.max_abs_e_80_100_m, 0.15);
}

TEST(PaperReproductionTest, LpfSmcIsFarMoreAccurateThanPd) {
  // GIVEN the same smooth term without the robust part (PD)
  const Figures lpf = Measure(Records(core::ControllerType::kLpfSmc), kDt);
  const Figures pd = Measure(Records(core::ControllerType::kPd), kDt);
  Print("lpf_smc", lpf);
  Print("pd", pd);
  std::printf("[paper figures] RMS e ratio pd / lpf_smc = %.1f\n", pd.rms_e_60_100_m / lpf.rms_e_60_100_m);
  // THEN the disturbance of Eq. (65) leaves PD with an error at least 5 times larger
  EXPECT_GE(pd.rms_e_60_100_m, 5.0 * lpf.rms_e_60_100_m);
}

TEST(PaperReproductionTest, SummaryAgreesWithTheseFigures) {
  // engine/outputs/summary.h's windows [0.6 H, H] and [0.8 H, H] are 60-100 s and 80-100 s here.
  for (core::ControllerType t : {core::ControllerType::kLpfSmc, core::ControllerType::kSmc}) {
    const std::vector<StepRecord>& r = Records(t);
    const Figures f = Measure(r, kDt);
    const Summary s = Summarize(r, kDt);
    EXPECT_NEAR(s.max_abs_e_tail_m, f.max_abs_e_80_100_m, 1e-15);
    EXPECT_NEAR(s.rms_e_steady_m, f.rms_e_60_100_m, 1e-12);
    EXPECT_NEAR(s.mean_tv_tau_per_s, f.mean_tv_tau_60_100, 1e-9 * f.mean_tv_tau_60_100);
  }
}

bool BitwiseEqual(const core::Vec3& a, const core::Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

TEST(PaperReproductionTest, RunsAreDeterministic) {
  // GIVEN two independent runs of the same scenario (fresh engines)
  const std::vector<StepRecord> a = RunPaper(core::ControllerType::kLpfSmc);
  const std::vector<StepRecord> b = RunPaper(core::ControllerType::kLpfSmc);
  // THEN every logged number is bitwise identical
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].step, b[k].step);
    ASSERT_EQ(std::memcmp(&a[k].t_s, &b[k].t_s, sizeof(double)), 0);
    ASSERT_EQ(a[k].vehicles.size(), b[k].vehicles.size());
    for (size_t i = 0; i < a[k].vehicles.size(); ++i) {
      const VehicleSample &x = a[k].vehicles[i], &y = b[k].vehicles[i];
      for (size_t sig = 0; sig < kSignalCount; ++sig) {
        ASSERT_TRUE(BitwiseEqual(SignalOf(x, sig), SignalOf(y, sig)))
            << "step " << k << " vehicle " << i + 1 << " signal " << kSignals[sig].column;
      }
    }
  }
}

// ---- Decentralization ----------------------------------------------------------

core::ErrorTriple RandomTriple(test::Random* rng) {
  const auto v = [&](double s) { return core::Vec3(rng->Uniform(-s, s), rng->Uniform(-s, s), rng->Uniform(-s, s)); };
  return {v(20.0), v(3.0), v(0.5)};
}

// What the engine (and an agent process) does: pick the neighbours' errors
// from what is received, in the agent's order.
core::ControlResult ControlWith(const core::Agent& agent, const core::TrackResult& own,
                                const std::vector<core::ErrorTriple>& fleet, const core::Measurement& m) {
  std::vector<core::ErrorTriple> nb;
  for (int j : agent.neighbour_indices()) nb.push_back(fleet[j]);
  return agent.Control(core::ControllerState(), own, nb, m);
}

TEST(DecentralizationTest, NonNeighboursDoNotAffectTheCoupledError) {
  const LoadedScenario ls = LoadScenarioFile(kPaper);
  const core::Scenario& s = ls.scenario;
  const core::Graph& g = *s.graph;
  const int n = static_cast<int>(s.vehicles.size());
  const core::LeaderBroadcast leader = core::MakeBroadcast(s.leader->Evaluate(5.0), s.frame);
  test::Random rng(314159);
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE("agent " + std::to_string(i + 1));
    // GIVEN agent i as built for the engine, a measurement and fleet-wide errors
    const core::Agent agent = MakeAgent(s, i);
    EXPECT_EQ(agent.neighbour_indices(), g.neighbours(i));
    core::Measurement m;
    m.p_m = s.vehicles[i].p0_m;
    m.v_mps = s.vehicles[i].v0_mps;
    m.chi_rad = std::atan2(m.v_mps.y(), m.v_mps.x());
    core::TrackResult own = agent.Track(m, leader);
    std::vector<core::ErrorTriple> fleet(n);
    for (int j = 0; j < n; ++j) fleet[j] = RandomTriple(&rng);
    own.error = fleet[i];
    const core::ControlResult base = ControlWith(agent, own, fleet, m);
    // AND the coupled error is row i of (H kron I3) E (Eq. 46)
    core::Vec3 row = core::Vec3::Zero();
    for (int j = 0; j < n; ++j) row += g.H()(i, j) * fleet[j].e;
    EXPECT_LT((base.coupled.e - row).norm(), 1e-12);
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      // WHEN vehicle j's error changes
      std::vector<core::ErrorTriple> changed = fleet;
      const core::ErrorTriple delta = RandomTriple(&rng);
      changed[j].e += delta.e;
      changed[j].e_dot += delta.e_dot;
      changed[j].e_ddot += delta.e_ddot;
      const core::ControlResult r = ControlWith(agent, own, changed, m);
      if (g.weight(i, j) == 0.0) {
        // THEN for a non-neighbour nothing changes, bit for bit
        EXPECT_TRUE(BitwiseEqual(r.coupled.e, base.coupled.e)) << "non-neighbour " << j + 1;
        EXPECT_TRUE(BitwiseEqual(r.coupled.e_dot, base.coupled.e_dot));
        EXPECT_TRUE(BitwiseEqual(r.coupled.e_ddot, base.coupled.e_ddot));
        EXPECT_TRUE(BitwiseEqual(r.out.tau_mps2, base.out.tau_mps2));
      } else {
        // AND for a neighbour it moves by -a_ij delta (Eq. 28), so the check can fail
        EXPECT_LT((r.coupled.e - (base.coupled.e - g.weight(i, j) * delta.e)).norm(), 1e-12) << "neighbour " << j + 1;
        EXPECT_LT((r.coupled.e_ddot - (base.coupled.e_ddot - g.weight(i, j) * delta.e_ddot)).norm(), 1e-12);
      }
    }
  }
  // Figure 3: vehicle 4 hears only vehicle 2, vehicle 5 only vehicle 3.
  EXPECT_EQ(MakeAgent(s, 3).neighbour_indices(), std::vector<int>{1});
  EXPECT_EQ(MakeAgent(s, 4).neighbour_indices(), std::vector<int>{2});
}

TEST(DecentralizationTest, AgentUsesOnlyTheErrorsItIsGiven) {
  // GIVEN a hand-built agent with one neighbour (core::Agent directly)
  core::Clearance cl;
  cl.axis[0] = core::Signal(-40.0);
  const auto controller = std::make_shared<core::LpfSmc>(0.0625, 0.5, 1.0, 1.0, 0.01);
  const core::Agent agent(cl, 1.0, {{2.0, {}}}, {7}, controller);
  core::TrackResult own;
  own.error.e = core::Vec3(1, 0, 0);
  core::Measurement m;
  m.v_mps = core::Vec3(45, 0, 0);
  core::ErrorTriple nb;
  nb.e = core::Vec3(0.5, 0, 0);
  // THEN e^c = lambda e_i + a_ij (e_i - e_j) = 1 + 2 (1 - 0.5) = 2
  const core::ControlResult r = agent.Control(core::ControllerState(), own, {nb}, m);
  EXPECT_LT((r.coupled.e - core::Vec3(2, 0, 0)).norm(), 1e-15);
  EXPECT_EQ(agent.neighbour_indices(), std::vector<int>{7});
}

}  // namespace
}  // namespace swarm::engine
