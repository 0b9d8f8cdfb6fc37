// engine/runlog and the CSV reader: what is written reads back the same, and
// damaged files are refused with a message naming the file.
#include "engine/outputs/runlog.h"

#include <cstring>
#include <random>
#include <cmath>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>


namespace swarm::engine {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("swarm_runlog_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

runlog::Record Telemetry(uint32_t id, uint64_t step) {
  runlog::Record r;
  runlog::Telemetry* t = r.mutable_telemetry();
  t->set_id(id);
  t->set_step(step);
  t->set_t_s(0.01 * step);
  const core::Vec3 v(id + 1.0 / 3, step - 2.0 / 7, -1e-17 * id);
  for (runlog::Vec3* f : {t->mutable_p_m(), t->mutable_pd_m(), t->mutable_e_m(), t->mutable_ec_m(), t->mutable_s(),
                          t->mutable_tau_mps2(), t->mutable_tau_s_mps2(), t->mutable_tau_f_mps2(), t->mutable_u_mps2()}) {
    *f = ToLog(v);
  }
  return r;
}

TEST(RunLogTest, RecordsReadBackInOrderWithTheHeaderAndSchema) {
  const std::string path = TempPath("a.swlog");
  runlog::Header h;
  h.set_scenario_name("unit");
  h.set_vehicles(2);
  {
    RunLogWriter w(path, h);
    for (uint64_t k = 0; k < 3; ++k) {
      for (uint32_t id = 1; id <= 2; ++id) {
        runlog::Record r = Telemetry(id, k);
        w.Write(&r);
      }
    }
    runlog::Record rejected = Telemetry(1, 0);
    rejected.set_rejected("duplicate");
    w.Write(&rejected);
    EXPECT_FALSE(std::filesystem::exists(path));  // only the .partial until Commit
    w.Commit();
  }
  runlog::Header back;
  std::vector<runlog::Record> records;
  ReadRunLog(path, &back, [&](const runlog::Record& r) { records.push_back(r); });
  EXPECT_EQ(back.format(), "swarm-runlog");
  EXPECT_EQ(back.scenario_name(), "unit");
  EXPECT_GT(back.schema().file_size(), 0);  // self-describing
  ASSERT_EQ(records.size(), 7u);
  for (size_t k = 0; k < records.size(); ++k) EXPECT_EQ(records[k].seq(), k);
  EXPECT_EQ(records[3].telemetry().id(), 2u);
  EXPECT_EQ(records[3].telemetry().step(), 1u);
  EXPECT_EQ(records[3].telemetry().p_m().x(), 2 + 1.0 / 3);  // bit-exact
  // The CSV rebuilt from the log has the 3 complete steps; the rejected record is left out.
  const std::vector<StepRecord> steps = StepRecordsFromLog(path, &back);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[2].vehicles[1].tau_mps2.y(), 2 - 2.0 / 7);
  std::filesystem::remove(path);
}

TEST(RunLogTest, AbortLeavesNothingAndDamagedFilesAreRefused) {
  const std::string path = TempPath("b.swlog");
  {
    RunLogWriter w(path, runlog::Header());
    runlog::Record r = Telemetry(1, 0);
    w.Write(&r);
  }  // destroyed without Commit
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  {
    RunLogWriter w(path, runlog::Header());
    for (int k = 0; k < 10; ++k) {
      runlog::Record r = Telemetry(1, k);
      w.Write(&r);
    }
    w.Commit();
  }
  // Truncate in the middle of a record.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 7);
  runlog::Header h;
  try {
    ReadRunLog(path, &h, [](const runlog::Record&) {});
    ADD_FAILURE() << "a truncated log was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("record 9"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::trunc) << "not a log";
  EXPECT_THROW(ReadRunLog(path, &h, [](const runlog::Record&) {}), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(TimeseriesCsvTest, RoundTripAndMalformedLines) {
  StepRecord r;
  r.t_s = 0.01;
  r.vehicles.resize(2);
  r.vehicles[0].e_m = core::Vec3(1.0 / 3, -2.0 / 3, 1e-300);
  r.vehicles[1].u_mps2 = core::Vec3(-1, 0, 1);
  std::ostringstream csv;
  WriteCsvHeader(csv, 2);
  WriteCsvRow(csv, r);
  const std::string path = TempPath("t.csv");
  std::ofstream(path) << csv.str();
  const std::vector<StepRecord> back = ReadTimeseriesCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].vehicles[0].e_m, r.vehicles[0].e_m);  // the shortest form round-trips exactly
  EXPECT_EQ(back[0].vehicles[1].u_mps2, r.vehicles[1].u_mps2);
  std::ofstream(path, std::ios::app) << "0.02,1,2\n";
  try {
    ReadTimeseriesCsv(path);
    ADD_FAILURE() << "a short row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3:"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// A file of another signal list (an older version's, without tau_a, whose
// column count could also divide by this version's) is refused at its
// header, naming the first column that differs, not misread.
TEST(TimeseriesCsvTest, AHeaderOfAnotherSignalListIsRefusedNotMisread) {
  std::ostringstream csv;
  WriteCsvHeader(csv, 10);
  std::string header = csv.str();
  // Drop every tau_a column: 27 signals' columns per vehicle, 270 in all,
  // which this version would take for 9 vehicles.
  std::string old_header;
  std::istringstream cells(header.substr(0, header.size() - 1));
  for (std::string c; std::getline(cells, c, ',');) {
    if (c.rfind("tau_a", 0) != 0) old_header += (old_header.empty() ? "" : ",") + c;
  }
  ASSERT_EQ(std::count(old_header.begin(), old_header.end(), ','), 270);
  const std::string path = TempPath("old.csv");
  std::ofstream(path) << old_header << "\n";
  try {
    ReadTimeseriesCsv(path);
    ADD_FAILURE() << "an old header was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1: column "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 'tau_a1_x'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(TimeseriesCsvTest, ShortestFormRoundTripsEveryDoubleBitForBit) {
  // GIVEN doubles of every magnitude (fixed seed: random bit patterns, so
  // subnormals and extreme exponents too), -0 and values with short decimals
  std::mt19937_64 rng(20261215);
  std::vector<double> values{0.0, -0.0, 0.1, 1.0 / 3, 1e-300, 5e-324, 1.7976931348623157e308, -2.5, 100.0};
  while (values.size() < kColumnsPerVehicle * 40) {
    const uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) values.push_back(d);
  }
  std::vector<StepRecord> rows;
  for (size_t k = 0; k + kColumnsPerVehicle <= values.size(); k += kColumnsPerVehicle) {
    StepRecord r;
    r.t_s = values[k];
    r.vehicles.resize(1);
    for (size_t s = 0; s < kSignalCount; ++s) {
      SignalOf(r.vehicles[0], s) = core::Vec3(values[k + 3 * s], values[k + 3 * s + 1], values[k + 3 * s + 2]);
    }
    rows.push_back(r);
  }
  // WHEN written and read back
  std::ostringstream csv;
  WriteCsvHeader(csv, 1);
  for (const StepRecord& r : rows) WriteCsvRow(csv, r);
  const std::string path = TempPath("shortest.csv");
  std::ofstream(path) << csv.str();
  const std::vector<StepRecord> back = ReadTimeseriesCsv(path);
  // THEN every value is the same double, bit for bit (-0 stays -0)
  ASSERT_EQ(back.size(), rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(std::memcmp(&back[k].t_s, &rows[k].t_s, sizeof(double)), 0) << k;
    for (size_t s = 0; s < kSignalCount; ++s) {
      for (int a = 0; a < 3; ++a) {
        const double want = SignalOf(rows[k].vehicles[0], s)[a], got = SignalOf(back[k].vehicles[0], s)[a];
        EXPECT_EQ(std::memcmp(&want, &got, sizeof(double)), 0) << k << " " << s << " " << a << ": " << want;
      }
    }
  }
  // AND short decimals stay short ("0.1", not 0.10000000000000001)
  EXPECT_NE(csv.str().find(",0.1,"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace swarm::engine
