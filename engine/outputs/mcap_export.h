// `swarm export RUN_DIR --mcap`: a run as an MCAP file with Protobuf schemas,
// for Foxglove and the ROS 2 tools (docs/output-format.md, "MCAP export").
//
// From RUN_DIR/run.swlog (a DDS run) every sample the monitor saw goes to a
// channel of its own: /uav<i>/telemetry (swarm.runlog.Telemetry),
// /uav<i>/state (swarm.runlog.VehicleState), /status (swarm.runlog.Status),
// and the samples the monitor rejected to /rejected (swarm.runlog.Record,
// with the reason). From RUN_DIR/timeseries.csv (a `swarm sim` run) only the
// telemetry exists. Both add /scene (foxglove.SceneUpdate: each UAV as a
// sphere with its label, its desired position as a cube, the trail of its
// last seconds) and /tf (foxglove.FrameTransforms: frame "ned" of the data in
// a z-up frame "world", the NED frame turned half a turn about north).
// Messages are stamped with the simulated time they carry (t = 0 at the run's
// start); a status, which carries none, with the newest simulated time seen
// before it.
#pragma once

#include <cstdint>
#include <string>

namespace swarm::engine {

struct McapExportOptions {
  double scene_rate_hz = 10.0;  // /scene messages per simulated second (each control step at most)
  double trail_s = 10.0;        // length of each UAV's trail
};

struct McapExportResult {
  std::string source;  // the file read: run.swlog or timeseries.csv
  uint64_t messages = 0;
  size_t channels = 0;
  uint64_t scene_messages = 0;
};

// Writes out_path (via out_path.partial, renamed when complete). Throws
// std::invalid_argument for bad options, std::runtime_error naming the file
// that cannot be read or written.
McapExportResult ExportMcap(const std::string& run_dir, const std::string& out_path, const McapExportOptions& o);

}  // namespace swarm::engine
