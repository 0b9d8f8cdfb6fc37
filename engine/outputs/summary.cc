#include "engine/outputs/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace swarm::engine {

namespace {

void AddEvent(NetworkFigures* nf, double t, int vehicle, const char* what, int neighbour = 0) {
  ++nf->events_total;
  nf->events.push_back({t, vehicle, what, neighbour});
}

std::string Seconds(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", t);
  return b;
}

}  // namespace

LiveGraphInputs LiveGraphInputsOf(const StepRecord& r, long leader_max_age_steps) {
  const size_t n = r.links.size();
  LiveGraphInputs in;
  in.controls.resize(n);
  in.fresh.resize(n);
  in.dropped.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const VehicleLinks& l = r.links[i];
    in.controls[i] = l.mode == 0;
    in.fresh[i] = in.controls[i] && (leader_max_age_steps < 0 || l.leader_age_steps <= leader_max_age_steps);
    in.key += static_cast<char>('0' + in.controls[i] + 2 * in.fresh[i]);
    for (uint32_t j : l.dropped) {
      in.dropped[i].push_back(static_cast<int>(j) - 1);
      in.key += "," + std::to_string(j);
    }
    in.key += ';';
  }
  return in;
}

// What Summarizer keeps while the records stream by: per vehicle, running
// sums and the steady window's series of tau, u and tau_a (the chattering
// metrics need the whole window: a DFT over it); per edge, running sums; the
// network's running state. Every figure is accumulated in record order, as a
// pass over the stored records did, so the numbers are the same bit for bit.
struct Summarizer::State {
  struct Vehicle {
    VehicleFigures f;
    double sum_sq = 0.0;
    long count = 0;
    double last_outside = -1.0;
    bool ever_outside = false;
    bool survivor = true;
    long saturated_steps = 0;
    std::vector<double> tau[3], u[3], tau_a[3];
  };
  struct Edge {
    EdgeFigures f;
    double sq = 0.0;
    long count = 0;
  };
  // One fault of the scenario's faults block, followed as the records come.
  struct Fault {
    const core::Fault* spec = nullptr;
    FaultFigures ff;
    std::vector<std::pair<size_t, double>> detect;  // per neighbour (index): when it dropped the edge, -1: not yet
    long back = -1;         // the step it is back from (rejoin, freeze end), -1: never
    bool back_seen = false;  // a record at or after `back`
    double last_out = -1.0;
    bool active = false;
  };

  size_t n = 0;
  double period = 0.0;
  std::vector<std::pair<int, int>> edges;
  SummaryOptions o;
  Summary out;
  double eps = 1e-9;
  std::vector<Vehicle> vehicles;
  std::vector<Edge> edge_acc;
  size_t records = 0;
  double last_t = 0.0;
  bool links_impaired = false;  // some vehicle's mode was not "running" (a real-time loss)
  // Network (the records' links), as long as every record has them.
  bool network = true;
  std::vector<uint8_t> mode;
  std::vector<std::vector<uint32_t>> dropped;
  std::vector<bool> leader_lost;
  std::vector<VehicleLinks> last;
  std::vector<Fault> faults;
  // The live graph, when the graph is given.
  bool live_graph = false;
  bool live_first = true;
  std::string live_key;
  LiveGraph live;
  double first_split = -1, first_cut = -1, first_not_pd = -1;

  void AddVehicles(const StepRecord& r);
  void AddEdges(const StepRecord& r);
  void AddNetwork(const StepRecord& r);
  void AddLiveGraph(const StepRecord& r);
  void AddFaults(const StepRecord& r);
};

