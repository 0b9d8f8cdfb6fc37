// swarm: the project's command line.
//   swarm validate SCENARIO          check a scenario file and describe it
//   swarm sim SCENARIO --out DIR     run it in one process (in-process engine)
// Exit codes: 0 success, 2 bad input, 1 runtime failure.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/generate.h"
#include "engine/mcap_export.h"
#include "engine/report.h"
#include "engine/runlog.h"
#include "engine/output.h"
#include "engine/run_options.h"
#include "engine/scenario_loader.h"
#include "engine/summary.h"
#include "cli/launcher.h"

namespace {

using namespace swarm;

constexpr int kOk = engine::kExitOk, kRuntime = engine::kExitRuntime, kBadInput = engine::kExitBadInput;

const char* kUsage =
    "usage: swarm <command> [options]\n"
    "commands:\n"
    "  validate SCENARIO                 check a scenario file and print what it describes\n"
    "  run SCENARIO [--out DIR] [--realtime[=F]]\n"
    "                                    run it as separate processes over DDS (leader, plant,\n"
    "                                    one agent per vehicle, monitor)\n"
    "  generate [--vehicles N] [--graph ring|random] [--seed S] [--horizon S] [--out FILE]\n"
    "                                    write a scenario with N vehicles (benchmarks, scaling)\n"
    "  sim SCENARIO --out DIR [--controller lpf_smc|smc|pd|sat_smc] [--report]\n"
    "                                    run the scenario in one process; writes DIR/timeseries.csv\n"
    "                                    and DIR/summary.json\n"
    "  report RUN_DIR [--scenario FILE]  (re)write RUN_DIR/report.md and its figures\n"
    "  compare --out DIR RUN_DIR...      overlay runs, side-by-side metrics and ratios\n"
    "  log RUN_LOG [--csv]               print a run log (run.swlog), or its timeseries as CSV\n"
    "  export RUN_DIR --mcap [--out FILE]\n"
    "                                    write the run as MCAP, with a 3-D scene (Foxglove)\n"
    "  run-id                            print a new run id (for processes started by hand)\n"
    "Run 'swarm <command> --help' for a command's options.\n"
    "Exit codes: 0 success, 1 runtime failure, 2 bad input, 3 (run) completed but degraded.\n";

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

bool HasHelp(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") return true;
  }
  return false;
}

int Validate(const std::vector<std::string>& args) {
  if (HasHelp(args)) {
    std::cout << "usage: swarm validate SCENARIO\n"
                 "Parses and checks SCENARIO (Protobuf text format, idl/scenario.proto) and prints\n"
                 "its vehicles, graph, controller and the Eq. (57) bound against the configured eta.\n";
    return kOk;
  }
  if (args.size() != 1) throw BadUsage("validate takes exactly one scenario file");
  const engine::LoadedScenario s = engine::LoadScenarioFile(args[0]);
  std::cout << engine::DescribeScenario(s);
  return kOk;
}

