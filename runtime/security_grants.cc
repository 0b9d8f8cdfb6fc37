#include "runtime/security_grants.h"

#include <set>

#include "dds/topics.h"
#include "runtime/options.h"
#include "runtime/status_board.h"

namespace swarm::runtime {

std::string AgentIdentity(uint32_t group_name) { return "agent-" + std::to_string(group_name); }

std::string StatusIdentity(uint32_t status_id) {
  if (status_id == kPlantStatusId) return kPlantIdentity;
  if (status_id == kLeaderStatusId) return kLeaderIdentity;
  if (status_id == kMonitorStatusId) return kMonitorIdentity;
  return AgentIdentity(status_id);
}

std::vector<std::string> RunIdentities(const std::vector<uint32_t>& agent_status_ids) {
  std::vector<std::string> identities{kPlantIdentity, kLeaderIdentity, kMonitorIdentity};
  for (uint32_t g : agent_status_ids) identities.push_back(AgentIdentity(g));
  return identities;
}

std::vector<size_t> NeighbourGroups(const Layout& layout, const core::Graph& graph, size_t g) {
  std::set<size_t> groups;
  for (uint32_t id : layout.group(g)) {
    for (int j : graph.neighbours(static_cast<int>(id) - 1)) {
      const size_t h = layout.GroupOf(static_cast<uint32_t>(j + 1));
      if (h != g) groups.insert(h);
    }
  }
  return {groups.begin(), groups.end()};
}

std::vector<dds::security::Grant> RunGrants(const core::Graph& graph, const Layout& layout,
                                            const std::string& follow_topic) {
  using dds::security::Grant;
  // Statuses: each identity writes its own topic and reads everyone's.
  std::vector<std::string> statuses;
  for (const std::string& identity : RunIdentities(layout.Names())) statuses.push_back(dds::StatusTopic(identity));
  auto with_statuses = [&statuses](std::vector<std::string> topics) {
    topics.insert(topics.end(), statuses.begin(), statuses.end());
    return topics;
  };
  Grant plant{kPlantIdentity, {dds::ClockTopic(), dds::FleetTopic(), dds::StatusTopic(kPlantIdentity)},
              with_statuses({})};
  Grant leader{kLeaderIdentity, {dds::LeaderTopic(), dds::StatusTopic(kLeaderIdentity)},
               with_statuses({dds::ClockTopic()})};
  Grant monitor{kMonitorIdentity, {dds::StatusTopic(kMonitorIdentity)}, with_statuses({dds::FleetTopic()})};
  if (!follow_topic.empty()) {
    plant.publish.push_back(follow_topic);
    leader.subscribe.push_back(follow_topic);
  }
  std::vector<Grant> agents;
  for (size_t g = 0; g < layout.size(); ++g) {
    const uint32_t name = layout.Name(g);
    plant.publish.push_back(dds::StatesTopic(name));
    plant.subscribe.push_back(dds::CommandsTopic(name));
    monitor.subscribe.push_back(dds::TelemetryTopic(name));
    Grant agent{AgentIdentity(name),
                {dds::CommandsTopic(name), dds::TelemetryTopic(name), dds::StatusTopic(AgentIdentity(name))},
                with_statuses({dds::LeaderTopic(), dds::StatesTopic(name)})};
    for (size_t h : NeighbourGroups(layout, graph, g)) {
      agent.publish.push_back(dds::ErrorsTopic(name, layout.Name(h)));
      agent.subscribe.push_back(dds::ErrorsTopic(layout.Name(h), name));
    }
    agents.push_back(std::move(agent));
  }
  std::vector<Grant> grants{std::move(plant), std::move(leader), std::move(monitor)};
  for (Grant& a : agents) grants.push_back(std::move(a));
  return grants;
}

dds::security::KeySpec RunKeySpec(const core::Graph& graph, const Layout& layout, const std::string& follow_topic,
                                  int domain, const std::string& run_id) {
  dds::security::KeySpec spec;
  spec.grants = RunGrants(graph, layout, follow_topic);
  if (domain >= 0) spec.domain_min = spec.domain_max = static_cast<uint32_t>(domain);
  spec.partition = run_id.empty() ? RunPartition("*") : RunPartition(run_id);
  return spec;
}

}  // namespace swarm::runtime
