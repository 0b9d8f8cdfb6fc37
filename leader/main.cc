// swarm_leader: the virtual leader process (see leader_app.h for its topics).
#include "leader/leader_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::leader::LeaderApp>(
      argc, argv, "swarm_leader",
      "The virtual leader: publishes the scenario's leader trajectory and formation frame\n"
      "for every control step, in blocks of 16 steps kept ahead of the plant's clock.\n"
      "With --follow TOPIC, a non-virtual leader: it forwards the swarm::msg::VehicleState\n"
      "samples of a real vehicle on TOPIC instead (one step at a time, one step ahead of the clock).",
      /*wants_id=*/false, /*wants_out=*/false);
}
