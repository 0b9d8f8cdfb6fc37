// swarm: the project's command line.
//   swarm validate SCENARIO          check a scenario file and describe it
//   swarm sim SCENARIO --out DIR     run it in one process (in-process engine)
// Exit codes: 0 success, 2 bad input, 1 runtime failure.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <fstream>
#include <sstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "cli/launcher.h"
#include "engine/cmdline/command_line.h"
#include "engine/cmdline/run_options.h"
#include "engine/loop/engine.h"
#include "engine/outputs/mcap_export.h"
#include "engine/outputs/output.h"
#include "engine/outputs/runlog.h"
#include "engine/outputs/summary.h"
#include "engine/report/report.h"
#include "engine/scenario/generate.h"
#include "engine/scenario/scenario_loader.h"
#include "engine/sweep/sweep.h"
#include "runtime/layout.h"
#include "runtime/security_grants.h"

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
    "  generate [--vehicles N] [--formation v|line|circle|grid] [--graph ring|grid|knn|geometric|random]\n"
    "           [--k K] [--radius R] [--seed S] [--horizon S] [--out FILE]\n"
    "                                    write a scenario with N vehicles (benchmarks, scaling)\n"
    "  sim SCENARIO --out DIR [--controller lpf_smc|smc|pd|sat_smc|super_twisting|\n"
    "                   implicit_super_twisting] [--report]\n"
    "                                    run the scenario in one process; writes DIR/timeseries.csv\n"
    "                                    and DIR/summary.json\n"
    "  report RUN_DIR [--scenario FILE]  (re)write RUN_DIR/report.md and its figures\n"
    "  compare --out DIR RUN_DIR...      overlay runs, side-by-side metrics and ratios\n"
    "  log RUN_LOG [--csv]               print a run log (run.swlog), or its timeseries as CSV\n"
    "  export RUN_DIR --mcap [--out FILE]\n"
    "                                    write the run as MCAP, with a 3-D scene (Foxglove)\n"
    "  sweep CAMPAIGN --out DIR [--jobs N] [--shard I/N] [--report]\n"
    "                                    run a Monte Carlo campaign in-process, one row per run\n"
    "  sweep CAMPAIGN --print-run R      print run R's scenario (swarm sim repeats the run)\n"
    "  sweep merge --out DIR SHARD_DIR...  join the shards of a campaign\n"
    "  run-id                            print a new run id (for processes started by hand)\n"
    "  keys SCENARIO --out DIR [--layout SPEC] [--domain N] [--run-id ID] [--protection encrypt|sign]\n"
    "       [--ca-cert FILE --ca-key FILE] [--valid-days D] [--follow TOPIC]\n"
    "                                    make a run's DDS-Security key folder (docs/security.md)\n"
    "Run 'swarm <command> --help' for a command's options.\n"
    "Exit codes: 0 success, 1 runtime failure, 2 bad input, 3 (run) completed but degraded.\n";

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A command's CLI11 app: its name in `swarm <name>` and its description.
std::unique_ptr<CLI::App> Command(const std::string& name, const std::string& about) {
  auto app = std::make_unique<CLI::App>(about, "swarm " + name);
  app->footer(engine::ExitCodesHelp(false));
  return app;
}

// A number option checked by ParseNumberOption's rules plus pred.
CLI::Validator Number(const std::string& opt, const std::string& expected, std::function<bool(double)> pred) {
  return engine::Checked(opt, [=](const std::string& o, const std::string& v) {
    const double d = engine::ParseNumberOption(o, v);
    if (!pred(d)) throw std::invalid_argument(o + ": expected " + expected + ", got '" + v + "'");
  });
}

int Validate(const std::vector<std::string>& args) {
  const auto owner = Command("validate",
                         "Parses and checks SCENARIO (Protobuf text format, idl/scenario.proto) and prints\n"
                         "its vehicles, graph, controller and the Eq. (57) bound against the configured eta.");
  CLI::App& app = *owner;
  std::string scenario;
  app.add_option("SCENARIO", scenario, "scenario file")->required();
  if (!engine::ParseCommandLine(app, args)) return kOk;
  const engine::LoadedScenario s = engine::LoadScenarioFile(scenario);
  std::cout << engine::DescribeScenario(s);
  return kOk;
}

