// engine/outputs/signals.h: the one list of recorded signals agrees with the run
// log's schema, and drives the CSV columns and the run-log conversions.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "engine/outputs/record.h"
#include "engine/outputs/runlog.h"
#include "runlog.pb.h"

namespace swarm::engine {
namespace {

// Signal k of the sample is (k + 0.25, -k, k * 1e-300): every signal and axis differs.
VehicleSample Distinct() {
  VehicleSample v;
  for (size_t k = 0; k < kSignalCount; ++k) SignalOf(v, k) = core::Vec3(k + 0.25, -double(k), k * 1e-300);
  return v;
}

TEST(SignalsTest, TheRunLogTelemetryHasExactlyTheListedSignals) {
  // GIVEN the run log's Telemetry message
  const google::protobuf::Descriptor* d = runlog::Telemetry::descriptor();
  // THEN each listed signal is a Vec3 field of the same name
  for (const SignalInfo& s : kSignals) {
    const google::protobuf::FieldDescriptor* f = d->FindFieldByName(s.member);
    ASSERT_NE(f, nullptr) << s.member;
    EXPECT_EQ(f->message_type(), runlog::Vec3::descriptor()) << s.member;
  }
  // AND it has no Vec3 field that the list lacks
  size_t vec3 = 0;
  for (int i = 0; i < d->field_count(); ++i) vec3 += d->field(i)->message_type() == runlog::Vec3::descriptor();
  EXPECT_EQ(vec3, kSignalCount);
}

TEST(SignalsTest, ColumnsFollowTheList) {
  std::ostringstream out;
  WriteCsvHeader(out, 2);
  std::string header = out.str();
  ASSERT_EQ(header.back(), '\n');
  header.pop_back();
  std::vector<std::string> names;
  std::istringstream cells(header);
  for (std::string c; std::getline(cells, c, ',');) names.push_back(c);
  ASSERT_EQ(names.size(), 1 + 2 * kColumnsPerVehicle);
  EXPECT_EQ(names[0], "t");
  EXPECT_EQ(names[1], "p1_x");
  EXPECT_EQ(names[1 + Index(SignalId::tau_f_mps2) * 3 + 1], "tau_f1_y");
  EXPECT_EQ(names[1 + kColumnsPerVehicle + Index(SignalId::u_mps2) * 3 + 2], "u2_z");
  // AND a row has as many cells, in the same order
  StepRecord r;
  r.vehicles = {Distinct(), Distinct()};
  std::ostringstream row;
  WriteCsvRow(row, r);
  std::istringstream rc(row.str());
  std::vector<double> v;
  for (std::string c; std::getline(rc, c, ',');) v.push_back(std::stod(c));
  ASSERT_EQ(v.size(), names.size());
  EXPECT_EQ(v[1 + Index(SignalId::tau_f_mps2) * 3], Index(SignalId::tau_f_mps2) + 0.25);
}

TEST(SignalsTest, RunLogConversionKeepsEachSignalInItsField) {
  // GIVEN a sample whose signals all differ WHEN put into a logged Telemetry
  const VehicleSample v = Distinct();
  runlog::Telemetry t;
  ToLog(v, &t);
  // THEN each field, found by its name, holds its own signal
  const google::protobuf::Reflection* refl = t.GetReflection();
  for (size_t k = 0; k < kSignalCount; ++k) {
    const auto& m = static_cast<const runlog::Vec3&>(
        refl->GetMessage(t, runlog::Telemetry::descriptor()->FindFieldByName(kSignals[k].member)));
    EXPECT_EQ(m.x(), k + 0.25) << kSignals[k].member;
    EXPECT_EQ(m.z(), k * 1e-300) << kSignals[k].member;
  }
  // AND reads back the same
  const VehicleSample back = FromLog(t);
  for (size_t k = 0; k < kSignalCount; ++k) EXPECT_EQ(SignalOf(back, k), SignalOf(v, k)) << kSignals[k].member;
}

}  // namespace
}  // namespace swarm::engine