Summarizer::Summarizer(size_t vehicles, double control_period_s, double horizon_s,
                       std::vector<std::pair<int, int>> edges, const SummaryOptions& options)
    : st_(std::make_unique<State>()) {
  State& s = *st_;
  s.n = vehicles;
  s.period = control_period_s;
  s.edges = std::move(edges);
  s.o = options;
  s.out.steady_from_s = options.steady_from_s >= 0.0 ? options.steady_from_s : options.steady_from_fraction * horizon_s;
  s.out.tail_from_s = options.tail_from_s >= 0.0 ? options.tail_from_s : options.tail_from_fraction * horizon_s;
  s.out.band_m = options.band_m;
  s.vehicles.resize(vehicles);
  for (size_t i = 0; i < vehicles; ++i) s.vehicles[i].f.id = static_cast<int>(i + 1);
  for (const auto& [a, b] : s.edges) {
    SWARM_ASSERT(a >= 1 && b >= 1 && static_cast<size_t>(a) <= vehicles && static_cast<size_t>(b) <= vehicles);
    State::Edge e;
    e.f.a = a;
    e.f.b = b;
    s.edge_acc.push_back(e);
  }
  s.mode.assign(vehicles, 0);
  s.dropped.resize(vehicles);
  s.leader_lost.assign(vehicles, false);
  s.last.resize(vehicles);
  s.live_graph = options.graph != nullptr && static_cast<size_t>(options.graph->size()) == vehicles;
  if (options.network != nullptr) {
    using Kind = core::Fault::Kind;
    for (const core::Fault& f : options.network->faults) {
      if (f.kind != Kind::kFail && f.kind != Kind::kFreeze && f.kind != Kind::kRejoin) continue;
      State::Fault x;
      x.spec = &f;
      x.ff.kind = f.kind == Kind::kFail ? "fail" : (f.kind == Kind::kFreeze ? "freeze" : "rejoin");
      x.ff.vehicle = f.a + 1;
      x.ff.t_s = static_cast<double>(f.from) * control_period_s;
      if (f.kind != Kind::kRejoin) {
        for (const auto& [a, b] : s.edges) {
          if (a != x.ff.vehicle && b != x.ff.vehicle) continue;
          x.detect.push_back({static_cast<size_t>((a == x.ff.vehicle ? b : a) - 1), -1.0});
        }
      }
      x.back = f.kind == Kind::kRejoin ? f.from : f.to;
      s.faults.push_back(std::move(x));
    }
  }
}

Summarizer::~Summarizer() = default;

size_t Summarizer::records() const { return st_->records; }

const LiveGraph* Summarizer::live_graph() const {
  return st_->network && st_->live_graph && !st_->live_first ? &st_->live : nullptr;
}

void Summarizer::Add(const StepRecord& r) {
  State& s = *st_;
  SWARM_ASSERT(!finished_);
  SWARM_ASSERT(r.vehicles.size() == s.n);
  if (r.links.size() != s.n) s.network = false;  // records without links: no network figures
  ++s.records;
  s.last_t = r.t_s;
  s.AddVehicles(r);
  s.AddEdges(r);
  for (const VehicleLinks& l : r.links) s.links_impaired = s.links_impaired || l.mode != 0;
  if (!s.network) return;
  s.AddNetwork(r);
  if (s.live_graph) s.AddLiveGraph(r);
  s.AddFaults(r);
}

void Summarizer::State::AddVehicles(const StepRecord& r) {
  for (size_t i = 0; i < n; ++i) {
    Vehicle& x = vehicles[i];
    VehicleFigures& f = x.f;
    const VehicleSample& v = r.vehicles[i];
    if (IsInactive(v)) {
      x.last_outside = r.t_s;  // not settled while it does not control
      x.ever_outside = true;
      if (r.t_s >= out.steady_from_s - eps) x.survivor = false;
      continue;
    }
    f.peak_abs_tau_mps2 = std::max(f.peak_abs_tau_mps2, v.tau_mps2.cwiseAbs().maxCoeff());
    // Bit for bit: tau_a is tau itself unless a limit cut the command (core::Agent::Control).
    if (v.tau_applied_mps2 != v.tau_mps2) ++x.saturated_steps;
    if (v.e_m.cwiseAbs().maxCoeff() > o.band_m) {
      x.last_outside = r.t_s;
      x.ever_outside = true;
    }
    if (r.t_s >= out.tail_from_s - eps) f.max_abs_e_tail_m = std::max(f.max_abs_e_tail_m, v.e_m.cwiseAbs().maxCoeff());
    if (r.t_s >= out.steady_from_s - eps) {
      x.sum_sq += v.e_m.squaredNorm();
      x.count += 3;
      for (int a = 0; a < 3; ++a) {
        x.tau[a].push_back(v.tau_mps2[a]);
        x.u[a].push_back(v.u_mps2[a]);
        x.tau_a[a].push_back(v.tau_applied_mps2[a]);
      }
    }
  }
}