int Sim(const std::vector<std::string>& args) {
  if (HasHelp(args)) {
    std::cout << "usage: swarm sim SCENARIO --out DIR [--controller lpf_smc|smc|pd|sat_smc] [--report]\n"
                 "                 [--steady-from S] [--tail-from S] [--band M]\n"
                 "Runs SCENARIO in one process: RK4 at the physics step, controllers every control\n"
                 "period with zero-order hold. Writes DIR/timeseries.csv (docs/output-format.md)\n"
                 "and DIR/summary.json (--report: also report.md and figures). Summary windows:\n"
                 "steady state from S (default 0.6 x horizon), tail for max |e| from S (0.8 x horizon),\n"
                 "convergence band M metres (0.1).\n";
    return kOk;
  }
  std::string scenario, out, controller;
  bool report = false;
  engine::SummaryOptions summary_options;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) {
      out = args[++i];
    } else if (args[i].rfind("--out=", 0) == 0) {
      out = args[i].substr(6);
    } else if (args[i] == "--controller" && i + 1 < args.size()) {
      controller = args[++i];
    } else if (args[i] == "--report") {
      report = true;
    } else if (engine::ParseSummaryOption(args, &i, &summary_options)) {
    } else if (args[i].rfind("--", 0) == 0) {
      throw BadUsage("unknown or incomplete option " + args[i]);
    } else if (scenario.empty()) {
      scenario = args[i];
    } else {
      throw BadUsage("unexpected argument " + args[i]);
    }
  }
  if (scenario.empty() || out.empty()) throw BadUsage("sim needs SCENARIO and --out DIR");
  engine::LoadedScenario s = engine::LoadScenarioFile(scenario);
  engine::CheckOutDir("--out", out);
  if (!controller.empty()) {
    core::ControllerType type;
    if (!core::ParseControllerName(controller, &type)) {
      throw BadUsage("--controller: expected lpf_smc, smc, pd or sat_smc, got " + controller);
    }
    engine::OverrideController(&s, type);
  }
  for (const std::string& w : core::BoundWarnings(s.scenario)) std::cerr << "warning: " << w << "\n";

  engine::Engine eng(s.scenario);
  std::vector<engine::StepRecord> records;
  records.reserve(s.scenario.timing.control_steps() + 1);
  eng.Run([&](const engine::StepRecord& r) { records.push_back(r); });
  const engine::Summary sum =
      engine::WriteRunResults(out, s, records, summary_options, engine::SummaryHeader(s, "in-process"));
  if (report) {
    engine::WriteReport(out, "Run " + s.scenario.name + " (" + core::ControllerName(s.scenario.controller.type) + ")",
                        "In-process engine, scenario `" + s.path + "`.", sum, records);
  }
  std::cout << "sim " << s.scenario.name << " (" << core::ControllerName(s.scenario.controller.type)
            << "): max |e| over the last 20% = " << sum.max_abs_e_tail_m
            << " m, RMS e over the last 40% = " << sum.rms_e_steady_m
            << " m, mean TV(tau) = " << sum.mean_tv_tau_per_s << " m/s^2/s -> " << out << "\n";
  return kOk;
}

int Generate(const std::vector<std::string>& args) {
  if (HasHelp(args)) {
    std::cout << "usage: swarm generate [--vehicles N] [--graph ring|random] [--seed S] [--horizon S] [--out FILE]\n"
                 "Writes a scenario (Protobuf text format) with N vehicles (default 20) in a V behind the\n"
                 "paper's leader, with the paper's disturbance, bounds, gains and timing, on a ring or a\n"
                 "random connected graph (seeded), horizon S seconds (default 20). Default output: stdout.\n";
    return kOk;
  }
  engine::GenerateOptions g;
  std::string out;
  auto number = [](const std::string& opt, const std::string& v) {
    try {
      return engine::ParseNumberOption(opt, v);
    } catch (const std::invalid_argument& e) {
      throw BadUsage(e.what());
    }
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 >= args.size()) throw BadUsage("unknown or incomplete option " + a);
    const std::string v = args[++i];
    if (a == "--vehicles") {
      g.vehicles = static_cast<int>(number(a, v));
    } else if (a == "--graph") {
      g.graph = v;
    } else if (a == "--seed") {
      g.seed = static_cast<uint64_t>(number(a, v));
    } else if (a == "--horizon") {
      g.horizon_s = number(a, v);
    } else if (a == "--out") {
      out = v;
    } else {
      throw BadUsage("unknown option " + a);
    }
  }
  const std::string text = engine::GenerateScenario(g);
  engine::LoadScenarioText(text, "generated");  // what we write must load
  if (out.empty()) {
    std::cout << text;
  } else {
    engine::WriteFileAtomically(out, text);
  }
  return kOk;
}

