// Monte Carlo campaigns (`swarm sweep`, docs/campaigns.md): a base scenario,
// grids of field values and random draws per seed (idl/campaign.proto), run
// in-process on all cores, one row of figures per run. The same run index
// always gives the same scenario and so the same row, whichever worker or
// shard runs it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign.pb.h"
#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {

struct LoadedCampaign {
  config::Campaign proto;
  std::string path, hash;       // hash: FNV-1a of the campaign file and of the base scenario's
  LoadedScenario base;
  std::vector<std::string> columns;  // one per varied value: grid fields, then drawn leaves
  long cases = 1;
  int seeds = 1;
  long runs() const { return cases * seeds; }
};

// Parses and checks the campaign and its base scenario, and loads every case
// once (seed index 0): a bad field, value or range is reported before any run
// as ScenarioError "FILE:LINE: FIELD: ...".
LoadedCampaign LoadCampaignFile(const std::string& path);

// The scenario text of run r (0 <= r < runs()) and, in values, its varied
// values in the order of `columns`.
std::string RunScenarioText(const LoadedCampaign& c, long run, std::vector<std::string>* values);

struct CampaignRow {
  long run = 0;
  long case_index = 0;
  int seed_index = 0;
  std::vector<std::string> values;
  std::string status;   // "converged", "not_converged" (never within the band), "diverged" (left the domain)
  std::string message;  // diverged: the engine's message
  double rms_e_steady_m = 0.0, max_abs_e_tail_m = 0.0, settle_time_s = -1.0, peak_abs_tau_mps2 = 0.0,
         mean_tv_tau_per_s = 0.0, rms_formation_error_steady_m = 0.0, mean_saturated_s = 0.0,
         mean_tv_tau_a_per_s = 0.0;
  // The largest ratio of |b_l|, |b_l'| and |omega| to its bound (Eqs. 38-39,
  // core/assumptions.h): above 1 the Eq. 57 guarantee does not cover the
  // run; NaN when the scenario gives no bounds.
  double worst_assumption_ratio = 0.0;
};

// The figures of a row, in the columns' order (runs.csv, cases.csv).
struct CampaignFigure {
  const char* column;
  double CampaignRow::*field;
};
inline constexpr CampaignFigure kCampaignFigures[] = {
    {"rms_e_steady_m", &CampaignRow::rms_e_steady_m},
    {"max_abs_e_tail_m", &CampaignRow::max_abs_e_tail_m},
    {"settle_time_s", &CampaignRow::settle_time_s},
    {"peak_abs_tau_mps2", &CampaignRow::peak_abs_tau_mps2},
    {"mean_tv_tau_per_s", &CampaignRow::mean_tv_tau_per_s},
    {"rms_formation_error_steady_m", &CampaignRow::rms_formation_error_steady_m},
    {"mean_saturated_s", &CampaignRow::mean_saturated_s},  // docs/actuators.md
    {"mean_tv_tau_a_per_s", &CampaignRow::mean_tv_tau_a_per_s},
    {"worst_assumption_ratio", &CampaignRow::worst_assumption_ratio},  // docs/output-format.md
};
inline constexpr size_t kCampaignFigureCount = sizeof kCampaignFigures / sizeof kCampaignFigures[0];

// The rows of a runs.csv that WriteCampaignResults wrote for a campaign of
// n_columns varied values. Throws std::invalid_argument (file, line, what)
// for anything else.
std::vector<CampaignRow> ParseRunsCsv(const std::string& path, size_t n_columns);

struct Shard {
  int index = 1, count = 1;  // 1-based: runs r with r % count == index - 1
};
// "I/N"; throws std::invalid_argument naming `label` (the option or file).
Shard ParseShard(const std::string& text, const std::string& label = "--shard");

// Runs this shard's runs on `jobs` threads; progress(done, total) is called
// from the calling thread about five times a second and at the end.
std::vector<CampaignRow> RunCampaign(const LoadedCampaign& c, Shard shard, int jobs,
                                     const std::function<void(long, long)>& progress);

// The result folder: runs.csv (one row per run), cases.csv (per case: runs,
// converged fraction, quantiles of the figures) and campaign.json (what was
// run: campaign, base, hashes, shard, columns), each written atomically;
// with report also report.md (a table per case) and box plots of the steady
// RMS error and TV(tau) per case (box_rms_e.png, box_tv_tau.png; gnuplot).
void WriteCampaignResults(const std::string& dir, const LoadedCampaign& c, Shard shard,
                          const std::vector<CampaignRow>& rows, bool report = false);

// Joins the folders of the N shards of one campaign into dir. Throws
// std::invalid_argument naming the folder if they are not the N distinct,
// complete shards of the same campaign.
// campaign: the campaign file (empty: the path the shards recorded); it must
// be the file they ran (same hash).
void MergeCampaignResults(const std::string& dir, const std::vector<std::string>& shard_dirs,
                          const std::string& campaign = "", bool report = false);

}  // namespace swarm::engine