void Summarizer::State::AddEdges(const StepRecord& r) {
  for (Edge& e : edge_acc) {
    const size_t a = static_cast<size_t>(e.f.a - 1), b = static_cast<size_t>(e.f.b - 1);
    if (IsInactive(r.vehicles[a]) || IsInactive(r.vehicles[b])) continue;
    const core::Vec3 d = r.vehicles[a].e_m - r.vehicles[b].e_m;  // Eq. (27)
    if (r.t_s >= out.tail_from_s - eps) e.f.max_abs_tail_m = std::max(e.f.max_abs_tail_m, d.cwiseAbs().maxCoeff());
    if (r.t_s >= out.steady_from_s - eps) {
      e.sq += d.squaredNorm();
      e.count += 3;
    }
  }
}

// Every change of a vehicle's mode, dropped edges and leader age between
// consecutive steps.
void Summarizer::State::AddNetwork(const StepRecord& r) {
  NetworkFigures* nf = &out.network;
  const auto mode_name = [](uint8_t m) {
    static const char* names[] = {"running", "failed", "frozen", "no leader", "lost"};
    return m < 5 ? names[m] : "?";
  };
  for (size_t i = 0; i < n; ++i) {
    const VehicleLinks& l = r.links[i];
    const int id = static_cast<int>(i + 1);
    if (l.mode != mode[i] || (r.step == 0 && l.mode != 0)) AddEvent(nf, r.t_s, id, mode_name(l.mode));
    mode[i] = l.mode;
    if (l.mode != 0) continue;  // nothing is known of an inactive vehicle's links
    last[i] = l;
    for (uint32_t j : l.dropped) {
      if (std::find(dropped[i].begin(), dropped[i].end(), j) == dropped[i].end()) {
        ++nf->edge_drops;
        AddEvent(nf, r.t_s, id, "edge dropped", static_cast<int>(j));
      }
    }
    for (uint32_t j : dropped[i]) {
      if (std::find(l.dropped.begin(), l.dropped.end(), j) == l.dropped.end()) {
        ++nf->edge_recoveries;
        AddEvent(nf, r.t_s, id, "edge back", static_cast<int>(j));
      }
    }
    dropped[i] = l.dropped;
    const bool lost = o.leader_max_age_steps >= 0 && l.leader_age_steps > o.leader_max_age_steps;
    if (lost && !leader_lost[i]) {
      ++nf->leader_losses;
      AddEvent(nf, r.t_s, id, "leader lost");
    }
    if (!lost && leader_lost[i]) AddEvent(nf, r.t_s, id, "leader back");
    leader_lost[i] = lost;
  }
}

// The live graph at every step whose links changed: its connectivity, H's
// definiteness and who is cut off from the leader.
void Summarizer::State::AddLiveGraph(const StepRecord& r) {
  NetworkFigures* nf = &out.network;
  const LiveGraphInputs in = LiveGraphInputsOf(r, o.leader_max_age_steps);
  if (live_first || in.key != live_key) {
    live = AnalyzeLiveGraph(*o.graph, in.controls, in.dropped, in.fresh);
    nf->live_graph.push_back({r.t_s, live.vehicles, live.live_edges, static_cast<int>(live.cut_off.size()),
                              live.algebraic_connectivity, live.min_eig_h_sym});
    if (live_first || live.algebraic_connectivity < nf->min_algebraic_connectivity) {
      nf->min_algebraic_connectivity = live.algebraic_connectivity;
    }
    if (live_first || live.min_eig_h_sym < nf->min_eig_h_sym) nf->min_eig_h_sym = live.min_eig_h_sym;
    live_key = in.key;
    live_first = false;
  }
  if (IsSplit(live)) nf->split_s += period, first_split = first_split < 0 ? r.t_s : first_split;
  if (IsCutOff(live)) nf->cut_off_s += period, first_cut = first_cut < 0 ? r.t_s : first_cut;
  if (IsNotPositiveDefinite(live)) nf->not_pd_s += period, first_not_pd = first_not_pd < 0 ? r.t_s : first_not_pd;
}

