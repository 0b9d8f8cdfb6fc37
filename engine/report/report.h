// Reports of runs: report.md with PNG figures like the paper's (Figs. 4-7 and
// the sliding variable), drawn by gnuplot from timeseries.csv, and comparisons
// of several runs (`swarm compare`).
#pragma once

#include <string>
#include <vector>

#include "engine/outputs/record.h"
#include "engine/outputs/summary.h"

namespace swarm::engine {

// Writes DIR/report.md, DIR/report.gp and DIR/fig*.png from the run's
// records. The figures are drawn from one pair of small files per vehicle
// drawn (gnuplot reads a file once per curve), k for the k-th of them:
// DIR/plot/full_<k>.bin (the whole run at about 1000 rows: t and the
// signals (engine/outputs/signals.h) in timeseries.csv's order) and
// DIR/plot/steady_<k>.bin (the steady window at full rate, to show
// chattering: t, e, tau), little-endian doubles (docs/output-format.md). `description`
// is a Markdown paragraph under the title. Throws std::runtime_error if
// gnuplot fails.
void WriteReport(const std::string& dir, const std::string& title, const std::string& description,
                 const Summary& summary, const std::vector<StepRecord>& records);

// What a report draws of a run, kept as its records come, so that a run
// need not keep every record: each record's time, and every signal of the
// vehicles the report may draw without knowing the summary (every vehicle up
// to 16, else 16 spread evenly over the ids). The report also draws the
// vehicle with the largest tail error; when it is not among those, its
// curves are read back from DIR/timeseries.csv (at the rows it has: every
// --csv-every-th step), and report.md says so.
class ReportTrace {
 public:
  explicit ReportTrace(int vehicles);
  ReportTrace(int vehicles, std::vector<int> kept);  // these vehicle indices (ascending)
  void Add(const StepRecord& r);
  int vehicles() const { return n_; }
  const std::vector<double>& t() const { return t_; }
  // The samples of vehicle index i, one per record; null if not kept.
  const std::vector<VehicleSample>* Of(int i) const;

 private:
  int n_;
  std::vector<int> kept_;
  std::vector<double> t_;
  std::vector<std::vector<VehicleSample>> samples_;  // per kept vehicle
};

// As above, from a trace: swarm sim and the monitor, which do not keep
// every record. DIR/timeseries.csv must be complete if the trace lacks a
// plotted vehicle; with `csv` (where its rows lie, as RunResults wrote it)
// only that vehicle's cells are read back, else every row whole.
void WriteReport(const std::string& dir, const std::string& title, const std::string& description,
                 const Summary& summary, const ReportTrace& trace, const CsvIndex* csv = nullptr);

struct ComparedRun {
  std::string label;  // e.g. "lpf_smc (runs/paper-...)"
  std::string dir;    // holds timeseries.csv
  Summary summary;
  int vehicles = 0;
};

// Writes OUT/compare.md, OUT/compare.gp and OUT/compare_*.png: overlays of the
// runs and a side-by-side metrics table with ratios to the first run.
void WriteComparison(const std::string& out_dir, const std::vector<ComparedRun>& runs);

// Runs gnuplot on `script` in `dir`; throws std::runtime_error if it fails.
// parts > 1: that many gnuplot processes at once, the K-th with part=K (the
// script draws only its part then; report.gp has one part per core).
void RunGnuplot(const std::string& dir, const std::string& script, int parts = 1);

}  // namespace swarm::engine
