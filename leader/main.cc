// swarm_leader: the virtual leader process (see leader_app.h for its topics).
#include "leader/leader_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::leader::LeaderApp>(
      argc, argv, "swarm_leader", "[options] SCENARIO",
      "The virtual leader: publishes the scenario's leader trajectory and formation frame\n"
      "for every control step, in blocks of 16 steps kept ahead of the plant's clock.\n",
      "  --follow TOPIC        non-virtual leader: forward the swarm::msg::VehicleState samples\n"
      "                        of a real vehicle on TOPIC instead of the scenario's trajectory\n"
      "                        (one step at a time, one step ahead of the clock)\n", /*wants_id=*/false, /*wants_out=*/false);
}
