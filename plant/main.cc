// swarm_plant: the shared physics server (see plant_app.h for its topics).
#include "plant/plant_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::plant::PlantApp>(
      argc, argv, "swarm_plant", "[options] SCENARIO",
      "The physics server: integrates every vehicle's point-mass model with RK4 and\n"
      "publishes their states; waits for every agent's command each control step\n"
      "(with --realtime, late commands are not waited for and the previous ones held).\n",
      "  --without-monitor     do not wait for a monitor\n"
      "  --follow TOPIC        a leader follows this state topic: wait for its reader too\n",
      /*wants_id=*/false, /*wants_out=*/false);
}