// What `report` and `compare` know of a run folder: its timeseries, the
// controller and scenario named in its summary.json (for the graph's edges).
engine::ComparedRun LoadRun(const std::string& dir, const std::string& scenario_override) {
  engine::ComparedRun run;
  run.dir = dir;
  const std::vector<engine::StepRecord> records = engine::ReadTimeseriesCsv(dir + "/timeseries.csv");
  if (records.size() < 2) throw std::runtime_error(dir + "/timeseries.csv: fewer than two rows");
  run.vehicles = static_cast<int>(records.front().vehicles.size());
  // The controller and the scenario file, if summary.json is there (a run
  // folder may hold only timeseries.csv); a summary.json that is not JSON is
  // an error naming the file.
  std::string controller, scenario_file;
  if (std::ifstream in{dir + "/summary.json"}) {
    engine::Json summary;
    try {
      summary = engine::Json::parse(in);
    } catch (const engine::Json::exception& e) {
      throw std::invalid_argument(dir + "/summary.json: not valid JSON: " + e.what());
    }
    const auto text = [&](const char* object, const char* key) -> std::string {
      const auto o = summary.find(object);
      if (o == summary.end() || !o->is_object()) return "";
      const auto v = o->find(key);
      return v != o->end() && v->is_string() ? v->get<std::string>() : "";
    };
    controller = text("controller", "type");
    scenario_file = text("scenario", "file");
  }
  std::string scenario = scenario_override.empty() ? scenario_file : scenario_override;
  std::vector<std::pair<int, int>> edges;
  if (!scenario.empty() && std::ifstream(scenario)) {
    edges = engine::GraphEdges(engine::LoadScenarioFile(scenario).scenario);
  }
  run.summary = engine::Summarize(records, records[1].t_s - records[0].t_s, edges);
  run.label = (controller.empty() ? std::string("run") : controller) + " (" +
              std::filesystem::path(dir).filename().string() + ")";
  return run;
}

int Report(const std::vector<std::string>& args) {
  if (HasHelp(args) || args.empty()) {
    std::cout << "usage: swarm report RUN_DIR [--scenario FILE]\n"
                 "Writes RUN_DIR/report.md with PNG figures like the paper's (Figs. 4-7, sliding variable)\n"
                 "and the metrics table, from RUN_DIR/timeseries.csv. The scenario (for the formation\n"
                 "error over the graph's edges) defaults to the one named in RUN_DIR/summary.json.\n";
    return args.empty() ? kBadInput : kOk;
  }
  std::string dir, scenario;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--scenario" && i + 1 < args.size()) {
      scenario = args[++i];
    } else if (dir.empty() && args[i].rfind("--", 0) != 0) {
      dir = args[i];
    } else {
      throw BadUsage("unexpected argument " + args[i]);
    }
  }
  const engine::ComparedRun run = LoadRun(dir, scenario);
  engine::WriteReport(dir, "Run " + run.label, "Report of `" + dir + "`.", run.summary,
                      engine::ReadTimeseriesCsv(dir + "/timeseries.csv"));
  std::cout << "wrote " << dir << "/report.md\n";
  return kOk;
}

int Compare(const std::vector<std::string>& args) {
  if (HasHelp(args)) {
    std::cout << "usage: swarm compare --out DIR RUN_DIR [RUN_DIR...]\n"
                 "Writes DIR/compare.md: the runs' metrics side by side with ratios to the first run,\n"
                 "and figures overlaying their errors and control outputs (UAV 1).\n";
    return kOk;
  }
  std::string out;
  std::vector<engine::ComparedRun> runs;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) {
      out = args[++i];
    } else if (args[i].rfind("--", 0) == 0) {
      throw BadUsage("unknown option " + args[i]);
    } else {
      runs.push_back(LoadRun(args[i], ""));
    }
  }
  if (out.empty() || runs.empty()) throw BadUsage("compare needs --out DIR and at least one RUN_DIR");
  engine::WriteComparison(out, runs);
  std::cout << "wrote " << out << "/compare.md\n";
  return kOk;
}