// Per fault: when each neighbour dropped its edge to the faulty vehicle (its
// detection), and from its return whether its error stays within the band.
void Summarizer::State::AddFaults(const StepRecord& r) {
  for (Fault& x : faults) {
    const core::Fault& f = *x.spec;
    if (r.step >= f.from && (f.to < 0 || r.step < f.to)) {
      for (auto& [other, when] : x.detect) {
        if (when >= 0.0) continue;
        const VehicleLinks& l = r.links[other];
        if (l.mode == 0 &&
            std::find(l.dropped.begin(), l.dropped.end(), static_cast<uint32_t>(x.ff.vehicle)) != l.dropped.end()) {
          when = r.t_s - x.ff.t_s;
        }
      }
    }
    if (x.back >= 0 && r.step >= x.back) {
      x.back_seen = true;
      const VehicleSample& v = r.vehicles[static_cast<size_t>(f.a)];
      if (IsInactive(v) || v.e_m.cwiseAbs().maxCoeff() > o.band_m) {
        x.last_out = r.t_s;
      } else {
        x.active = true;
      }
    }
  }
}

Summary Summarizer::Finish() {
  State& s = *st_;
  SWARM_ASSERT(!finished_);
  finished_ = true;
  Summary out = std::move(s.out);
  if (s.records == 0) return Summary{};
  const double horizon = s.last_t, period = s.period, eps = s.eps;
  out.horizon_s = horizon;
  double sum_sq_all = 0.0;
  long count_all = 0;
  double sum_tv = 0, sum_tvu = 0, sum_tva = 0, sum_sc = 0, sum_rip = 0, sum_hf = 0, sum_sat = 0;
  for (State::Vehicle& x : s.vehicles) {
    VehicleFigures& f = x.f;
    f.saturated_s = static_cast<double>(x.saturated_steps) * period;
    f.rms_e_steady_m = x.count ? std::sqrt(x.sum_sq / x.count) : 0.0;
    f.settle_time_s = !x.ever_outside ? 0.0 : (x.last_outside >= horizon - eps ? -1.0 : x.last_outside + period);
    for (int a = 0; a < 3; ++a) {
      f.tau[a] = core::ComputeChattering(x.tau[a], period, s.o.ripple_window_s, s.o.cutoff_hz);
      f.u[a] = core::ComputeChattering(x.u[a], period, s.o.ripple_window_s, s.o.cutoff_hz);
      f.tau_a[a] = core::ComputeChattering(x.tau_a[a], period, s.o.ripple_window_s, s.o.cutoff_hz);
      std::vector<double>().swap(x.tau[a]);
      std::vector<double>().swap(x.u[a]);
      std::vector<double>().swap(x.tau_a[a]);
    }
    out.vehicles.push_back(f);
    if (!x.survivor) continue;  // the fleet's figures: the survivors'
    out.network.survivors.push_back(f.id);
    for (int a = 0; a < 3; ++a) {
      sum_tv += f.tau[a].total_variation_per_s;
      sum_tvu += f.u[a].total_variation_per_s;
      sum_tva += f.tau_a[a].total_variation_per_s;
      sum_sc += f.tau[a].sign_changes_per_s;
      sum_rip += f.tau[a].ripple_rms;
      sum_hf += f.tau[a].high_frequency_fraction;
    }
    sum_sq_all += x.sum_sq;
    count_all += x.count;
    sum_sat += f.saturated_s;
    out.max_abs_e_tail_m = std::max(out.max_abs_e_tail_m, f.max_abs_e_tail_m);
    out.peak_abs_tau_mps2 = std::max(out.peak_abs_tau_mps2, f.peak_abs_tau_mps2);
    if (f.settle_time_s < 0.0 || out.settle_time_s == -2.0) {
      out.settle_time_s = -2.0;  // marker: some vehicle never settles
    } else {
      out.settle_time_s = std::max(out.settle_time_s, f.settle_time_s);
    }
  }
  if (out.settle_time_s == -2.0) out.settle_time_s = -1.0;
  out.rms_e_steady_m = count_all ? std::sqrt(sum_sq_all / count_all) : 0.0;
  const double m = 3.0 * static_cast<double>(std::max<size_t>(out.network.survivors.size(), 1));
  out.mean_tv_tau_per_s = sum_tv / m;
  out.mean_tv_u_per_s = sum_tvu / m;
  out.mean_tv_tau_a_per_s = sum_tva / m;
  out.mean_sign_changes_tau_per_s = sum_sc / m;
  out.mean_ripple_tau = sum_rip / m;
  out.mean_hf_fraction_tau = sum_hf / m;
  out.mean_saturated_s = sum_sat / (m / 3.0);  // over the survivors, as the others
  double edge_sq = 0.0;
  long edge_count = 0;
  for (State::Edge& e : s.edge_acc) {
    e.f.rms_steady_m = e.count ? std::sqrt(e.sq / e.count) : 0.0;
    edge_sq += e.sq;
    edge_count += e.count;
    out.max_formation_error_tail_m = std::max(out.max_formation_error_tail_m, e.f.max_abs_tail_m);
    out.edges.push_back(e.f);
  }
  out.rms_formation_error_steady_m = edge_count ? std::sqrt(edge_sq / edge_count) : 0.0;
  out.network.impaired = (s.o.network != nullptr && s.o.network->enabled()) || s.links_impaired;
  if (!s.network) return out;
  NetworkFigures* nf = &out.network;
  if (s.live_graph) {
    if (s.first_split >= 0) {
      nf->warnings.push_back("the live graph was split (algebraic connectivity 0) for " + Seconds(nf->split_s) +
                             " s, first at t = " + Seconds(s.first_split) + " s");
    }
    if (s.first_cut >= 0) {
      nf->warnings.push_back("a controlling vehicle was cut off from the leader (no fresh leader state, nor a live path to one) for " +
                             Seconds(nf->cut_off_s) + " s, first at t = " + Seconds(s.first_cut) + " s");
    }
    if (s.first_not_pd >= 0) {
      nf->warnings.push_back("H of the live graph lost positive definiteness (symmetric part) for " + Seconds(nf->not_pd_s) +
                             " s, first at t = " + Seconds(s.first_not_pd) +
                             " s: the convergence condition of Section 3 does not hold then");
    }
  }
  for (size_t i = 0; i < s.n; ++i) {
    nf->delivered += s.last[i].delivered;
    nf->lost += s.last[i].lost;
    nf->late += s.last[i].late;
  }
  for (State::Fault& x : s.faults) {
    if (x.spec->kind != core::Fault::Kind::kRejoin) {
      // Until every neighbour has dropped the edge to it.
      double detect = 0.0;
      bool all = true;
      for (const auto& [other, when] : x.detect) {
        if (when < 0.0) all = false;
        detect = std::max(detect, when);
      }
      x.ff.detect_s = all ? detect : -1.0;
    }
    if (x.back_seen) {
      const double t_back = static_cast<double>(x.back) * period;
      if (x.active && x.last_out < horizon) x.ff.reconverge_s = x.last_out < 0.0 ? 0.0 : x.last_out + period - t_back;
    }
    nf->faults.push_back(x.ff);
  }
  return out;
}

