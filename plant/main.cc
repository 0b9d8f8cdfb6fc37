// swarm_plant: the shared physics server (see plant_app.h for its topics).
#include "plant/plant_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::plant::PlantApp>(
      argc, argv, "swarm_plant",
      "The physics server: integrates every vehicle's point-mass model with RK4 and\n"
      "publishes their states; waits for every agent's command each control step\n"
      "(with --realtime, late commands are not waited for and the previous ones held).\n"
      "With --follow TOPIC (a leader follows that vehicle), it waits for the leader's reader too.",
      /*wants_id=*/false, /*wants_out=*/false);
}
