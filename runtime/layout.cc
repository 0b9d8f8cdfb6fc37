#include "runtime/layout.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "runtime/options.h"

namespace swarm::runtime {

namespace {

// Ascending ids written run by run: a run of at least `min_range` ids in a
// row as "first-last", a shorter one id by id; pieces joined by `sep`.
std::string JoinRuns(const std::vector<uint32_t>& ids, const char* sep, size_t min_range) {
  std::string s;
  const auto put = [&](const std::string& piece) { s += (s.empty() ? "" : sep) + piece; };
  for (size_t k = 0; k < ids.size();) {
    size_t e = k;
    while (e + 1 < ids.size() && ids[e + 1] == ids[e] + 1) ++e;
    if (e - k + 1 >= min_range) {
      put(std::to_string(ids[k]) + "-" + std::to_string(ids[e]));
    } else {
      for (size_t j = k; j <= e; ++j) put(std::to_string(ids[j]));
    }
    k = e + 1;
  }
  return s;
}

}  // namespace

std::string IdRanges(const std::vector<uint32_t>& ids) { return JoinRuns(ids, ",", 2); }

std::string IdsInProse(const std::vector<uint32_t>& ids) { return JoinRuns(ids, ", ", 3); }

Layout::Layout(uint32_t vehicles) {
  for (uint32_t id = 1; id <= vehicles; ++id) groups_.push_back({id});
  Index();
}

void Layout::Index() {
  std::sort(groups_.begin(), groups_.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  uint32_t n = 0;
  for (const auto& g : groups_) n += static_cast<uint32_t>(g.size());
  group_of_.assign(n, 0);
  for (size_t g = 0; g < groups_.size(); ++g) {
    for (uint32_t id : groups_[g]) group_of_[id - 1] = g;
  }
}

Layout Layout::Parse(const std::string& opt, const std::string& spec, uint32_t vehicles,
                     const std::vector<uint32_t>& own) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(opt + " '" + spec + "': " + why);
  };
  std::vector<std::vector<uint32_t>> groups;
  if (spec.rfind("chunks:", 0) == 0) {
    const std::string k_text = spec.substr(7);
    char* end = nullptr;
    const unsigned long k = std::strtoul(k_text.c_str(), &end, 10);
    if (k_text.empty() || *end != '\0' || k < 1 || k > 1000000) throw bad("expected chunks:K with a whole K >= 1");
    for (uint32_t first = 1; first <= vehicles; first += static_cast<uint32_t>(k)) {
      std::vector<uint32_t> g;
      for (uint32_t id = first; id <= vehicles && id < first + k; ++id) g.push_back(id);
      groups.push_back(g);
    }
  } else if (!spec.empty()) {
    size_t from = 0;
    for (;;) {
      const size_t slash = spec.find('/', from);
      const std::string part = spec.substr(from, slash == std::string::npos ? std::string::npos : slash - from);
      try {
        groups.push_back(ParseIdList(opt, part));
      } catch (const std::invalid_argument& e) {
        throw bad(std::string("group '") + part + "': " + e.what());
      }
      if (slash == std::string::npos) break;
      from = slash + 1;
    }
  } else if (!own.empty()) {
    groups.push_back(own);
  }
  std::vector<int> seen(vehicles, 0);
  for (const auto& g : groups) {
    for (uint32_t id : g) {
      if (id < 1 || id > vehicles) {
        throw bad("vehicle " + std::to_string(id) + ": the scenario has vehicles 1.." + std::to_string(vehicles));
      }
      if (seen[id - 1]++) throw bad("vehicle " + std::to_string(id) + " is in two groups");
    }
  }
  for (uint32_t id = 1; id <= vehicles; ++id) {
    if (!seen[id - 1]) groups.push_back({id});  // not listed: runs alone
  }
  Layout l;
  l.groups_ = std::move(groups);
  l.Index();
  if (!own.empty() && l.group(l.GroupOf(own.front())) != own) {
    throw bad("--id " + IdRanges(own) + " is not one of its groups (" + l.Canonical() +
              "): every agent process runs exactly one group");
  }
  return l;
}

std::map<uint32_t, std::string> AgentGroupNames(const Layout& layout) {
  std::map<uint32_t, std::string> names;
  for (size_t g = 0; g < layout.size(); ++g) {
    if (layout.group(g).size() > 1) names[layout.Name(g)] = "agents " + IdRanges(layout.group(g));
  }
  return names;
}

bool NamesSeveral(const std::string& name) {
  return name.find(", ") != std::string::npos || name.rfind("agents ", 0) == 0;
}

std::vector<uint32_t> Layout::Names() const {
  std::vector<uint32_t> names;
  for (size_t g = 0; g < size(); ++g) names.push_back(Name(g));
  return names;
}

std::string Layout::Canonical() const {
  std::string s;
  for (const auto& g : groups_) s += (s.empty() ? "" : "/") + IdRanges(g);
  return s;
}

std::string Layout::Hash() const {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : Canonical()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace swarm::runtime