int Log(const std::vector<std::string>& args) {
  if (HasHelp(args) || args.empty()) {
    std::cout << "usage: swarm log RUN_LOG [--csv]\n"
                 "Prints a run log written by the monitor (run.swlog): its header, then one line per\n"
                 "record in Protobuf text format. With --csv, prints the timeseries rebuilt from its\n"
                 "telemetry records instead, in the format of timeseries.csv.\n";
    return args.empty() ? kBadInput : kOk;
  }
  const bool csv = args.size() == 2 && args[1] == "--csv";
  if (args.size() > 2 || (args.size() == 2 && !csv)) throw BadUsage("log takes RUN_LOG [--csv]");
  runlog::Header header;
  if (csv) {
    const std::vector<engine::StepRecord> rec = engine::StepRecordsFromLog(args[0], &header);
    engine::WriteCsvHeader(std::cout, static_cast<int>(header.vehicles()));
    for (const engine::StepRecord& r : rec) engine::WriteCsvRow(std::cout, r);
    return kOk;
  }
  bool first = true;
  engine::ReadRunLog(args[0], &header, [&](const runlog::Record& r) {
    if (first) {
      runlog::Header h = header;
      h.clear_schema();
      h.clear_scenario_text();
      std::cout << "header { " << h.ShortDebugString() << " }\n";
      first = false;
    }
    std::cout << r.ShortDebugString() << "\n";
  });
  return kOk;
}

int Export(const std::vector<std::string>& args) {
  if (HasHelp(args) || args.empty()) {
    std::cout << "usage: swarm export RUN_DIR --mcap [--out FILE] [--scene-rate HZ] [--trail S]\n"
                 "Writes the run as MCAP (default RUN_DIR/run.mcap) with Protobuf schemas, for Foxglove:\n"
                 "per-vehicle telemetry, states, statuses and rejected samples (from RUN_DIR/run.swlog,\n"
                 "or the telemetry of RUN_DIR/timeseries.csv), a 3-D scene /scene at HZ per simulated\n"
                 "second (default 10) with trails of S seconds (default 10), and /tf.\n";
    return args.empty() ? kBadInput : kOk;
  }
  std::string dir, out;
  bool mcap = false;
  engine::McapExportOptions o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw BadUsage(a + " needs a value");
      return args[++i];
    };
    if (a == "--mcap") {
      mcap = true;
    } else if (a == "--out") {
      out = value();
    } else if (a == "--scene-rate") {
      o.scene_rate_hz = engine::ParseNumberOption(a, value());
    } else if (a == "--trail") {
      o.trail_s = engine::ParseNumberOption(a, value());
    } else if (a.rfind("--", 0) == 0 || !dir.empty()) {
      throw BadUsage("unexpected argument " + a);
    } else {
      dir = a;
    }
  }
  if (dir.empty() || !mcap) throw BadUsage("export needs RUN_DIR and --mcap (the one format so far)");
  if (out.empty()) out = dir + "/run.mcap";
  const engine::McapExportResult r = engine::ExportMcap(dir, out, o);
  std::cout << "wrote " << out << ": " << r.messages << " messages on " << r.channels << " channels ("
            << r.scene_messages << " scene updates) from " << r.source << "\n";
  return kOk;
}

std::string SelfExe(const char* argv0) {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return argv0;
  buf[n] = 0;
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? kBadInput : kOk;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "validate") return Validate(args);
    if (cmd == "sim") return Sim(args);
    if (cmd == "generate") return Generate(args);
    if (cmd == "report") return Report(args);
    if (cmd == "compare") return Compare(args);
    if (cmd == "log") return Log(args);
    if (cmd == "export") return Export(args);
    if (cmd == "run") return cli::RunCommand(args, SelfExe(argv[0]));
    if (cmd == "run-id") {
      if (!args.empty() && !HasHelp(args)) throw BadUsage("run-id takes no arguments");
      if (HasHelp(args)) {
        std::cout << "usage: swarm run-id\nPrints a new run id (for processes started by hand, compose or\n"
                     "across hosts: give every process of one run the same --run-id or $SWARM_RUN_ID).\n";
        return kOk;
      }
      std::cout << engine::NewRunId() << "\n";
      return kOk;
    }
    throw BadUsage("unknown command '" + cmd + "'");
  } catch (const BadUsage& e) {
    std::cerr << "swarm: " << e.what() << "\n" << kUsage;
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return kRuntime;
  }
}
