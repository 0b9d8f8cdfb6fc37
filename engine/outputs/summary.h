// Figures of a run, computed from its per-step records: errors in the
// steady-state windows, convergence time, peak control, chattering metrics.
// Used by `swarm sim`, the DDS monitor and the tests alike.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/assumptions.h"
#include "core/chattering.h"
#include "core/network.h"
#include "engine/outputs/live_graph.h"
#include "engine/outputs/record.h"

namespace swarm::engine {

struct SummaryOptions {
  // Windows as fractions of the horizon: [0.6 H, H] is 60-100 s for H = 100 s.
  double steady_from_fraction = 0.6;
  double tail_from_fraction = 0.8;
  double steady_from_s = -1.0;  // >= 0: overrides the fraction (seconds)
  double tail_from_s = -1.0;    // >= 0: overrides the fraction (seconds)
  double band_m = 0.1;
  double ripple_window_s = 1.0;
  double cutoff_hz = 1.0;
  // The scenario's network and faults, for the network figures (null: none).
  const core::NetworkSpec* network = nullptr;
  const core::Graph* graph = nullptr;  // for the live graph
  long leader_max_age_steps = -1;  // >= 0: a leader state older than this counts as lost
  // timeseries.csv keeps every csv_every-th step (and the last): large runs.
  // The figures of summary.json always use every step.
  long csv_every = 1;
};

struct VehicleFigures {
  int id = 0;
  double max_abs_e_tail_m = 0.0;      // max |e_l| over the tail window
  double rms_e_steady_m = 0.0;        // RMS of all e components, steady window
  double settle_time_s = -1.0;        // every |e_l| <= band from then on; -1: never
  double peak_abs_tau_mps2 = 0.0;     // whole run
  double saturated_s = 0.0;           // whole run: time an actuator limit cut its command (tau_a != tau)
  core::ChatteringMetrics tau[3];     // steady window, per axis
  core::ChatteringMetrics u[3];
  core::ChatteringMetrics tau_a[3];   // of tau_a, what the actuators flew (tau unless cut)
};

// Formation error of one graph edge: Delta e_ij = e_i - e_j (Eq. 27).
struct EdgeFigures {
  int a = 0, b = 0;                 // vehicle ids
  double max_abs_tail_m = 0.0;      // max |Delta e_l| over the tail window
  double rms_steady_m = 0.0;        // RMS of its components over the steady window
};

// A change in a vehicle's links or faults (core/network.h), from the
// per-step VehicleLinks of the records.
struct NetworkEvent {
  double t_s = 0.0;
  int vehicle = 0;        // id
  std::string event;      // "failed", "frozen", "no leader", "running", "edge dropped", "edge back", "leader lost", "leader back"
  int neighbour = 0;      // id, edge events only
};

// Per fault of the scenario's faults block, what followed.
struct FaultFigures {
  std::string kind;      // "fail", "freeze", "rejoin"
  int vehicle = 0;
  double t_s = 0.0;
  double detect_s = -1.0;      // fail, freeze: until every neighbour dropped its edge; -1: not all did
  double reconverge_s = -1.0;  // rejoin, freeze end: until its |e_l| stays within the band; -1: never
};

// What AnalyzeLiveGraph takes, from one step's links; `key` spells it
// out, the same for two steps with the same live graph. A leader state older
// than `leader_max_age_steps` (< 0: none) is not fresh.
struct LiveGraphInputs {
  std::vector<char> controls, fresh;
  std::vector<std::vector<int>> dropped;  // indices
  std::string key;
};
LiveGraphInputs LiveGraphInputsOf(const StepRecord& r, long leader_max_age_steps);
// The three conditions the summary and the monitor warn of.
inline bool IsSplit(const LiveGraph& g) { return g.vehicles >= 2 && g.algebraic_connectivity <= 1e-9; }
inline bool IsNotPositiveDefinite(const LiveGraph& g) { return g.vehicles > 0 && g.min_eig_h_sym <= 1e-9; }
inline bool IsCutOff(const LiveGraph& g) { return !g.cut_off.empty(); }

// The live graph (AnalyzeLiveGraph) from one step on, until the next point.
struct LiveGraphPoint {
  double t_s = 0.0;
  int vehicles = 0, live_edges = 0, cut_off = 0;
  double algebraic_connectivity = 0.0, min_eig_h_sym = 0.0;
};

struct NetworkFigures {
  bool impaired = false;  // the scenario has a network or faults block
  uint64_t delivered = 0, lost = 0, late = 0;  // incoming messages of every vehicle, leader's included
  uint64_t edge_drops = 0, edge_recoveries = 0, leader_losses = 0;
  std::vector<int> survivors;  // ids of the vehicles that control at every step of the steady window
  std::vector<NetworkEvent> events;  // all of them (network.csv); summary.json lists the first kMaxEvents
  size_t events_total = 0;
  std::vector<FaultFigures> faults;
  std::vector<LiveGraphPoint> live_graph;  // at every change (network.csv)
  double min_algebraic_connectivity = 0.0, min_eig_h_sym = 0.0;
  double split_s = 0.0;     // time the live graph among controlling vehicles was split
  double cut_off_s = 0.0;   // time some controlling vehicle was cut off from the leader
  double not_pd_s = 0.0;    // time H_live's symmetric part was not positive definite
  std::vector<std::string> warnings;
  static constexpr size_t kMaxEvents = 1000;
};

struct Summary {
  double horizon_s = 0.0, steady_from_s = 0.0, tail_from_s = 0.0, band_m = 0.0;
  std::vector<VehicleFigures> vehicles;
  // Fleet figures.
  double max_abs_e_tail_m = 0.0;
  double rms_e_steady_m = 0.0;
  double settle_time_s = -1.0;
  double peak_abs_tau_mps2 = 0.0;
  double mean_tv_tau_per_s = 0.0;   // mean over vehicles and axes
  double mean_tv_u_per_s = 0.0;
  double mean_sign_changes_tau_per_s = 0.0;
  double mean_ripple_tau = 0.0;
  double mean_hf_fraction_tau = 0.0;
  double mean_tv_tau_a_per_s = 0.0;  // TV of tau_a: the variation the actuators flew
  double mean_saturated_s = 0.0;    // mean over vehicles of saturated_s
  // Formation (relative position) error over the graph's edges.
  std::vector<EdgeFigures> edges;
  double max_formation_error_tail_m = 0.0;
  double rms_formation_error_steady_m = 0.0;
  NetworkFigures network;
};

// The figures of a run from its records as they come, one at a time in step
// order, without keeping them: what it keeps grows with vehicles x steps of
// the steady window only (tau, u and tau_a, for the chattering metrics), not
// with every record. `horizon_s` is the time of the run's last step, which
// sets the windows (SummaryOptions); the figures equal Summarize's over the
// same records bit for bit when the last record is at the horizon.
// edges: the communication graph's edges as (id_a, id_b), ids from 1.
class Summarizer {
 public:
  Summarizer(size_t vehicles, double control_period_s, double horizon_s, std::vector<std::pair<int, int>> edges,
             const SummaryOptions& options = SummaryOptions());
  ~Summarizer();
  Summarizer(const Summarizer&) = delete;
  Summarizer& operator=(const Summarizer&) = delete;
  void Add(const StepRecord& r);  // r.vehicles.size() == vehicles; steps ascending
  Summary Finish();               // once, after the last Add
  size_t records() const;         // added so far
  // The live graph of the last record added (AnalyzeLiveGraph, worked out
  // again only when its links changed); null for records without links or
  // without the scenario's graph (SummaryOptions::graph).
  const LiveGraph* live_graph() const;