Summary Summarize(const std::vector<StepRecord>& rec, double period, const std::vector<std::pair<int, int>>& edges,
                  const SummaryOptions& o) {
  if (rec.empty()) return Summary{};
  Summarizer s(rec.front().vehicles.size(), period, rec.back().t_s, edges, o);
  for (const StepRecord& r : rec) s.Add(r);
  return s.Finish();
}

namespace {
// null for NaN/Inf (nlohmann writes those as null too; explicit here).
Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json Metrics(const core::ChatteringMetrics& m) {
  return Json{{"total_variation_per_s", Num(m.total_variation_per_s)},
              {"sign_changes_per_s", Num(m.sign_changes_per_s)},
              {"ripple_rms", Num(m.ripple_rms)},
              {"high_frequency_fraction", Num(m.high_frequency_fraction)}};
}
Json Settle(double t) { return t < 0 ? Json(nullptr) : Num(t); }
}  // namespace

Json AssumptionsToJson(const core::AssumptionFigures& a) {
  const auto vec = [](const core::Vec3& v) { return Json::array({Num(v.x()), Num(v.y()), Num(v.z())}); };
  Json o;
  o["checked"] = a.checked;
  o["held"] = a.checked ? Json(a.held()) : Json(nullptr);
  o["bounds"] = a.checked ? Json{{"delta_mps2", vec(a.bounds.delta)},
                                 {"delta_dot_mps3", vec(a.bounds.delta_dot)},
                                 {"omega_radps", Num(a.bounds.omega_radps)}}
                          : Json(nullptr);
  o["max_abs_b_mps2"] = vec(a.max_abs_b);
  o["max_abs_b_dot_mps3"] = vec(a.max_abs_b_dot);
  o["max_omega_radps"] = Num(a.max_omega_radps);
  o["worst_ratio"] = a.checked ? Json{{"delta", Num(a.worst_b_ratio)},
                                      {"delta_dot", Num(a.worst_b_dot_ratio)},
                                      {"omega", Num(a.worst_omega_ratio)}}
                               : Json(nullptr);
  Json v = Json::array();
  for (const core::AssumptionFigures::Violation& x : a.violations) {
    v.push_back({{"vehicle", x.vehicle},
                 {"bound", x.bound},
                 {"first_t_s", Num(x.first_t_s)},
                 {"worst_ratio", Num(x.worst)},
                 {"seconds", Num(x.seconds)}});
  }
  o["violations"] = v;
  return o;
}

