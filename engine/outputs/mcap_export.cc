#include "engine/outputs/mcap_export.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "engine/outputs/mcap_writer.h"
#include "engine/outputs/record.h"
#include "engine/outputs/runlog.h"
#include "foxglove_scene.pb.h"
#include "runlog.pb.h"

namespace swarm::engine {
namespace {

uint64_t Nanoseconds(double t_s) { return t_s <= 0 || !std::isfinite(t_s) ? 0 : static_cast<uint64_t>(std::llround(t_s * 1e9)); }

void Stamp(google::protobuf::Timestamp* ts, uint64_t ns) {
  ts->set_seconds(static_cast<int64_t>(ns / 1000000000));
  ts->set_nanos(static_cast<int32_t>(ns % 1000000000));
}

void Colour(foxglove::Color* c, int vehicle, double alpha) {
  // A colour per vehicle, around the hue circle by the golden angle.
  const double h = std::fmod(0.61803398875 * vehicle, 1.0) * 6.0;
  const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
  const double rgb[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
  const int k = static_cast<int>(h) % 6;
  c->set_r(0.15 + 0.85 * rgb[k][0]);
  c->set_g(0.15 + 0.85 * rgb[k][1]);
  c->set_b(0.15 + 0.85 * rgb[k][2]);
  c->set_a(alpha);
}

void Cube(foxglove::Vector3* size, double d) {
  size->set_x(d);
  size->set_y(d);
  size->set_z(d);
}

void Place(foxglove::Pose* pose, const core::Vec3& p) {
  pose->mutable_position()->set_x(p.x());
  pose->mutable_position()->set_y(p.y());
  pose->mutable_position()->set_z(p.z());
  pose->mutable_orientation()->set_w(1.0);
}

// Writes /scene from the complete steps, every `stride` steps and the last.
uint64_t WriteScene(McapWriter* w, uint16_t channel, const std::vector<StepRecord>& steps, size_t stride,
                    size_t trail_points) {
  if (steps.empty()) return 0;
  const size_t n = steps.front().vehicles.size();
  std::vector<std::deque<core::Vec3>> trails(n);
  uint64_t written = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    if (k % stride != 0 && k + 1 != steps.size()) continue;
    const StepRecord& r = steps[k];
    const uint64_t ns = Nanoseconds(r.t_s);
    foxglove::SceneUpdate update;
    for (size_t i = 0; i < n; ++i) {
      const VehicleSample& v = r.vehicles[i];
      const int id = static_cast<int>(i + 1);
      if (IsInactive(v)) {
        // Not controlling at this step (docs/network.md): out of the scene, trail restarted.
        foxglove::SceneEntityDeletion* d = update.add_deletions();
        Stamp(d->mutable_timestamp(), ns);
        d->set_type(foxglove::SceneEntityDeletion::MATCHING_ID);
        d->set_id("uav" + std::to_string(id));
        trails[i].clear();
        continue;
      }
      std::deque<core::Vec3>& trail = trails[i];
      trail.push_back(v.p_m);
      if (trail.size() > trail_points) trail.pop_front();
      foxglove::SceneEntity* e = update.add_entities();
      Stamp(e->mutable_timestamp(), ns);
      e->set_frame_id("ned");
      e->set_id("uav" + std::to_string(id));
      foxglove::KeyValuePair* kv = e->add_metadata();
      kv->set_key("|e| [m]");
      kv->set_value(std::to_string(v.e_m.norm()));
      foxglove::SpherePrimitive* body = e->add_spheres();
      Place(body->mutable_pose(), v.p_m);
      Cube(body->mutable_size(), 2.0);
      Colour(body->mutable_color(), id, 1.0);
      foxglove::CubePrimitive* desired = e->add_cubes();
      Place(desired->mutable_pose(), v.pd_m);
      Cube(desired->mutable_size(), 1.5);
      Colour(desired->mutable_color(), id, 0.35);
      foxglove::LinePrimitive* line = e->add_lines();
      line->set_type(foxglove::LinePrimitive::LINE_STRIP);
      line->mutable_pose()->mutable_orientation()->set_w(1.0);
      line->set_thickness(0.3);
      for (const core::Vec3& p : trail) {
        foxglove::Point3* q = line->add_points();
        q->set_x(p.x());
        q->set_y(p.y());
        q->set_z(p.z());
      }
      Colour(line->mutable_color(), id, 0.8);
      foxglove::TextPrimitive* label = e->add_texts();
      Place(label->mutable_pose(), v.p_m + core::Vec3(0, 0, -3.0));  // above it (NED: up is -z)
      label->set_billboard(true);
      label->set_font_size(14);
      label->set_scale_invariant(true);
      label->mutable_color()->set_r(1);
      label->mutable_color()->set_g(1);
      label->mutable_color()->set_b(1);
      label->mutable_color()->set_a(1);
      label->set_text("UAV " + std::to_string(id));
    }
    w->Write(channel, ns, ns, update.SerializeAsString());
    ++written;
  }
  return written;
}

}  // namespace

McapExportResult ExportMcap(const std::string& run_dir, const std::string& out_path, const McapExportOptions& o) {
  if (!(o.scene_rate_hz > 0) || !std::isfinite(o.scene_rate_hz)) {
    throw std::invalid_argument("--scene-rate: expected a number > 0 [Hz]");
  }
  if (!(o.trail_s >= 0) || !std::isfinite(o.trail_s)) throw std::invalid_argument("--trail: expected a number >= 0 [s]");
  McapExportResult result;
  const std::string log_path = run_dir + "/run.swlog", csv_path = run_dir + "/timeseries.csv";
  const bool from_log = std::filesystem::exists(log_path);
  if (!from_log && !std::filesystem::exists(csv_path)) {
    throw std::runtime_error(run_dir + ": neither run.swlog nor timeseries.csv (not a run folder?)");
  }
  result.source = from_log ? log_path : csv_path;

  // Read first: nothing is written when the input is bad.
  runlog::Header header;
  std::vector<StepRecord> steps = from_log ? StepRecordsFromLog(log_path, &header) : ReadTimeseriesCsv(csv_path);
  if (steps.empty()) throw std::runtime_error(result.source + ": no complete step to export");
  const size_t n = steps.front().vehicles.size();
  const double period = steps.size() > 1 ? steps[1].t_s - steps[0].t_s : header.control_period_s();

  const std::string tmp = out_path + ".partial";
  try {
    McapWriter w(tmp, "", "swarm " SWARM_VERSION);
    const std::string runlog_schema = SchemaOf(runlog::Record::descriptor()->file());
    const std::string scene_schema = SchemaOf(foxglove::SceneUpdate::descriptor()->file());
    const uint16_t telemetry_schema = w.AddSchema("swarm.runlog.Telemetry", "protobuf", runlog_schema);
    std::vector<uint16_t> telemetry(n + 1), state(n + 1);
    for (size_t i = 1; i <= n; ++i) {
      telemetry[i] = w.AddChannel(telemetry_schema, "/uav" + std::to_string(i) + "/telemetry", "protobuf");
    }
    const uint16_t scene = w.AddChannel(w.AddSchema("foxglove.SceneUpdate", "protobuf", scene_schema), "/scene",
                                        "protobuf");
    const uint16_t tf = w.AddChannel(w.AddSchema("foxglove.FrameTransforms", "protobuf", scene_schema), "/tf",
                                     "protobuf");
    result.channels = n + 2;
    foxglove::FrameTransforms transforms;
    foxglove::FrameTransform* ned = transforms.add_transforms();
    Stamp(ned->mutable_timestamp(), 0);
    ned->set_parent_frame_id("world");
    ned->set_child_frame_id("ned");
    ned->mutable_translation();
    ned->mutable_rotation()->set_x(1.0);  // half a turn about north: east -> west, down -> up
    w.Write(tf, 0, 0, transforms.SerializeAsString());

    if (from_log) {
      const uint16_t state_schema = w.AddSchema("swarm.runlog.VehicleState", "protobuf", runlog_schema);
      for (size_t i = 1; i <= n; ++i) {
        state[i] = w.AddChannel(state_schema, "/uav" + std::to_string(i) + "/state", "protobuf");
      }
      const uint16_t status = w.AddChannel(w.AddSchema("swarm.runlog.Status", "protobuf", runlog_schema), "/status",
                                           "protobuf");
      const uint16_t rejected = w.AddChannel(w.AddSchema("swarm.runlog.Record", "protobuf", runlog_schema),
                                             "/rejected", "protobuf");
      result.channels += n + 2;
      w.AddMetadata("run", {{"run_id", header.run_id()},
                            {"mode", header.mode()},
                            {"software_version", header.software_version()},
                            {"controller", header.controller()},
                            {"vehicles", std::to_string(header.vehicles())}});
      w.AddMetadata("scenario", {{"name", header.scenario_name()},
                                 {"file", header.scenario_file()},
                                 {"fnv1a64", header.scenario_fnv1a64()},
                                 {"text", header.scenario_text()}});
      uint64_t now = 0;  // newest simulated time seen [ns]
      ReadRunLog(log_path, &header, [&](const runlog::Record& r) {
        const auto on = [&](uint32_t id, double t_s, const std::vector<uint16_t>& channels,
                            const google::protobuf::Message& m) {
          const uint64_t ns = Nanoseconds(t_s);
          now = std::max(now, ns);
          if (r.has_rejected() || id < 1 || id > n) {
            w.Write(rejected, ns, ns, r.SerializeAsString());
          } else {
            w.Write(channels[id], ns, ns, m.SerializeAsString());
          }
        };
        if (r.has_telemetry()) {
          on(r.telemetry().id(), r.telemetry().t_s(), telemetry, r.telemetry());
        } else if (r.has_state()) {
          on(r.state().id(), r.state().t_s(), state, r.state());
        } else if (r.has_status()) {
          w.Write(r.has_rejected() ? rejected : status, now, now,
                  r.has_rejected() ? r.SerializeAsString() : r.status().SerializeAsString());
        } else {
          w.Write(rejected, now, now, r.SerializeAsString());
        }
      });
    } else {
      for (const StepRecord& r : steps) {
        for (size_t i = 0; i < n; ++i) {
          runlog::Telemetry t;
          t.set_id(static_cast<uint32_t>(i + 1));
          t.set_step(static_cast<uint64_t>(r.step));
          t.set_t_s(r.t_s);
          ToLog(r.vehicles[i], &t);
          w.Write(telemetry[i + 1], Nanoseconds(r.t_s), Nanoseconds(r.t_s), t.SerializeAsString());
        }
      }
    }
    const double rate = std::min(o.scene_rate_hz, period > 0 ? 1.0 / period : o.scene_rate_hz);
    const size_t stride = period > 0 ? std::max<size_t>(1, static_cast<size_t>(std::llround(1.0 / (rate * period)))) : 1;
    const size_t trail_points = 1 + static_cast<size_t>(std::llround(o.trail_s * rate));
    result.scene_messages = WriteScene(&w, scene, steps, stride, trail_points);
    w.Close();
    result.messages = w.message_count();
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  std::filesystem::rename(tmp, out_path);
  return result;
}

}  // namespace swarm::engine
