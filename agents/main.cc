// swarm_agent: the controller process of one UAV, or of several (--id 1-5),
// each an AgentApp (see agent_app.h for its topics) on one shared participant.
#include <algorithm>
#include <thread>

#include "agents/agent_app.h"
#include "engine/cmdline/log.h"
#include "runtime/lifecycle.h"
#include "runtime/security_grants.h"

namespace {

namespace runtime = swarm::runtime;

std::string ParticipantName(const std::vector<uint32_t>& ids) {
  std::string name = "swarm_agent_" + std::to_string(ids.front());
  if (ids.size() > 1) name += "_to_" + std::to_string(ids.back());
  return name;
}

int RunAgents(const swarm::engine::LoadedScenario& s, const runtime::Options& o) {
  for (uint32_t id : o.ids) {
    if (id > s.scenario.vehicles.size()) {
      throw std::invalid_argument("--id " + std::to_string(id) + ": the scenario has vehicles 1.." +
                                  std::to_string(s.scenario.vehicles.size()));
    }
  }
  const runtime::Layout layout =
      runtime::Layout::Parse("--layout", o.layout, static_cast<uint32_t>(s.scenario.vehicles.size()), o.ids);
  swarm::dds::Participant participant(runtime::MakeParticipantConfig(o, ParticipantName(o.ids), runtime::AgentIdentity(layout.Name(layout.GroupOf(o.ids.front())))));
  // Errors between this process's controllers go over the bus (local_bus.h).
  swarm::agents::LocalBus bus(o.ids);
  runtime::SetAgentGroupNames(runtime::AgentGroupNames(layout));
  // One status for the process (its group's first vehicle id), whatever the
  // number of its controllers: each is a member (ready when all are, ...).
  // Its news wakes no controller: each looks at the board at its own watch
  // period (AgentApp::Run, runtime::WatchPeriod).
  runtime::StatusBoard status(participant, layout.Name(layout.GroupOf(o.ids.front())), runtime::Role::kAgent,
                              runtime::MakeIdentity(s, o));
  status.SetMembers(o.ids.size());
  std::vector<uint32_t> watched{runtime::kPlantStatusId, runtime::kLeaderStatusId};
  if (o.with_monitor) watched.push_back(runtime::kMonitorStatusId);
  status.Watch(watched);
  // The process's DDS endpoints, batched (group_link.h).
  swarm::agents::GroupLink link(s, o, layout, o.ids, participant);
  link.OnAlive([&status](uint32_t id) { status.Alive(id); });  // their data: the plant and the leader live
  std::vector<std::unique_ptr<swarm::agents::AgentApp>> apps;
  // The readers closed before any controller is destroyed: a callback
  // reaches the controllers.
  struct CloseAll {
    swarm::agents::GroupLink& link;
    ~CloseAll() { link.CloseReaders(); }
  } close_all{link};
  for (uint32_t id : o.ids) apps.push_back(std::make_unique<swarm::agents::AgentApp>(s, o, id, bus, status, link));
  bus.Seal();
  link.Open();
  int code = runtime::kExitRuntime;
  if (apps.size() == 1) {
    code = apps.front()->Run();
  } else {
    // One thread per controller: each waits for its own parties and steps in
    // its own listeners; the process fails if any of them does.
    std::vector<int> codes(apps.size(), runtime::kExitRuntime);
    std::vector<std::thread> threads;
    for (size_t k = 0; k < apps.size(); ++k) {
      threads.emplace_back([&, k] { codes[k] = runtime::RunMain("swarm_agent", [&] { return apps[k]->Run(); }); });
    }
    for (std::thread& t : threads) t.join();
    code = *std::max_element(codes.begin(), codes.end());
  }
  if (code == runtime::kExitOk) {
    // What this process heard over DDS, per sending vehicle: its vehicles'
    // neighbours in other processes, and nothing else.
    swarm::engine::log::Info(runtime::StatusName(link.name()) + ": error samples received over DDS from vehicles: " +
                             link.ReceivedFrom() + "; refused " + std::to_string(link.rejected()));
    // The outputs are the monitor's: the process waits for its done (once,
    // for all its controllers), and fails if it fails or is never heard.
    if (o.with_monitor) runtime::AwaitMonitor(status);
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::ProcessMain(
      argc, argv, "swarm_agent",
      "The controller of vehicle I: reads its own state, the leader and its graph neighbours'\n"
      "errors over DDS and publishes its command, its error and its telemetry.\n"
      "--id takes one vehicle (3) or several (1-5, 1,4,7-9): one controller each, in one process\n"
      "and one DDS participant, whose samples go in one batch per topic and step (docs/dds.md,\n"
      "Groups); errors between neighbours of the same process are handed over in memory. Every\n"
      "process of the run is then told the groups: --layout (or $SWARM_LAYOUT).",
      /*wants_id=*/true, /*wants_out=*/false, RunAgents);
}

