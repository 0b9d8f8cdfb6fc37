// swarm_monitor: logs coupled errors and chattering figures (see monitor_app.h).
#include "monitor/monitor_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::monitor::MonitorApp>(
      argc, argv, "swarm_monitor", "--out DIR [options] SCENARIO",
      "Subscribes to every agent's telemetry, prints a status line every 5 simulated seconds\n"
      "and writes DIR/timeseries.csv and DIR/summary.json (the format of `swarm sim`);\n"
      "in real-time mode, steps that never complete are skipped and counted.\n",
      "  --steady-from S       start of the steady-state window [s] (default 0.6 x horizon)\n"
      "  --tail-from S         start of the tail window for max |e| [s] (default 0.8 x horizon)\n"
      "  --band M              convergence band for the settling time [m] (default 0.1)\n"
      "  --allow-degraded      exit 0, not 3, when the run completed degraded (summary.json health)\n",
      /*wants_id=*/false, /*wants_out=*/true);
}