std::string AssumptionsSentence(const core::AssumptionFigures& a) {
  char buf[400];
  if (!a.checked) {
    std::snprintf(buf, sizeof buf,
                  "Assumptions of Eq. 57: not checked (the scenario gives no bounds); measured max |b| = "
                  "(%.3g, %.3g, %.3g) m/s^2, max |b'| = (%.3g, %.3g, %.3g) m/s^3, max |omega| = %.3g rad/s.",
                  a.max_abs_b.x(), a.max_abs_b.y(), a.max_abs_b.z(), a.max_abs_b_dot.x(), a.max_abs_b_dot.y(),
                  a.max_abs_b_dot.z(), a.max_omega_radps);
    return buf;
  }
  if (a.held()) {
    std::snprintf(buf, sizeof buf,
                  "Assumptions of Eq. 57: held at every step (worst |b_l|/delta_l = %.3g, |b_l'|/delta~_l = %.3g, "
                  "|omega|/Omega = %.3g).",
                  a.worst_b_ratio, a.worst_b_dot_ratio, a.worst_omega_ratio);
    return buf;
  }
  std::vector<int> vehicles;
  double first = -1.0;
  std::string first_bound;
  for (const core::AssumptionFigures::Violation& v : a.violations) {
    if (std::find(vehicles.begin(), vehicles.end(), v.vehicle) == vehicles.end()) vehicles.push_back(v.vehicle);
    if (first < 0.0 || v.first_t_s < first) first = v.first_t_s, first_bound = v.bound;
  }
  std::snprintf(buf, sizeof buf,
                "Assumptions of Eq. 57: VIOLATED (by %zu vehicles), first (%s) at t = %.6g s (worst |b_l|/delta_l "
                "= %.3g, |b_l'|/delta~_l = %.3g, |omega|/Omega = %.3g): the guarantee does not cover this run; "
                "summary.json lists each violation.",
                vehicles.size(), first_bound.c_str(), first, a.worst_b_ratio, a.worst_b_dot_ratio,
                a.worst_omega_ratio);
  return buf;
}

