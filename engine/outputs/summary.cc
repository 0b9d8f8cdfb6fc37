#include "engine/outputs/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace swarm::engine {

Summary Summarize(const std::vector<StepRecord>& rec, double period, const std::vector<std::pair<int, int>>& edges,
                  const SummaryOptions& o) {
  Summary out;
  if (rec.empty()) return out;
  const size_t n = rec.front().vehicles.size();
  const double horizon = rec.back().t_s;
  out.horizon_s = horizon;
  out.steady_from_s = o.steady_from_s >= 0.0 ? o.steady_from_s : o.steady_from_fraction * horizon;
  out.tail_from_s = o.tail_from_s >= 0.0 ? o.tail_from_s : o.tail_from_fraction * horizon;
  out.band_m = o.band_m;
  const double eps = 1e-9;
  double sum_sq_all = 0.0;
  long count_all = 0;
  double sum_tv = 0, sum_tvu = 0, sum_sc = 0, sum_rip = 0, sum_hf = 0;
  for (size_t i = 0; i < n; ++i) {
    VehicleFigures f;
    f.id = static_cast<int>(i + 1);
    double sum_sq = 0.0;
    long count = 0;
    double last_outside = -1.0;
    bool ever_outside = false;
    std::vector<double> tau[3], u[3];
    for (const StepRecord& r : rec) {
      const VehicleSample& v = r.vehicles[i];
      f.peak_abs_tau_mps2 = std::max(f.peak_abs_tau_mps2, v.tau_mps2.cwiseAbs().maxCoeff());
      if (v.e_m.cwiseAbs().maxCoeff() > o.band_m) {
        last_outside = r.t_s;
        ever_outside = true;
      }
      if (r.t_s >= out.tail_from_s - eps) f.max_abs_e_tail_m = std::max(f.max_abs_e_tail_m, v.e_m.cwiseAbs().maxCoeff());
      if (r.t_s >= out.steady_from_s - eps) {
        sum_sq += v.e_m.squaredNorm();
        count += 3;
        for (int a = 0; a < 3; ++a) {
          tau[a].push_back(v.tau_mps2[a]);
          u[a].push_back(v.u_mps2[a]);
        }
      }
    }
    f.rms_e_steady_m = count ? std::sqrt(sum_sq / count) : 0.0;
    f.settle_time_s = !ever_outside ? 0.0 : (last_outside >= horizon - eps ? -1.0 : last_outside + period);
    for (int a = 0; a < 3; ++a) {
      f.tau[a] = core::ComputeChattering(tau[a], period, o.ripple_window_s, o.cutoff_hz);
      f.u[a] = core::ComputeChattering(u[a], period, o.ripple_window_s, o.cutoff_hz);
      sum_tv += f.tau[a].total_variation_per_s;
      sum_tvu += f.u[a].total_variation_per_s;
      sum_sc += f.tau[a].sign_changes_per_s;
      sum_rip += f.tau[a].ripple_rms;
      sum_hf += f.tau[a].high_frequency_fraction;
    }
    sum_sq_all += sum_sq;
    count_all += count;
    out.max_abs_e_tail_m = std::max(out.max_abs_e_tail_m, f.max_abs_e_tail_m);
    out.peak_abs_tau_mps2 = std::max(out.peak_abs_tau_mps2, f.peak_abs_tau_mps2);
    if (f.settle_time_s < 0.0 || out.settle_time_s == -2.0) {
      out.settle_time_s = -2.0;  // marker: some vehicle never settles
    } else {
      out.settle_time_s = std::max(out.settle_time_s, f.settle_time_s);
    }
    out.vehicles.push_back(f);
  }
  if (out.settle_time_s == -2.0) out.settle_time_s = -1.0;
  out.rms_e_steady_m = count_all ? std::sqrt(sum_sq_all / count_all) : 0.0;
  const double m = 3.0 * n;
  out.mean_tv_tau_per_s = sum_tv / m;
  out.mean_tv_u_per_s = sum_tvu / m;
  out.mean_sign_changes_tau_per_s = sum_sc / m;
  out.mean_ripple_tau = sum_rip / m;
  out.mean_hf_fraction_tau = sum_hf / m;
  double edge_sq = 0.0;
  long edge_count = 0;
  for (const auto& [a, b] : edges) {
    EdgeFigures f;
    f.a = a;
    f.b = b;
    double sq = 0.0;
    long count = 0;
    for (const StepRecord& r : rec) {
      const core::Vec3 d = r.vehicles[a - 1].e_m - r.vehicles[b - 1].e_m;  // Eq. (27)
      if (r.t_s >= out.tail_from_s - eps) f.max_abs_tail_m = std::max(f.max_abs_tail_m, d.cwiseAbs().maxCoeff());
      if (r.t_s >= out.steady_from_s - eps) {
        sq += d.squaredNorm();
        count += 3;
      }
    }
    f.rms_steady_m = count ? std::sqrt(sq / count) : 0.0;
    edge_sq += sq;
    edge_count += count;
    out.max_formation_error_tail_m = std::max(out.max_formation_error_tail_m, f.max_abs_tail_m);
    out.edges.push_back(f);
  }
  out.rms_formation_error_steady_m = edge_count ? std::sqrt(edge_sq / edge_count) : 0.0;
  return out;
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
                {"mean_hf_fraction_tau", Num(s.mean_hf_fraction_tau)}};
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
    Json tau, u;
    for (int a = 0; a < 3; ++a) {
      tau[axes[a]] = Metrics(f.tau[a]);
      u[axes[a]] = Metrics(f.u[a]);
    }
    vehicles.push_back({{"id", f.id},
                        {"max_abs_e_tail_m", Num(f.max_abs_e_tail_m)},
                        {"rms_e_steady_m", Num(f.rms_e_steady_m)},
                        {"settle_time_s", Settle(f.settle_time_s)},
                        {"peak_abs_tau_mps2", Num(f.peak_abs_tau_mps2)},
                        {"tau", tau},
                        {"u", u}});
  }
  o["vehicles"] = vehicles;
  return o;
}

std::string SummaryJson(const Summary& s, const Json& header) {
  Json all = header.is_object() ? header : Json::object();
  const Json figures = SummaryToJson(s);  // named: items() of a temporary would dangle
  for (const auto& item : figures.items()) all[item.key()] = item.value();
  return all.dump(2) + "\n";
}

}  // namespace swarm::engine
