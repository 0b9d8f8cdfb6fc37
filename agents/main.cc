// swarm_agent: one UAV's controller process (see agent_app.h for its topics).
#include "agents/agent_app.h"

int main(int argc, char** argv) {
  return swarm::runtime::ProcessMain<swarm::agents::AgentApp>(
      argc, argv, "swarm_agent", "--id I [options] SCENARIO",
      "The controller of vehicle I: reads its own state, the leader and its graph neighbours'\n"
      "errors over DDS and publishes its command, its error and its telemetry.\n",
      "  --without-monitor     do not wait for a monitor\n"
      "  --inject-nan-at K     test hook: send a NaN command at step K\n",
      /*wants_id=*/true, /*wants_out=*/false);
}
