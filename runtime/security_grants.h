// DDS-Security permissions of a run, derived from its formation graph and
// layout (docs/security.md): every process may publish and subscribe to
// exactly the topics its part of the run uses, so the neighbour restriction
// is enforced by the middleware, not only kept by our own code.
//
//   plant      publishes swarm/clock, swarm/states/<g> (every group),
//              swarm/fleet (and the followed vehicle's swarm/state/<id>);
//              reads swarm/commands/<g> (every group)
//   leader     publishes swarm/leader; reads swarm/clock (and the followed
//              swarm/state/<id>)
//   agent-<g>  publishes swarm/commands/<g>, swarm/telemetry/<g> and
//              swarm/errors/<g>/<h> for every neighbour group h; reads
//              swarm/leader, swarm/states/<g> and swarm/errors/<h>/<g>
//   monitor    reads swarm/telemetry/<g> (every group) and swarm/fleet
// and each process publishes its own swarm/status/<identity> and reads every
// process's (the run's lifecycle board; one topic per identity so that none
// can write another's status).
// Nobody else may write a command or a state. <g> is a group's name, its
// first vehicle id (Layout::Name).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/graph.h"
#include "dds/security.h"
#include "runtime/layout.h"

namespace swarm::runtime {

inline constexpr const char* kPlantIdentity = "plant";
inline constexpr const char* kLeaderIdentity = "leader";
inline constexpr const char* kMonitorIdentity = "monitor";
// "agent-<g>": the identity of the agent process of the group named g.
std::string AgentIdentity(uint32_t group_name);
// The identity whose process sends status `status_id` (runtime::kPlantStatusId
// and so on; an agent process's is its group's name): "plant", "agent-3".
std::string StatusIdentity(uint32_t status_id);
// Every identity of a run whose agent processes have these status ids (the
// groups' names): plant, leader, monitor, agent-<g>...
std::vector<std::string> RunIdentities(const std::vector<uint32_t>& agent_status_ids);

// The groups other than g that hold a graph neighbour of one of g's
// vehicles, ascending. The graph is undirected: g hears exactly the groups
// that hear it.
std::vector<size_t> NeighbourGroups(const Layout& layout, const core::Graph& graph, size_t g);

// One grant per process of a run with this graph and layout. follow_topic:
// the followed vehicle's state topic (swarm run --leader-follow), or "".
std::vector<dds::security::Grant> RunGrants(const core::Graph& graph, const Layout& layout,
                                            const std::string& follow_topic = "");

// The key spec of a run: RunGrants, the domain (-1: any, 0..232) and the
// run's partition (run_id "": any run, "swarm.run.*"). Protection, CA and
// validity are the spec's defaults, for the caller to set.
dds::security::KeySpec RunKeySpec(const core::Graph& graph, const Layout& layout, const std::string& follow_topic,
                                  int domain, const std::string& run_id);

}  // namespace swarm::runtime
