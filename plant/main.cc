// swarm_plant: the shared physics server (see plant_app.h for its topics).
#include "plant/plant_app.h"

int main(int argc, char** argv) {
  using namespace swarm;
  return runtime::RunMain("swarm_plant", [&] {
    const runtime::Options o = runtime::ParseOptions(
        argc, argv,
        "usage: swarm_plant [options] SCENARIO\n"
        "The physics server: integrates every vehicle's point-mass model with RK4 and\n"
        "publishes their states; waits for every agent's command each control step.\n"
        "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
        "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
        "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
        "  --step-timeout S      fail if a step's commands are missing for S s (default 10)\n"
        "  --realtime[=F]        pace at F x real time; late commands are not waited for\n"
        "  --without-monitor     do not wait for a monitor\n"
        "Exit: 0 at the end of the scenario, 2 bad input, 1 runtime failure.\n",
        false, false);
    runtime::InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    plant::PlantApp app(s, o);
    return app.Run();
  });
}
