// swarm_monitor: logs coupled errors and chattering figures (see monitor_app.h).
#include "monitor/monitor_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::monitor::MonitorApp>(
      argc, argv, "swarm_monitor",
      "Subscribes to every agent's telemetry, prints a status line every 5 simulated seconds\n"
      "and writes DIR/timeseries.csv and DIR/summary.json (the format of `swarm sim`);\n"
      "in real-time mode, steps that never complete are skipped and counted.",
      /*wants_id=*/false, /*wants_out=*/true);
}
