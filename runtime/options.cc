#include "runtime/options.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "engine/run_options.h"

namespace swarm::runtime {
namespace {

// f(), with its std::invalid_argument (engine/run_options.h's checks) as BadUsage.
template <class F>
auto AsUsage(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const BadUsage&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

}  // namespace

std::string CheckRunId(const std::string& opt, const std::string& id) {
  return AsUsage([&] { return engine::CheckRunId(opt, id); });
}

std::string RunPartition(const std::string& run_id) { return "swarm.run." + run_id; }

double ParseRealtimeFactor(const std::string& opt, const std::string& v) {
  return AsUsage([&] { return engine::ParseRealtimeFactor(opt, v); });
}

double ParseTimeout(const std::string& opt, const std::string& v) {
  return AsUsage([&] { return engine::ParseTimeout(opt, v); });
}

uint32_t ParseDomain(const std::string& opt, const std::string& v) {
  return AsUsage([&] { return engine::ParseDomain(opt, v); });
}

std::vector<uint32_t> ParseIdList(const std::string& opt, const std::string& v) {
  const auto number = [&](const std::string& t) -> uint32_t {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 9 || std::stoul(t) < 1) {
      throw BadUsage(opt + ": expected vehicle ids >= 1 such as 3, 1-5 or 1,4,7-9, got '" + v + "'");
    }
    return static_cast<uint32_t>(std::stoul(t));
  };
  std::vector<uint32_t> ids;
  size_t start = 0;
  for (;;) {
    const size_t comma = v.find(',', start);
    const std::string item = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t dash = item.find('-');
    const uint32_t from = number(item.substr(0, dash));
    const uint32_t to = dash == std::string::npos ? from : number(item.substr(dash + 1));
    if (to < from || (!ids.empty() && from <= ids.back())) {
      throw BadUsage(opt + ": ids must ascend without repeats, got '" + v + "'");
    }
    for (uint32_t i = from; i <= to; ++i) ids.push_back(i);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ids;
}

Options ParseOptions(int argc, char** argv, const std::string& usage, bool wants_id, bool wants_out) {
  Options o;
  if (const char* d = std::getenv("SWARM_DDS_DOMAIN")) o.domain = ParseDomain("$SWARM_DDS_DOMAIN", d);
  if (const char* r = std::getenv("SWARM_RUN_ID")) o.run_id = CheckRunId("$SWARM_RUN_ID", r);
  bool has_id = false;
  const std::vector<std::string> all(argv, argv + argc);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (wants_out) {
      size_t k = static_cast<size_t>(i);
      if (AsUsage([&] { return engine::ParseSummaryOption(all, &k, &o.summary); })) {
        i = static_cast<int>(k);
        continue;
      }
    }
    auto value = [&](const std::string& name) -> std::string {
      if (a.size() > name.size() && a.compare(0, name.size() + 1, name + "=") == 0) return a.substr(name.size() + 1);
      if (i + 1 >= argc) throw BadUsage(name + " needs a value");
      return argv[++i];
    };
    auto is = [&](const std::string& name) { return a == name || a.rfind(name + "=", 0) == 0; };
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      std::exit(kExitOk);
    } else if (is("--scenario")) {
      o.scenario = value("--scenario");
    } else if (is("--domain")) {
      o.domain = ParseDomain("--domain", value("--domain"));
    } else if (is("--run-id")) {
      o.run_id = CheckRunId("--run-id", value("--run-id"));
    } else if (is("--profile")) {
      o.profile = value("--profile");
    } else if (is("--startup-timeout")) {
      o.startup_timeout_s = ParseTimeout("--startup-timeout", value("--startup-timeout"));
    } else if (is("--step-timeout")) {
      o.step_timeout_s = ParseTimeout("--step-timeout", value("--step-timeout"));
    } else if (a == "--realtime") {
      o.realtime_factor = 1.0;
    } else if (is("--realtime")) {
      o.realtime_factor = ParseRealtimeFactor("--realtime", value("--realtime"));
    } else if (wants_out && a == "--allow-degraded") {
      o.allow_degraded = true;
    } else if (wants_id && is("--id")) {
      o.ids = ParseIdList("--id", value("--id"));
      has_id = true;
    } else if (wants_out && is("--out")) {
      o.out = value("--out");
      AsUsage([&] { engine::CheckOutDir("--out", o.out); });
    } else if (wants_id && is("--inject-nan-at")) {
      // STEP (every agent of this process) or ID:STEP.
      const std::string v = value("--inject-nan-at");
      const size_t colon = v.find(':');
      if (colon != std::string::npos) {
        const std::vector<uint32_t> one = ParseIdList("--inject-nan-at", v.substr(0, colon));
        if (one.size() != 1) throw BadUsage("--inject-nan-at: expected [ID:]STEP, got " + v);
        o.inject_nan_id = one.front();
      }
      const std::string step = v.substr(colon == std::string::npos ? 0 : colon + 1);
      const double k = AsUsage([&] { return engine::ParseNumberOption("--inject-nan-at", step); });
      if (k < 0 || k != static_cast<long>(k)) throw BadUsage("--inject-nan-at: expected a step >= 0, got " + v);
      o.inject_nan_step = static_cast<long>(k);
    } else if (is("--follow")) {
      o.follow_topic = value("--follow");
    } else if (a == "--without-monitor") {
      o.with_monitor = false;
    } else if (a.rfind("--", 0) == 0) {
      throw BadUsage("unknown option " + a);
    } else if (o.scenario.empty()) {
      o.scenario = a;
    } else {
      throw BadUsage("unexpected argument " + a);
    }
  }
  if (o.scenario.empty()) throw BadUsage("missing the scenario file");
  if (o.run_id.empty()) {
    throw BadUsage("missing --run-id ID (or $SWARM_RUN_ID): every process of one run takes the same id "
                   "(`swarm run` makes one; `swarm run-id` prints a new one)");
  }
  if (wants_id && !has_id) throw BadUsage("missing --id");
  if (wants_out && o.out.empty()) throw BadUsage("missing --out DIR");
  return o;
}

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name) {
  dds::ParticipantConfig c;
  c.domain_id = o.domain;
  c.profile = o.profile;
  c.name = name;
  c.partition = RunPartition(o.run_id);
  return c;
}

Identity MakeIdentity(const engine::LoadedScenario& s, const Options& o) {
  Identity id;
  id.run_id = o.run_id;
  id.scenario_hash = s.hash;
  id.scenario_file = std::filesystem::path(s.path).filename().string().substr(0, 127);
  id.version = SWARM_VERSION;
  return id;
}

std::string CommonOptionsHelp() {
  return "  --run-id ID           the run's identity, the same for all its processes (default\n"
         "                        $SWARM_RUN_ID; required; `swarm run` makes one)\n"
         "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
         "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
         "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
         "  --step-timeout S      fail if the run makes no progress for S s (default 10)\n"
         "  --realtime[=F]        real-time mode: the plant paces at F x real time (0.001..10000)\n";
}

}  // namespace swarm::runtime
