// engine::RunResults and engine::ReportTrace: a run's files written as its
// records come, keeping none of them (swarm sim, the monitor), are the files
// written from every stored record, byte for byte; a run that does not finish
// leaves no result file; a report drawn from a trace that lacks a plotted
// vehicle reads that vehicle back from timeseries.csv and draws the same.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "engine/loop/engine.h"
#include "engine/outputs/output.h"
#include "engine/report/report.h"
#include "engine/scenario/generate.h"

namespace swarm::engine {
namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/scenarios/";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

LoadedScenario Generated(int vehicles, double horizon_s) {
  GenerateOptions g;
  g.vehicles = vehicles;
  g.horizon_s = horizon_s;
  return LoadScenarioText(GenerateScenario(g), "generated_" + std::to_string(vehicles));
}

std::vector<StepRecord> Records(const LoadedScenario& s) {
  Engine eng(s.scenario);
  std::vector<StepRecord> records;
  eng.Run([&](const StepRecord& r) { records.push_back(r); });
  return records;
}

std::string TempDir(const std::string& name) {
  const std::string dir = (fs::temp_directory_path() / ("swarm_run_results_" + name + "_" + std::to_string(getpid()))).string();
  fs::remove_all(dir);
  return dir;
}

void ExpectSameFiles(const LoadedScenario& s, long csv_every) {
  // GIVEN a run's records
  const std::vector<StepRecord> records = Records(s);
  SummaryOptions o;
  o.csv_every = csv_every;
  Json header = SummaryHeader(s, "in-process");
  // WHEN written from all of them at once, and streamed one at a time
  const std::string stored = TempDir("stored"), streamed = TempDir("streamed");
  const Summary a = WriteRunResults(stored, s, records, o, header);
  RunResults results(streamed, s, o);
  for (const StepRecord& r : records) results.Add(r);
  EXPECT_EQ(results.records(), records.size());
  const Summary b = results.Finish(header);
  // THEN the files are the same bytes, and so are the figures
  for (const char* file : {"timeseries.csv", "summary.json", "network.csv"}) {
    ASSERT_EQ(fs::exists(stored + "/" + file), fs::exists(streamed + "/" + file)) << file;
    if (fs::exists(stored + "/" + file)) {
      EXPECT_EQ(Slurp(stored + "/" + file), Slurp(streamed + "/" + file)) << file;
    }
  }
  EXPECT_FALSE(fs::exists(streamed + "/timeseries.csv.partial"));
  EXPECT_EQ(SummaryJson(a, header), SummaryJson(b, header));
  // AND the CSV has every csv_every-th step and the last
  const long rows = static_cast<long>(records.size());
  const long expected = (rows - 1) / csv_every + 1 + ((rows - 1) % csv_every != 0 ? 1 : 0);
  const std::string csv = Slurp(streamed + "/timeseries.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), expected + 1);  // and the header
  fs::remove_all(stored);
  fs::remove_all(streamed);
}

TEST(RunResultsTest, StreamedFilesAreTheStoredRecordsFilesForThePaperScenario) {
  ExpectSameFiles(LoadScenarioFile(kScenarios + "paper.pbtxt"), 1);
}

TEST(RunResultsTest, StreamedFilesAreTheStoredRecordsFilesWithFaultsAndADecimatedCsv) {
  // The vehicle-loss scenario has faults, so network.csv and the fault figures
  // (detection, reconvergence) come from the streamed links too; 7 does not
  // divide the step count, so the last row is written at the end.
  const LoadedScenario s = LoadScenarioFile(kScenarios + "paper_vehicle_loss.pbtxt");
  ASSERT_NE(s.scenario.timing.control_steps() % 7, 0);
  ExpectSameFiles(s, 7);
}

TEST(RunResultsTest, ARunThatDoesNotFinishLeavesNoResultFile) {
  const LoadedScenario s = LoadScenarioFile(kScenarios + "paper.pbtxt");
  const std::string dir = TempDir("unfinished");
  {
    RunResults results(dir, s, SummaryOptions());
    std::vector<StepRecord> records = Records(s);
    records.resize(10);
    for (const StepRecord& r : records) results.Add(r);
    EXPECT_TRUE(fs::exists(dir + "/timeseries.csv.partial"));  // rows go out as they come
  }
  EXPECT_FALSE(fs::exists(dir + "/timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  fs::remove_all(dir);
}

TEST(ReportTraceTest, KeepsEveryVehicleUpToSixteenElseSixteenSpreadOverTheIds) {
  StepRecord r;
  r.vehicles.assign(5, VehicleSample{});
  ReportTrace small(5);
  small.Add(r);
  for (int i = 0; i < 5; ++i) EXPECT_NE(small.Of(i), nullptr) << i;
  r.vehicles.assign(1000, VehicleSample{});
  ReportTrace large(1000);
  large.Add(r);
  large.Add(r);
  int kept = 0;
  for (int i = 0; i < 1000; ++i) kept += large.Of(i) != nullptr;
  EXPECT_EQ(kept, 16);
  EXPECT_NE(large.Of(0), nullptr);
  EXPECT_NE(large.Of(999), nullptr);
  EXPECT_EQ(large.Of(999)->size(), 2u);
  EXPECT_EQ(large.t().size(), 2u);
}

// The vehicle index of the largest tail error (the report always draws it).
int Worst(const Summary& sum) {
  int worst = 0;
  for (const VehicleFigures& v : sum.vehicles) {
    if (v.max_abs_e_tail_m > sum.vehicles[static_cast<size_t>(worst)].max_abs_e_tail_m) worst = v.id - 1;
  }
  return worst;
}

TEST(ReportTraceTest, AVehicleTheTraceLacksIsDrawnFromTimeseriesCsvTheSame) {
  // GIVEN 20 vehicles, a full-rate timeseries.csv and a trace that lacks
  // the vehicle of the largest tail error, which the report always draws
  const LoadedScenario s = Generated(20, 2.0);
  const std::vector<StepRecord> records = Records(s);
  const std::string dir_records = TempDir("report_records"), dir_trace = TempDir("report_trace");
  const Summary sum = WriteRunResults(dir_records, s, records, SummaryOptions(), Json::object());
  WriteRunResults(dir_trace, s, records, SummaryOptions(), Json::object());
  const int worst = Worst(sum);
  std::vector<int> kept;
  for (int i = 0; i < 20; ++i) {
    if (i != worst) kept.push_back(i);
  }
  ReportTrace trace(20, kept);
  for (const StepRecord& r : records) trace.Add(r);
  // (and the same files streamed, as swarm sim and the monitor write them,
  // whose index says where each vehicle's cells are)
  const std::string dir_indexed = TempDir("report_indexed");
  RunResults results(dir_indexed, s, SummaryOptions());
  for (const StepRecord& r : records) results.Add(r);
  results.Finish(Json::object());
  ASSERT_NE(results.csv_index(), nullptr);
  EXPECT_EQ(results.csv_index()->rows(), records.size());
  // WHEN the report is drawn from all records, from the trace reading the
  // CSV's rows whole, and from the trace reading the vehicle's cells alone
  WriteReport(dir_records, "t", "d", sum, records);
  WriteReport(dir_trace, "t", "d", sum, trace);
  WriteReport(dir_indexed, "t", "d", sum, trace, results.csv_index());
  // THEN every plotted vehicle's data files are the same bytes
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_records + "/plot")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("full_", 0) != 0 && name.rfind("steady_", 0) != 0) continue;
    EXPECT_EQ(Slurp(e.path().string()), Slurp(dir_trace + "/plot/" + name)) << name;
    EXPECT_EQ(Slurp(e.path().string()), Slurp(dir_indexed + "/plot/" + name)) << name;
    ++files;
  }
  EXPECT_EQ(files, 32);  // 16 vehicles, two files each
  // AND report.md says which vehicle came from timeseries.csv
  for (const std::string& dir : {dir_trace, dir_indexed}) {
    EXPECT_NE(Slurp(dir + "/report.md").find("The curves of UAV " + std::to_string(worst + 1) + " are drawn from timeseries.csv"),
              std::string::npos)
        << dir;
  }
  fs::remove_all(dir_records);
  fs::remove_all(dir_trace);
  fs::remove_all(dir_indexed);
}

// A streamed run (RunResults, as swarm sim and the monitor write it) of 20
// vehicles, and a trace that lacks vehicle `missing`.
struct StreamedRun {
  std::string dir;
  Summary sum;
  std::unique_ptr<RunResults> results;
  std::unique_ptr<ReportTrace> trace;
};
StreamedRun Streamed(const LoadedScenario& s, const std::vector<StepRecord>& records, const std::string& name,
                     long csv_every, int missing) {
  StreamedRun run;
  run.dir = TempDir(name);
  SummaryOptions o;
  o.csv_every = csv_every;
  run.results = std::make_unique<RunResults>(run.dir, s, o);
  std::vector<int> kept;
  for (int i = 0; i < 20; ++i) {
    if (i != missing) kept.push_back(i);
  }
  run.trace = std::make_unique<ReportTrace>(20, kept);
  for (const StepRecord& r : records) {
    run.results->Add(r);
    run.trace->Add(r);
  }
  run.sum = run.results->Finish(Json::object());
  return run;
}

TEST(ReportTraceTest, ADecimatedCsvGivesTheSameCurvesThroughItsIndexAsReadWhole) {
  // GIVEN a CSV of every 3rd step (and the last: 3 does not divide the
  // steps), so its rows are not the trace's, and a trace that lacks the
  // vehicle the report must draw
  const LoadedScenario s = Generated(20, 2.0);
  const std::vector<StepRecord> records = Records(s);
  ASSERT_NE((records.size() - 1) % 3, 0u);
  const int worst = Worst(Streamed(s, records, "probe", 1, -1).sum);
  StreamedRun whole = Streamed(s, records, "whole", 3, worst), indexed = Streamed(s, records, "indexed", 3, worst);
  ASSERT_EQ(Worst(whole.sum), worst);
  // WHEN one report reads the vehicle's rows whole and the other its cells alone
  WriteReport(whole.dir, "t", "d", whole.sum, *whole.trace);
  WriteReport(indexed.dir, "t", "d", indexed.sum, *indexed.trace, indexed.results->csv_index());
  // THEN their files are the same bytes
  int files = 0;
  for (const auto& e : fs::directory_iterator(whole.dir + "/plot")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(Slurp(e.path().string()), Slurp(indexed.dir + "/plot/" + name)) << name;
    ++files;
  }
  EXPECT_EQ(files, 32);
  EXPECT_EQ(Slurp(whole.dir + "/report.md"), Slurp(indexed.dir + "/report.md"));
  EXPECT_EQ(indexed.results->csv_index()->rows(), (records.size() - 1) / 3 + 2);
  fs::remove_all(TempDir("probe"));
  fs::remove_all(whole.dir);
  fs::remove_all(indexed.dir);
}

TEST(TimeseriesWriterTest, ItsIndexHasEveryRowsCellsUntilItOutgrowsItsCap) {
  // GIVEN the records of 20 vehicles (201 rows), and a writer whose index may hold 8 kB
  const LoadedScenario s = Generated(20, 2.0);
  const std::vector<StepRecord> records = Records(s);
  const std::string dir = TempDir("index_cap");
  TimeseriesWriter csv(dir, 20, 8 * 1024);
  // WHEN the rows are written
  size_t indexed_rows = 0;
  for (const StepRecord& r : records) {
    csv.Write(r);
    if (csv.index() != nullptr) indexed_rows = csv.index()->rows();
  }
  // THEN it indexed every row while under the cap (84 bytes a row and
  // its growth: some tens of rows), and none once beyond it
  EXPECT_GT(indexed_rows, 20u);
  EXPECT_LT(indexed_rows, records.size());
  EXPECT_EQ(csv.index(), nullptr);
  // AND a writer with the default cap indexes every row, each vehicle's
  // cells where the file has them
  const std::string dir2 = TempDir("index_full");
  {
    TimeseriesWriter full(dir2, 20);
    for (const StepRecord& r : records) full.Write(r);
    full.Commit();
    ASSERT_NE(full.index(), nullptr);
    ASSERT_EQ(full.index()->rows(), records.size());
    const std::string text = Slurp(dir2 + "/timeseries.csv");
    for (size_t row : {size_t{0}, records.size() / 2, records.size() - 1}) {
      for (int i : {0, 7, 19}) {
        const auto [first, last] = full.index()->Cells(row, i);
        EXPECT_EQ(text[first], ',');
        EXPECT_TRUE(text[last] == ',' || text[last] == '\n');
        EXPECT_EQ(std::count(text.begin() + static_cast<long>(first), text.begin() + static_cast<long>(last), ','),
                  static_cast<long>(kColumnsPerVehicle));
      }
      EXPECT_EQ(full.index()->t(row), records[row].t_s);
    }
  }
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

TEST(ReportTraceTest, ACsvChangedSinceItsIndexIsAnErrorNamingItsLineNeverMisread) {
  // GIVEN a streamed run whose trace lacks the vehicle the report draws,
  // and its timeseries.csv changed afterwards: one byte more at the start
  // of line 6 (row 5), so every later byte is one off the index
  const LoadedScenario s = Generated(20, 2.0);
  const std::vector<StepRecord> records = Records(s);
  const int worst = Worst(Streamed(s, records, "probe", 1, -1).sum);
  StreamedRun run = Streamed(s, records, "changed", 1, worst);
  const std::string csv = run.dir + "/timeseries.csv";
  std::string text = Slurp(csv);
  size_t at = 0;
  for (int line = 1; line < 6; ++line) at = text.find('\n', at) + 1;
  text.insert(at, " ");
  std::ofstream(csv, std::ios::binary | std::ios::trunc) << text;
  // WHEN the report reads the vehicle back through the index
  // THEN it fails at line 6, naming the file, the line and the vehicle
  try {
    WriteReport(run.dir, "t", "d", run.sum, *run.trace, run.results->csv_index());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(csv + ":6: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vehicle " + std::to_string(worst + 1)), std::string::npos) << e.what();
  }
  fs::remove_all(TempDir("probe"));
  fs::remove_all(run.dir);
}

// Little-endian doubles, as docs/output-format.md says (what gnuplot's
// `endian=little` reads on any host).
std::vector<double> Doubles(const std::string& bytes) {
  std::vector<double> out(bytes.size() / 8);
  for (size_t k = 0; k < out.size(); ++k) {
    uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[8 * k + b])) << (8 * b);
    std::memcpy(&out[k], &bits, sizeof bits);
  }
  return out;
}

