// Writing a run's folder: timeseries.csv and summary.json, each written to a
// temporary name and renamed when complete, so a failed run leaves no
// half-written result behind.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "engine/outputs/output_file.h"
#include "engine/outputs/record.h"
#include "engine/outputs/summary.h"
#include "engine/scenario/describe.h"
#include "engine/scenario/scenario_loader.h"

namespace swarm::engine {

class TimeseriesWriter {
 public:
  // Throws std::runtime_error. `max_index_bytes`: index()'s cap.
  TimeseriesWriter(const std::string& dir, int vehicles, size_t max_index_bytes = kMaxIndexBytes);
  void Write(const StepRecord& r);
  // Writes what is buffered and closes the file; throws std::runtime_error
  // naming the file and the reason if any write failed (a full disk). The
  // file stays partial until Commit().
  void Close();
  void Commit();   // Close() and rename into place
  void Abort();    // remove the partial file
  ~TimeseriesWriter();
  // Where the rows written so far lie (record.h), or null if the file's
  // offsets are not known (a stream that cannot tell its position), or the
  // index grew beyond its cap (by default kMaxIndexBytes: by count, 1000
  // vehicles at every row of 100 Hz, 4 kB a row, reach it within 6-11
  // minutes simulated, the vectors' growth included).
  const CsvIndex* index() const { return indexed_ ? &index_ : nullptr; }
  static constexpr size_t kMaxIndexBytes = size_t{256} << 20;

 private:
  std::string tmp_, final_;
  OutputFile out_;  // lets go of the page cache behind it (output_file.h)
  CsvIndex index_;
  size_t max_index_bytes_;
  bool indexed_ = false;
  bool closed_ = false;
  bool done_ = false;
};

// The JSON members that describe the scenario and the software.
Json SummaryHeader(const LoadedScenario& s, const std::string& mode);

// The result files of a run in `dir`, written by `swarm sim` and by the
// monitor alike: summary.json (the members of `header` first, then the
// figures of Summarize over `records` with `options`) and timeseries.csv,
// each written to NAME.partial and renamed when whole. Returns the summary.
Summary WriteRunResults(const std::string& dir, const LoadedScenario& s, const std::vector<StepRecord>& records,
                        const SummaryOptions& options, const Json& header);

// The same files as WriteRunResults, from the records as they come (swarm
// sim, the monitor), keeping none of them: timeseries.csv's rows are written
// as they are added (to timeseries.csv.partial), the figures are a
// Summarizer's. Finish() writes summary.json (and network.csv) and renames
// timeseries.csv into place; without it (a failed run) the partial file is
// removed. The windows are the scenario's horizon's.
class RunResults {
 public:
  // Throws std::invalid_argument if `dir` cannot be written.
  RunResults(const std::string& dir, const LoadedScenario& s, const SummaryOptions& options);
  void Add(const StepRecord& r);  // steps ascending
  Summary Finish(const Json& header);  // once
  size_t records() const { return sum_.records(); }
  const LiveGraph* live_graph() const { return sum_.live_graph(); }  // Summarizer::live_graph
  // timeseries.csv's rows (TimeseriesWriter::index), for WriteReport.
  const CsvIndex* csv_index() const { return csv_.index(); }
  // `o` with the scenario's network, graph and leader age limit.
  static SummaryOptions WithScenario(const SummaryOptions& o, const LoadedScenario& s);

 private:
  std::string dir_;
  long every_;
  Summarizer sum_;
  TimeseriesWriter csv_;
  StepRecord last_;          // the last record added, if its row is not written yet
  bool last_pending_ = false;
};

void WriteFileAtomically(const std::string& path, const std::string& contents);
void MakeDirectories(const std::string& dir);
// MakeDirectories(path) for `path` in the run folder `out` that the user
// named with --out: a failure is bad input (std::invalid_argument
// "--out OUT: cannot create ...", exit 2).
void MakeRunDirectories(const std::string& out, const std::string& path);


}  // namespace swarm::engine
