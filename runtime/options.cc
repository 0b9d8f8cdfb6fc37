#include "runtime/options.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "engine/cmdline/command_line.h"
#include "engine/cmdline/run_options.h"
#include "runtime/layout.h"

namespace swarm::runtime {
namespace {

// f(), with its std::invalid_argument (engine/cmdline/run_options.h's checks) as BadUsage.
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

Options ParseOptions(int argc, char** argv, const std::string& name, const std::string& about, bool wants_id,
                     bool wants_out) {
  Options o;
  if (const char* d = std::getenv("SWARM_DDS_DOMAIN")) o.domain = ParseDomain("$SWARM_DDS_DOMAIN", d);
  if (const char* r = std::getenv("SWARM_RUN_ID")) o.run_id = CheckRunId("$SWARM_RUN_ID", r);
  if (const char* l = std::getenv("SWARM_LAYOUT")) o.layout = l;
  CLI::App app(about, name);
  app.footer(engine::ExitCodesHelp(true));
  app.add_option("SCENARIO,--scenario", o.scenario, "scenario file (the same for every process of the run)")
      ->required();
  app.add_option("--run-id", o.run_id,
                 "the run's identity, the same for all its processes (default $SWARM_RUN_ID;\n"
                 "required; `swarm run` makes one)")
      ->type_name("ID")
      ->check(engine::Checked("--run-id", engine::CheckRunId));
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { o.domain = ParseDomain("--domain", v); },
         "DDS domain id (default $SWARM_DDS_DOMAIN or 0)")
      ->type_name("N")
      ->check(engine::Checked("--domain", engine::ParseDomain));
  app.add_option("--profile", o.profile, "DDS participant profile (default swarm_loopback)")->type_name("NAME");
  app.add_option("--security", o.security,
                 "DDS-Security: the run's key folder (`swarm keys`, docs/security.md; default $SWARM_DDS_SECURITY,\n"
                 "else none)")
      ->type_name("DIR");
  app.add_option_function<std::string>(
         "--startup-timeout", [&](const std::string& v) { o.startup_timeout_s = ParseTimeout("--startup-timeout", v); },
         "wait at most S s for the other processes (default 60)")
      ->type_name("S")
      ->check(engine::Checked("--startup-timeout", engine::ParseTimeout));
  app.add_option_function<std::string>(
         "--step-timeout", [&](const std::string& v) { o.step_timeout_s = ParseTimeout("--step-timeout", v); },
         "fail if the run makes no progress for S s (default 10)")
      ->type_name("S")
      ->check(engine::Checked("--step-timeout", engine::ParseTimeout));
  std::string realtime;
  app.add_flag("--realtime{1}", realtime, "real-time mode: the plant paces at F x real time (0.001..10000; 1)")
      ->type_name("[=F]")
      ->check(engine::Checked("--realtime", engine::ParseRealtimeFactor));
  app.add_option("--follow", o.follow_topic, "plant, leader: a leader follows this vehicle state topic")
      ->type_name("TOPIC");
  app.add_flag("--without-monitor", [&](std::int64_t) { o.with_monitor = false; }, "do not wait for a monitor");
  app.add_option("--layout", o.layout,
                 "the agent processes' groups, the same for every process of a run: 1-50/51-100, chunks:50 "
                 "(default $SWARM_LAYOUT, else each vehicle alone and an agent's --id as one group)")
      ->type_name("SPEC");
  app.add_flag("--fatal-loss", o.fatal_loss,
               "real time: a lost agent ends the run (default: the plant holds its last command, the run goes on, degraded)");
  if (wants_id) {
    app.add_option_function<std::string>(
           "--id", [&](const std::string& v) { o.ids = ParseIdList("--id", v); },
           "the vehicles whose controllers this process runs: 3, 1-5 or 1,4,7-9")
        ->type_name("LIST")
        ->required()
        ->check(engine::Checked("--id", ParseIdList));
    app.add_option_function<std::string>(
           "--inject-nan-at",
           [&](const std::string& v) {
             // STEP (every agent of this process) or ID:STEP.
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
           },
           "test hook: send a NaN command at STEP (from vehicle ID only)")
        ->type_name("[ID:]STEP");
  }
  if (wants_out) {
    engine::AddOutOption(app, &o.out, "the run folder to write")->required();
    app.add_flag("--allow-degraded", o.allow_degraded, "a degraded run exits 0, not 3");
    engine::AddSummaryOptions(app, &o.summary);
  }
  std::vector<std::string> args(argv + 1, argv + argc);
  bool run = false;
  try {
    run = engine::ParseCommandLine(app, args);
  } catch (const BadUsage&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
  if (!run) std::exit(kExitOk);  // --help
  if (!realtime.empty()) o.realtime_factor = ParseRealtimeFactor("--realtime", realtime);
  if (o.run_id.empty()) {
    throw BadUsage("missing --run-id ID (or $SWARM_RUN_ID): every process of one run takes the same id "
                   "(`swarm run` makes one; `swarm run-id` prints a new one)");
  }
  return o;
}

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name,
                                             const std::string& identity) {
  dds::ParticipantConfig c;
  c.security_dir = o.security;  // empty: $SWARM_DDS_SECURITY (dds::Participant)
  c.security_identity = identity;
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
  const Layout layout = Layout::Parse("--layout", o.layout, static_cast<uint32_t>(s.scenario.vehicles.size()), o.ids);
  id.layout_hash = layout.Hash();
  id.layout = layout.Canonical();
  id.agent_status_ids = layout.Names();
  return id;
}

double LossSilenceS(const Options& o, double period_s) {
  return o.realtime_factor > 0.0 ? std::max(0.3, 5.0 * period_s / o.realtime_factor) : 0.0;
}

std::chrono::milliseconds WritePatience(const Options& o, double period_s) {
  if (o.realtime_factor <= 0.0) return std::chrono::seconds(5);
  return std::chrono::milliseconds(std::max<long>(2, static_cast<long>(1000.0 * period_s / o.realtime_factor)));
}

std::chrono::milliseconds WatchPeriod(const Options& o, size_t controllers) {
  if (o.realtime_factor > 0.0) return std::chrono::milliseconds(50);
  const auto spread = std::chrono::microseconds(2500) * static_cast<long>(controllers);
  const auto cap = std::chrono::milliseconds(static_cast<long>(100.0 * WaiterStepTimeout_s(o)));  // a tenth
  return std::chrono::duration_cast<std::chrono::milliseconds>(
      std::max<std::chrono::microseconds>(std::chrono::milliseconds(250), std::min<std::chrono::microseconds>(spread, cap)));
}

double PastTheEndS(const Options& o, double period_s, uint64_t first_step, uint64_t last_step, double since_first_s) {
  if (o.realtime_factor <= 0.0 || last_step < first_step) return -1.0;  // lockstep: the clock says nothing
  return since_first_s - static_cast<double>(last_step - first_step) * period_s / o.realtime_factor;
}

double NeighbourSilenceS(const Options& o, double period_s) {
  return o.realtime_factor > 0.0 ? std::max(0.05, 3.0 * period_s / o.realtime_factor) : 0.0;
}

}  // namespace swarm::runtime