TEST(ReportTest, PlotFilesHoldTheRecordsExactlyAsRowsOfDoubles) {
  // GIVEN a 3-vehicle run of 2 s at 100 Hz (201 records)
  const LoadedScenario s = Generated(3, 2.0);
  const std::vector<StepRecord> records = Records(s);
  const std::string dir = TempDir("report_binary");
  const Summary sum = WriteRunResults(dir, s, records, SummaryOptions(), Json::object());
  // WHEN its report is drawn
  WriteReport(dir, "t", "d", sum, records);
  // THEN plot/full_<k>.bin has every record (fewer than 1000: no stride) as
  // t and the 10 signals' 30 cells in timeseries.csv's order, bit for bit
  constexpr size_t kFull = 1 + 3 * kSignalCount;
  ASSERT_EQ(kFull, 31u);
  for (int k = 1; k <= 3; ++k) {
    const std::vector<double> full = Doubles(Slurp(dir + "/plot/full_" + std::to_string(k) + ".bin"));
    ASSERT_EQ(full.size(), records.size() * kFull) << k;
    for (size_t r = 0; r < records.size(); ++r) {
      const VehicleSample& v = records[r].vehicles[static_cast<size_t>(k - 1)];
      ASSERT_EQ(full[r * kFull], records[r].t_s) << r;
      for (size_t sig = 0; sig < kSignalCount; ++sig) {
        for (int a = 0; a < 3; ++a) ASSERT_EQ(full[r * kFull + 1 + 3 * sig + a], SignalOf(v, sig)[a]) << r << " " << sig;
      }
    }
    // AND plot/steady_<k>.bin the steady window's records as t, e, tau
    const std::vector<double> steady = Doubles(Slurp(dir + "/plot/steady_" + std::to_string(k) + ".bin"));
    size_t row = 0;
    for (const StepRecord& r : records) {
      if (r.t_s < sum.steady_from_s - 1e-9) continue;
      ASSERT_LT(row * 7 + 6, steady.size());
      const VehicleSample& v = r.vehicles[static_cast<size_t>(k - 1)];
      const double want[7] = {r.t_s, v.e_m[0], v.e_m[1], v.e_m[2], v.tau_mps2[0], v.tau_mps2[1], v.tau_mps2[2]};
      for (int c = 0; c < 7; ++c) ASSERT_EQ(steady[row * 7 + static_cast<size_t>(c)], want[c]) << row << " " << c;
      ++row;
    }
    EXPECT_GT(row, 0u);
    EXPECT_EQ(steady.size(), row * 7);
  }
  // AND report.gp reads them as such, and gnuplot drew every figure
  const std::string gp = Slurp(dir + "/report.gp");
  EXPECT_NE(gp.find("binary format='%31double' endian=little"), std::string::npos);
  EXPECT_NE(gp.find("binary format='%7double' endian=little"), std::string::npos);
  for (const char* png : {"fig4_trajectory_3d.png", "fig5_errors.png", "fig7_control_steady.png", "sliding.png"}) {
    EXPECT_GT(fs::file_size(dir + "/" + png), 10000u) << png;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm::engine
