// swarm_agent: one UAV's controller process (see agent_app.h for its topics).
#include "agents/agent_app.h"

int main(int argc, char** argv) {
  using namespace swarm;
  return runtime::RunMain("swarm_agent", [&] {
    const runtime::Options o = runtime::ParseOptions(
        argc, argv,
        "usage: swarm_agent --id I [options] SCENARIO\n"
        "The controller of vehicle I: reads its own state, the leader and its graph neighbours'\n"
        "errors over DDS and publishes its command, its error and its telemetry.\n"
        "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
        "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
        "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
        "  --step-timeout S      fail if a step makes no progress for S s (default 10)\n"
        "  --realtime[=F]        real-time mode (the plant paces; late steps are skipped)\n"
        "  --without-monitor     do not wait for a monitor\n"
        "  --inject-nan-at K     test hook: send a NaN command at step K\n"
        "Exit: 0 at the end of the scenario, 2 bad input, 1 runtime failure.\n",
        /*wants_id=*/true, /*wants_out=*/false);
    runtime::InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    agents::AgentApp app(s, o);
    return app.Run();
  });
}