int Sim(const std::vector<std::string>& args) {
  const auto owner = Command("sim",
                         "Runs SCENARIO in one process: RK4 at the physics step, controllers every control\n"
                         "period with zero-order hold. Writes DIR/timeseries.csv (docs/output-format.md)\n"
                         "and DIR/summary.json (--report: also report.md and figures).");
  CLI::App& app = *owner;
  std::string scenario, out, controller;
  bool report = false;
  engine::SummaryOptions summary_options;
  app.add_option("SCENARIO", scenario, "scenario file")->required();
  engine::AddOutOption(app, &out, "the run folder to write")->required();
  app.add_option("--controller", controller, "override the scenario's controller")
      ->check(CLI::IsMember({"lpf_smc", "smc", "pd", "sat_smc", "super_twisting", "implicit_super_twisting"}));
  app.add_flag("--report", report, "also write report.md and its figures (gnuplot)");
  engine::AddSummaryOptions(app, &summary_options);
  if (!engine::ParseCommandLine(app, args)) return kOk;
  engine::LoadedScenario s = engine::LoadScenarioFile(scenario);
  if (!controller.empty()) {
    core::ControllerType type;
    if (!core::ParseControllerName(controller, &type)) throw BadUsage("--controller: unknown " + controller);
    engine::OverrideController(&s, type);
  }
  for (const std::string& w : core::BoundWarnings(s.scenario)) std::cerr << "warning: " << w << "\n";

  engine::Engine eng(s.scenario);
  // As the DDS monitor logs them: the first violation of each assumption of Eq. 57, per vehicle.
  eng.set_warn([](const std::string& w) { std::cerr << "warning: " << w << "\n"; });
  // The records go to the result files and the report's trace as they
  // come; none is kept (1000 vehicles would take gigabytes).
  engine::RunResults results(out, s, summary_options);
  engine::ReportTrace trace(static_cast<int>(s.scenario.vehicles.size()));
  eng.Run([&](const engine::StepRecord& r) {
    results.Add(r);
    if (report) trace.Add(r);
  });
  const core::AssumptionFigures assumptions = eng.assumptions();
  engine::Json header = engine::SummaryHeader(s, "in-process");
  header["assumptions"] = engine::AssumptionsToJson(assumptions);
  const engine::Summary sum = results.Finish(header);
  if (!assumptions.held() && assumptions.checked) std::cerr << "warning: " << engine::AssumptionsSentence(assumptions) << "\n";
  if (report) {
    engine::WriteReport(out, "Run " + s.scenario.name + " (" + core::ControllerName(s.scenario.controller.type) + ")",
                        "In-process engine, scenario `" + s.path + "`.\n\n" + engine::AssumptionsSentence(assumptions),
                        sum, trace, results.csv_index());
  }
  std::cout << "sim " << s.scenario.name << " (" << core::ControllerName(s.scenario.controller.type)
            << "): max |e| over the last 20% = " << sum.max_abs_e_tail_m
            << " m, RMS e over the last 40% = " << sum.rms_e_steady_m
            << " m, mean TV(tau) = " << sum.mean_tv_tau_per_s << " m/s^2/s -> " << out << "\n";
  if (sum.network.impaired) {
    std::cout << "network: messages delivered " << sum.network.delivered << ", lost " << sum.network.lost << ", late "
              << sum.network.late << "; edge drops " << sum.network.edge_drops << "; survivors " << sum.network.survivors.size()
              << " of " << sum.vehicles.size() << " (summary.json, network.csv)\n";
    for (const std::string& w : sum.network.warnings) std::cerr << "warning: " << w << "\n";
  }
  return kOk;
}