 private:
  struct State;
  std::unique_ptr<State> st_;
  bool finished_ = false;
};

// edges: the communication graph's edges as (id_a, id_b), ids from 1.
// Samples of a vehicle that does not control (IsInactive) are left out of
// every figure; the fleet's figures are over the survivors (the vehicles
// that control at every step of the steady window), which is every vehicle
// when nothing fails. Records with links (the engine's, the monitor's) give
// the network figures.
Summary Summarize(const std::vector<StepRecord>& records, double control_period_s,
                  const std::vector<std::pair<int, int>>& edges = {},
                  const SummaryOptions& options = SummaryOptions());

// JSON objects keep their members in the order written (summary.json is read
// by people too). Non-finite numbers are written as null.
using Json = nlohmann::ordered_json;

// The figures of summary.json: windows, fleet, formation, vehicles
// (docs/output-format.md; schema docs/summary.schema.json).
Json SummaryToJson(const Summary& s);

// summary.json: the members of `header` (software, mode, scenario,
// controller, and for DDS runs run_id, processes_agreed, health) first, then
// SummaryToJson(s); two-space indented, ending in a newline.
std::string SummaryJson(const Summary& s, const Json& header);

// summary.json's "assumptions" (docs/output-format.md): the check of
// Eqs. 38-39 and Omega along the run, written by swarm sim and the monitor.
Json AssumptionsToJson(const core::AssumptionFigures& a);
// One sentence for report.md and the console: held, violated (how, where
// first) or not checked.
std::string AssumptionsSentence(const core::AssumptionFigures& a);

// network.csv (docs/output-format.md): the events and every change of the
// live graph, in time order, one row each.
std::string NetworkCsv(const NetworkFigures& nf);

}  // namespace swarm::engine
