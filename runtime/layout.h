// How the controllers of a run are spread over agent processes: its groups,
// each the vehicle ids one swarm_agent process runs (--id). The per-step
// streams are batched per group (docs/dds.md, "Groups"): the plant sends a
// group its vehicles' states in one sample and reads its commands in one;
// group A sends group B, in one sample a step, the errors of A's vehicles that
// are neighbours of B's. Every process of a run takes the same layout
// (--layout, which swarm run passes; it is part of every process's identity
// on swarm/status, so processes started with different layouts refuse to
// run).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace swarm::runtime {

class Layout {
 public:
  // One group per vehicle.
  explicit Layout(uint32_t vehicles);
  // SPEC: "" (one group per vehicle), "chunks:K" (1-K, K+1-2K, ...), or the
  // groups as id lists separated by '/', e.g. "1-3/4-5" or "1,4/2,3,5"; a
  // vehicle not listed runs alone. `own` (an agent's --id, may be empty)
  // must be one group of it; with SPEC "" it becomes one, the others alone.
  // Throws std::invalid_argument naming `opt` and what is wrong: an id out
  // of 1..vehicles, an id in two groups, `own` split or merged with others.
  static Layout Parse(const std::string& opt, const std::string& spec, uint32_t vehicles,
                      const std::vector<uint32_t>& own = {});

  size_t size() const { return groups_.size(); }
  const std::vector<uint32_t>& group(size_t g) const { return groups_[g]; }
  // The group of vehicle `id` (1..vehicles).
  size_t GroupOf(uint32_t id) const { return group_of_[id - 1]; }
  // A group's name in topic names: its first (smallest) id.
  uint32_t Name(size_t g) const { return groups_[g].front(); }
  // Every group's name, in group order: the agent processes' status ids.
  std::vector<uint32_t> Names() const;
  uint32_t vehicles() const { return static_cast<uint32_t>(group_of_.size()); }
  // "1-3/4-5": the groups in order of their first id, each in ascending
  // ranges; the same layout always gives the same text.
  std::string Canonical() const;
  // FNV-1a 64 of Canonical(), 16 hex digits: what swarm/status carries.
  std::string Hash() const;

 private:
  Layout() = default;
  void Index();
  std::vector<std::vector<uint32_t>> groups_;  // ascending ids, groups by first id
  std::vector<size_t> group_of_;
};

// Status names of the agent processes of groups of several vehicles:
// group name -> "agents 1-500" (runtime::SetAgentGroupNames).
std::map<uint32_t, std::string> AgentGroupNames(const Layout& layout);

// True when a process name from a message stands for several: one agent
// process of several controllers ("agents 1-500", as AgentGroupNames and the
// launcher name it) or a list of names ("the plant, agent 3"), so that the
// verb agrees ("are gone", "were killed").
bool NamesSeveral(const std::string& name);

// "1-3,7": ascending ids as ranges (the form --id takes).
std::string IdRanges(const std::vector<uint32_t>& ids);
// "1, 2", "3-5, 9": ascending ids for a message, three or more in a row as
// a range (the 500 vehicles of a host lost are one range, not 500 numbers).
std::string IdsInProse(const std::vector<uint32_t>& ids);

}  // namespace swarm::runtime