int Generate(const std::vector<std::string>& args) {
  const auto owner = Command("generate",
                         "Writes a scenario (Protobuf text format) with N vehicles in a formation (V, line\n"
                         "abreast, circle, grid) behind the paper's leader, with the paper's disturbance, bounds,\n"
                         "gains and timing, on a graph: ring, grid, k nearest slots, random geometric (slots\n"
                         "within a radius) or random connected (seeded). Prints the graph's edges, degrees and\n"
                         "algebraic connectivity (standard error); refuses a graph that is not connected.\n"
                         "Default output: stdout.");
  CLI::App& app = *owner;
  engine::GenerateOptions g;
  std::string out;
  app.add_option("--vehicles", g.vehicles, "number of vehicles (default 20)")
      ->check(Number("--vehicles", "a whole number of vehicles >= 2", [](double d) { return d >= 2 && d <= 1e6; }));
  app.add_option("--formation", g.formation, "v, line, circle or grid (default v)")
      ->check(CLI::IsMember({"v", "line", "circle", "grid"}));
  app.add_option("--graph", g.graph, "ring, grid, knn, geometric or random (default ring)")
      ->check(CLI::IsMember({"ring", "grid", "knn", "geometric", "random"}));
  app.add_option("--seed", g.seed, "seed of the random graph (default 1)");
  app.add_option("--k", g.k, "knn: neighbours per vehicle, its nearest slots (default 4)")
      ->check(Number("--k", "a whole k >= 1", [](double d) { return d >= 1 && d <= 1e6 && d == std::floor(d); }));
  app.add_option("--radius", g.radius_m, "geometric: slots within R m are neighbours (default 1.5 x spacing)")
      ->type_name("R")
      ->check(Number("--radius", "metres > 0", [](double d) { return d > 0; }));
  app.add_option("--spacing", g.spacing_m, "between neighbouring slots [m] (default 40)")
      ->check(Number("--spacing", "metres > 0", [](double d) { return d > 0 && d <= 1e5; }));
  app.add_option("--horizon", g.horizon_s, "simulated seconds (default 20)")
      ->check(Number("--horizon", "seconds > 0", [](double d) { return d > 0; }));
  app.add_option("--out", out, "file to write (default stdout)")->type_name("FILE");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  engine::GraphFigures f;
  const std::string text = engine::GenerateScenario(g, &f);
  std::cerr << "generate: " << g.vehicles << " vehicles, " << g.formation << " formation, " << g.graph << " graph: "
            << f.edges << " edges, degree " << f.min_degree << "-" << f.max_degree << " (mean " << f.mean_degree
            << "), algebraic connectivity ";
  if (f.algebraic_connectivity >= 0) {
    std::cerr << f.algebraic_connectivity << "\n";
  } else {
    std::cerr << "not computed (over " << engine::kSpectrumMaxVehicles << " vehicles), connected\n";
  }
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
    const auto every = summary.find("timeseries_every");
    if (every != summary.end() && every->is_number_integer() && every->get<long>() > 1) {
      // Rates and totals (TV per second, ripple) then come from the thinned series.
      std::cerr << "warning: " << dir << "/timeseries.csv keeps every " << every->get<long>()
                << "-th step (--csv-every): its figures are of those rows only; summary.json has the exact ones\n";
    }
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
  const auto owner = Command("report",
                         "Writes RUN_DIR/report.md with PNG figures like the paper's (Figs. 4-7, sliding\n"
                         "variable) and the metrics table, from RUN_DIR/timeseries.csv. The scenario (for the\n"
                         "formation error over the graph's edges) defaults to the one named in summary.json.");
  CLI::App& app = *owner;
  std::string dir, scenario;
  app.add_option("RUN_DIR", dir, "a run folder")->required();
  app.add_option("--scenario", scenario, "the run's scenario file")->type_name("FILE");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  const engine::ComparedRun run = LoadRun(dir, scenario);
  engine::WriteReport(dir, "Run " + run.label, "Report of `" + dir + "`.", run.summary,
                      engine::ReadTimeseriesCsv(dir + "/timeseries.csv"));
  std::cout << "wrote " << dir << "/report.md\n";
  return kOk;
}

int Compare(const std::vector<std::string>& args) {
  const auto owner = Command("compare",
                         "Writes DIR/compare.md: the runs' metrics side by side with ratios to the first run,\n"
                         "and figures overlaying their errors and control outputs (UAV 1).");
  CLI::App& app = *owner;
  std::string out;
  std::vector<std::string> dirs;
  engine::AddOutOption(app, &out, "the folder to write")->required();
  app.add_option("RUN_DIR", dirs, "run folders, the first is the reference")->required();
  if (!engine::ParseCommandLine(app, args)) return kOk;
  std::vector<engine::ComparedRun> runs;
  for (const std::string& d : dirs) runs.push_back(LoadRun(d, ""));
  engine::WriteComparison(out, runs);
  std::cout << "wrote " << out << "/compare.md\n";
  return kOk;
}

