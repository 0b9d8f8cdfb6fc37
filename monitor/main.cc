// swarm_monitor: logs coupled errors and chattering figures (see monitor_app.h).
#include "monitor/monitor_app.h"

int main(int argc, char** argv) {
  using namespace swarm;
  return runtime::RunMain("swarm_monitor", [&] {
    const runtime::Options o = runtime::ParseOptions(
        argc, argv,
        "usage: swarm_monitor --out DIR [options] SCENARIO\n"
        "Subscribes to every agent's telemetry, prints a status line every 5 simulated seconds\n"
        "and writes DIR/timeseries.csv and DIR/summary.json (the format of `swarm sim`).\n"
        "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
        "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
        "  --startup-timeout S   wait at most S s for the agents (default 60)\n"
        "  --step-timeout S      fail if telemetry stops for S s (default 10)\n"
        "  --realtime[=F]        real-time run: incomplete steps are skipped and counted\n"
        "Exit: 0 at the end of the scenario, 2 bad input, 1 runtime failure.\n",
        false, true);
    runtime::InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    monitor::MonitorApp app(s, o);
    return app.Run();
  });
}
