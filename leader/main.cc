// swarm_leader: the virtual leader process (see leader_app.h for its topics).
#include "leader/leader_app.h"

int main(int argc, char** argv) {
  using namespace swarm;
  return runtime::RunMain("swarm_leader", [&] {
    const runtime::Options o = runtime::ParseOptions(
        argc, argv,
        "usage: swarm_leader [options] SCENARIO\n"
        "The virtual leader: publishes the scenario's leader trajectory and formation frame\n"
        "each control step, one step ahead of the plant's clock.\n"
        "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
        "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
        "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
        "  --step-timeout S      fail if the plant's clock stops for S s (default 10)\n"
        "  --realtime[=F]        accepted for symmetry (the plant paces)\n"
        "Exit: 0 at the end of the scenario, 2 bad input, 1 runtime failure.\n",
        false, false);
    runtime::InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    leader::LeaderApp app(s, o);
    return app.Run();
  });
}