int Log(const std::vector<std::string>& args) {
  const auto owner = Command("log",
                         "Prints a run log written by the monitor (run.swlog): its header, then one line per\n"
                         "record in Protobuf text format. With --csv, prints the timeseries rebuilt from its\n"
                         "telemetry records instead, in the format of timeseries.csv.");
  CLI::App& app = *owner;
  std::string path;
  bool csv = false;
  app.add_option("RUN_LOG", path, "a run log")->required();
  app.add_flag("--csv", csv, "print the timeseries as CSV");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  runlog::Header header;
  if (csv) {
    const std::vector<engine::StepRecord> rec = engine::StepRecordsFromLog(path, &header);
    engine::WriteCsvHeader(std::cout, static_cast<int>(header.vehicles()));
    for (const engine::StepRecord& r : rec) engine::WriteCsvRow(std::cout, r);
    return kOk;
  }
  bool first = true;
  engine::ReadRunLog(path, &header, [&](const runlog::Record& r) {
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
  const auto owner = Command("export",
                         "Writes the run as MCAP (default RUN_DIR/run.mcap) with Protobuf schemas, for\n"
                         "Foxglove: per-vehicle telemetry, states, statuses and rejected samples (from\n"
                         "RUN_DIR/run.swlog, or the telemetry of RUN_DIR/timeseries.csv), a 3-D scene\n"
                         "/scene and /tf (docs/output-format.md).");
  CLI::App& app = *owner;
  std::string dir, out;
  bool mcap = false;
  engine::McapExportOptions o;
  app.add_option("RUN_DIR", dir, "a run folder")->required();
  app.add_flag("--mcap", mcap, "MCAP (the one format so far)")->required();
  app.add_option("--out", out, "file to write (default RUN_DIR/run.mcap)")->type_name("FILE");
  app.add_option("--scene-rate", o.scene_rate_hz, "scene updates per simulated second (default 10)")
      ->type_name("HZ")
      ->check(Number("--scene-rate", "a rate > 0 [Hz]", [](double d) { return d > 0 && d <= 1e6; }));
  app.add_option("--trail", o.trail_s, "length of each UAV's trail (default 10)")
      ->type_name("S")
      ->check(Number("--trail", "seconds >= 0", [](double d) { return d >= 0 && d <= 1e6; }));
  if (!engine::ParseCommandLine(app, args)) return kOk;
  if (out.empty()) out = dir + "/run.mcap";
  const engine::McapExportResult r = engine::ExportMcap(dir, out, o);
  std::cout << "wrote " << out << ": " << r.messages << " messages on " << r.channels << " channels ("
            << r.scene_messages << " scene updates) from " << r.source << "\n";
  return kOk;
}

int SweepMerge(const std::vector<std::string>& args) {
  const auto owner = Command("sweep merge",
                             "Joins the folders of the N shards of one campaign (swarm sweep --shard I/N) into\n"
                             "DIR: runs.csv, cases.csv and campaign.json as one unsharded run writes them.");
  CLI::App& app = *owner;
  std::string out, campaign;
  std::vector<std::string> dirs;
  engine::AddOutOption(app, &out, "the merged folder to write")->required();
  app.add_option("--campaign", campaign, "the campaign file (default: the path the shards recorded)");
  bool report = false;
  app.add_option("SHARD_DIR", dirs, "the shards' folders")->required();
  app.add_flag("--report", report, "also write report.md and its box plots (gnuplot)");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  engine::MergeCampaignResults(out, dirs, campaign, report);
  std::cout << "sweep merge: " << dirs.size() << " shards -> " << out << "/runs.csv, " << out << "/cases.csv\n";
  return kOk;
}

int Sweep(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "merge") return SweepMerge({args.begin() + 1, args.end()});
  const auto owner = Command("sweep",
                             "Runs every case of CAMPAIGN (idl/campaign.proto, docs/campaigns.md) times its\n"
                             "seeds in-process on --jobs threads. Writes DIR/runs.csv (one row per run: its\n"
                             "varied values and figures), DIR/cases.csv (per case: converged fraction and\n"
                             "quantiles) and DIR/campaign.json. The same run index always gives the same row.\n"
                             "Exit 0 when every run completed (converged, not or diverged); 2 for a bad\n"
                             "campaign or a run whose scenario is invalid (its row says why); 1 if a run failed.");
  CLI::App& app = *owner;
  std::string campaign, out, shard_text = "1/1";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("CAMPAIGN", campaign, "campaign file")->required();
  engine::AddOutOption(app, &out, "the campaign's result folder (required unless --print-run)");
  long print_run = -1;
  app.add_option("--print-run", print_run,
                 "print run R's scenario (its case's grid values and its seed index's draws applied) on\n"
                 "standard output and exit, running nothing: `swarm sim` of that text repeats the run")
      ->type_name("R")
      ->check(Number("--print-run", "an integer >= 0", [](double v) { return v >= 0 && v == std::floor(v); }));
  app.add_option("--jobs", jobs, "worker threads (default: the machine's cores)")
      ->check(Number("--jobs", "an integer in [1, 256]", [](double v) { return v >= 1 && v <= 256 && v == std::floor(v); }));
  app.add_option("--shard", shard_text, "run only slice I of N (runs r with r % N == I - 1); join with sweep merge");
  bool report = false;
  app.add_flag("--report", report, "also write report.md and its box plots (gnuplot)");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  const engine::Shard shard = engine::ParseShard(shard_text);
  if (print_run < 0 && out.empty()) throw BadUsage("sweep: --out DIR is required (or --print-run R)");
  if (print_run >= 0 && !out.empty()) throw BadUsage("sweep: --print-run runs nothing and writes no folder: drop --out");
  const engine::LoadedCampaign c = engine::LoadCampaignFile(campaign);
  if (print_run >= 0) {
    if (print_run >= c.runs()) {
      throw BadUsage("--print-run: " + std::to_string(print_run) + " is not a run of " + campaign + " (runs 0.." +
                     std::to_string(c.runs() - 1) + ")");
    }
    std::vector<std::string> values;
    const std::string text = engine::RunScenarioText(c, print_run, &values);
    std::cout << "# run " << print_run << " of " << campaign << ":";
    for (size_t k = 0; k < values.size(); ++k) std::cout << (k ? ", " : " ") << c.columns[k] << " = " << values[k];
    std::cout << "\n" << text;
    return kOk;
  }
  const bool tty = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  long last_tenth = -1;
  auto progress = [&](long done, long total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const long tenth = total ? done * 10 / total : 10;
    if (!tty && tenth == last_tenth) return;
    last_tenth = tenth;
    char line[160];
    if (done > 0 && done < total) {
      std::snprintf(line, sizeof line, "sweep: %ld/%ld runs, %.0f s, about %.0f s left", done, total, elapsed,
                    elapsed / done * (total - done));
    } else {
      std::snprintf(line, sizeof line, "sweep: %ld/%ld runs, %.0f s", done, total, elapsed);
    }
    std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
  };
  const std::vector<engine::CampaignRow> rows = engine::RunCampaign(c, shard, jobs, progress);
  if (tty) std::cerr << "\n";
  engine::WriteCampaignResults(out, c, shard, rows, report);
  long converged = 0, diverged = 0, invalid = 0;
  const engine::CampaignRow* first_invalid = nullptr;
  for (const auto& r : rows) {
    converged += r.status == "converged";
    diverged += r.status == "diverged";
    if (r.status == "invalid") {
      ++invalid;
      if (!first_invalid) first_invalid = &r;
    }
  }
  std::cout << "sweep " << campaign << ": " << rows.size() << " runs (" << c.cases << " cases x " << c.seeds
            << " seeds" << (shard.count > 1 ? ", shard " + shard_text : std::string()) << "): " << converged
            << " converged, " << rows.size() - converged - diverged - invalid << " not, " << diverged << " diverged"
            << (invalid ? ", " + std::to_string(invalid) + " INVALID" : std::string()) << " -> " << out << "/runs.csv, "
            << out << "/cases.csv\n";
  if (first_invalid) {
    // The load-time checks cover the ends of every draw's range; a run
    // between them that the loader refuses is still bad input.
    std::cerr << "swarm: " << invalid << " run(s) had an invalid scenario, the first: " << first_invalid->message << "\n";
    return kBadInput;
  }
  return kOk;
}

int RunId(const std::vector<std::string>& args) {
  const auto owner = Command("run-id",
                         "Prints a new run id (for processes started by hand, compose or across hosts:\n"
                         "give every process of one run the same --run-id or $SWARM_RUN_ID).");
  CLI::App& app = *owner;
  if (!engine::ParseCommandLine(app, args)) return kOk;
  std::cout << engine::NewRunId() << "\n";
  return kOk;
}

int Keys(const std::vector<std::string>& args) {
  const auto owner = Command(
      "keys",
      "Makes the DDS-Security key folder DIR of a run of SCENARIO (docs/security.md): a CA, one\n"
      "identity certificate and key per process (plant, leader, monitor, agent-<g> for the agent\n"
      "process whose first vehicle is g), signed governance and one signed permissions document\n"
      "per process, derived from the scenario's graph and the layout: an agent may publish only\n"
      "its own commands, telemetry and errors, and read only the leader, its own states and its\n"
      "neighbours' errors. Give every process `--security DIR` (or $SWARM_DDS_SECURITY) and the\n"
      "same --layout. Without --ca-cert/--ca-key a new CA is made and its key discarded once\n"
      "everything is signed. DIR must not exist; it is made mode 0700, its files 0600.");
  CLI::App& app = *owner;
  std::string scenario, out, layout_spec, run_id, follow, protection = "encrypt", ca_cert, ca_key;
  int domain = -1;
  uint32_t valid_days = 30;
  app.add_option("SCENARIO", scenario, "scenario file")->required();
  app.add_option("--out", out, "the key folder to make (must not exist)")->type_name("DIR")->required();
  app.add_option("--layout", layout_spec, "the agent processes' groups, as the processes take it (default: one per vehicle)")
      ->type_name("SPEC");
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { domain = static_cast<int>(engine::ParseDomain("--domain", v)); },
         "grant this DDS domain only (default any, 0..232)")
      ->type_name("N")
      ->check(engine::Checked("--domain", engine::ParseDomain));
  app.add_option("--run-id", run_id, "grant this run's partition only (default any run)")
      ->type_name("ID")
      ->check(engine::Checked("--run-id", engine::CheckRunId));
  app.add_option("--protection", protection, "payloads encrypted (default) or signed only")->type_name("encrypt|sign");
  app.add_option("--ca-cert", ca_cert, "your CA's PEM certificate (with --ca-key)")->type_name("FILE");
  app.add_option("--ca-key", ca_key, "your CA's unencrypted PEM private key (it is not copied)")->type_name("FILE");
  app.add_option("--valid-days", valid_days, "certificates and permissions expire after D days (default 30)")
      ->type_name("D")
      ->check(Number("--valid-days", "a whole number of days 1..3650",
                     [](double d) { return d >= 1 && d <= 3650 && d == static_cast<long>(d); }));
  app.add_option("--follow", follow, "the followed vehicle's state topic (swarm run --leader-follow)")->type_name("TOPIC");
  if (!engine::ParseCommandLine(app, args)) return kOk;
  const engine::LoadedScenario s = engine::LoadScenarioFile(scenario);
  const runtime::Layout layout =
      runtime::Layout::Parse("--layout", layout_spec, static_cast<uint32_t>(s.scenario.vehicles.size()));
  dds::security::KeySpec spec = runtime::RunKeySpec(*s.scenario.graph, layout, follow, domain, run_id);
  spec.protection = dds::security::ParseProtection("--protection", protection);
  spec.ca_cert_file = ca_cert;
  spec.ca_key_file = ca_key;
  spec.valid_days = valid_days;
  dds::security::WriteKeyFolder(out, spec);
  std::cout << "wrote " << out << ": " << spec.grants.size() << " identities (";
  for (size_t i = 0; i < spec.grants.size(); ++i) {
    if (i == 3 && spec.grants.size() > 6) {
      std::cout << ", ... " << spec.grants.back().identity;
      break;
    }
    std::cout << (i ? ", " : "") << spec.grants[i].identity;
  }
  std::cout << "), payloads " << (spec.protection == dds::security::Protection::kEncrypt ? "encrypted" : "signed")
            << ", domain " << (domain < 0 ? std::string("any") : std::to_string(domain)) << ", partition "
            << spec.partition << ", CA " << (ca_cert.empty() ? "new (key discarded)" : ca_cert) << "\n";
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
    if (cmd == "run-id") return RunId(args);
    if (cmd == "sweep") return Sweep(args);
    if (cmd == "keys") return Keys(args);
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