Json SummaryToJson(const Summary& s) {
  Json o;
  o["windows"] = {{"horizon_s", Num(s.horizon_s)},
                  {"steady_from_s", Num(s.steady_from_s)},
                  {"tail_from_s", Num(s.tail_from_s)},
                  {"band_m", Num(s.band_m)}};
  o["fleet"] = {{"max_abs_e_tail_m", Num(s.max_abs_e_tail_m)},
                {"rms_e_steady_m", Num(s.rms_e_steady_m)},
                {"settle_time_s", Settle(s.settle_time_s)},
                {"peak_abs_tau_mps2", Num(s.peak_abs_tau_mps2)},
                {"mean_tv_tau_per_s", Num(s.mean_tv_tau_per_s)},
                {"mean_tv_u_per_s", Num(s.mean_tv_u_per_s)},
                {"mean_sign_changes_tau_per_s", Num(s.mean_sign_changes_tau_per_s)},
                {"mean_ripple_tau", Num(s.mean_ripple_tau)},
                {"mean_hf_fraction_tau", Num(s.mean_hf_fraction_tau)},
                {"mean_tv_tau_a_per_s", Num(s.mean_tv_tau_a_per_s)},
                {"mean_saturated_s", Num(s.mean_saturated_s)}};
  Json edges = Json::array();
  for (const EdgeFigures& e : s.edges) {
    edges.push_back({{"a", e.a}, {"b", e.b}, {"max_abs_tail_m", Num(e.max_abs_tail_m)}, {"rms_steady_m", Num(e.rms_steady_m)}});
  }
  o["formation"] = {{"max_abs_tail_m", Num(s.max_formation_error_tail_m)},
                    {"rms_steady_m", Num(s.rms_formation_error_steady_m)},
                    {"edges", edges}};
  Json vehicles = Json::array();
  const char* axes[] = {"x", "y", "z"};
  for (const VehicleFigures& f : s.vehicles) {
    Json tau, u, tau_a;
    for (int a = 0; a < 3; ++a) {
      tau[axes[a]] = Metrics(f.tau[a]);
      u[axes[a]] = Metrics(f.u[a]);
      tau_a[axes[a]] = Metrics(f.tau_a[a]);
    }
    vehicles.push_back({{"id", f.id},
                        {"max_abs_e_tail_m", Num(f.max_abs_e_tail_m)},
                        {"rms_e_steady_m", Num(f.rms_e_steady_m)},
                        {"settle_time_s", Settle(f.settle_time_s)},
                        {"peak_abs_tau_mps2", Num(f.peak_abs_tau_mps2)},
                        {"saturated_s", Num(f.saturated_s)},
                        {"tau", tau},
                        {"u", u},
                        {"tau_a", tau_a}});
  }
  o["vehicles"] = vehicles;
  const NetworkFigures& nf = s.network;
  if (nf.impaired) {
    Json events = Json::array();
    for (size_t k = 0; k < nf.events.size() && k < NetworkFigures::kMaxEvents; ++k) {
      const NetworkEvent& e = nf.events[k];
      Json j = {{"t_s", Num(e.t_s)}, {"vehicle", e.vehicle}, {"event", e.event}};
      if (e.neighbour != 0) j["neighbour"] = e.neighbour;
      events.push_back(j);
    }
    Json faults = Json::array();
    for (const FaultFigures& f : nf.faults) {
      Json j = {{"kind", f.kind}, {"vehicle", f.vehicle}, {"t_s", Num(f.t_s)}};
      if (f.kind != "rejoin") j["detect_s"] = Settle(f.detect_s);
      if (f.kind != "fail") j["reconverge_s"] = Settle(f.reconverge_s);
      faults.push_back(j);
    }
    o["network"] = {{"warnings", nf.warnings},
                    {"messages_delivered", nf.delivered},
                    {"messages_lost", nf.lost},
                    {"messages_late", nf.late},
                    {"edge_drops", nf.edge_drops},
                    {"edge_recoveries", nf.edge_recoveries},
                    {"leader_losses", nf.leader_losses},
                    {"survivors", nf.survivors},
                    {"live_graph", {{"min_algebraic_connectivity", Num(nf.min_algebraic_connectivity)},
                                    {"min_eig_h_sym", Num(nf.min_eig_h_sym)},
                                    {"split_s", Num(nf.split_s)},
                                    {"cut_off_from_leader_s", Num(nf.cut_off_s)},
                                    {"h_not_positive_definite_s", Num(nf.not_pd_s)},
                                    {"changes", nf.live_graph.size()}}},
                    {"faults", faults},
                    {"events_total", nf.events_total},
                    {"events", events}};
  }
  return o;
}

std::string NetworkCsv(const NetworkFigures& nf) {
  std::ostringstream o;
  o << "t_s,kind,vehicle,neighbour,vehicles,live_edges,algebraic_connectivity,min_eig_h_sym,cut_off\n";
  o.precision(17);
  // Events and live-graph changes in time order (events first at equal times).
  size_t e = 0, g = 0;
  while (e < nf.events.size() || g < nf.live_graph.size()) {
    const bool event = g >= nf.live_graph.size() || (e < nf.events.size() && nf.events[e].t_s <= nf.live_graph[g].t_s);
    if (event) {
      const NetworkEvent& x = nf.events[e++];
      o << x.t_s << "," << x.event << "," << x.vehicle << "," << (x.neighbour ? std::to_string(x.neighbour) : "") << ",,,,,\n";
    } else {
      const LiveGraphPoint& x = nf.live_graph[g++];
      o << x.t_s << ",live graph,,," << x.vehicles << "," << x.live_edges << "," << x.algebraic_connectivity << ","
        << x.min_eig_h_sym << "," << x.cut_off << "\n";
    }
  }
  return o.str();
}

std::string SummaryJson(const Summary& s, const Json& header) {
  Json all = header.is_object() ? header : Json::object();
  const Json figures = SummaryToJson(s);  // named: items() of a temporary would dangle
  for (const auto& item : figures.items()) all[item.key()] = item.value();
  return all.dump(2) + "\n";
}

}  // namespace swarm::engine
