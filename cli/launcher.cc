#include "cli/launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dds/participant.h"
#include "engine/cmdline/command_line.h"
#include "engine/cmdline/log.h"
#include "engine/cmdline/run_options.h"
#include "engine/outputs/output.h"
#include "engine/outputs/summary.h"
#include "engine/scenario/scenario_loader.h"
#include "runtime/layout.h"
#include "runtime/proc_stat.h"
#include "runtime/security_grants.h"

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t g_interrupted = 0;
void OnSignal(int) { g_interrupted = 1; }

constexpr int kShutdownGraceS = 20;

struct Child {
  std::string name;  // "agent 3"
  std::string log;
  pid_t pid = -1;
  bool running = false;
  int status = 0;
  long max_rss_kb = 0;  // peak resident set size, from wait4
  double cpu_s = 0.0;   // user + system CPU time, from wait4 (with the children it waited for)
  double children_cpu_s = -1.0;  // of that, its waited-for children's (the monitor's gnuplot); < 0: unknown
  std::vector<std::string> argv;  // to start it again (--restart-agents)
  int restarts = 0;
};

std::string FindBinary(const std::string& self_exe, const std::string& name, const std::string& subdir) {
  std::vector<fs::path> dirs;
  if (const char* d = std::getenv("SWARM_BIN_DIR")) dirs.emplace_back(d);
  const fs::path here = fs::path(self_exe).parent_path();
  dirs.push_back(here);
  dirs.push_back(here.parent_path() / subdir);
  for (const fs::path& d : dirs) {
    const fs::path p = d / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  throw std::runtime_error("cannot find " + name + " (looked in $SWARM_BIN_DIR, " + here.string() + ", " +
                           (here.parent_path() / subdir).string() + ")");
}

// The message of a log's last line (engine/cmdline/log.h: without its time and level).
std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return std::string(engine::log::MessageOf(last));
}

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log, int stdout_fd, bool append = false,
            int participant_id = -1) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The child dies with the launcher, whatever kills it.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    // O_APPEND: the launcher appends the monitor's stdout lines to the same
    // file, and every write of either lands at the end, none over another.
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | (append ? 0 : O_TRUNC) | O_APPEND, 0644);
    if (fd < 0) _exit(127);
    dup2(stdout_fd >= 0 ? stdout_fd : fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the launcher, which stops the children
    if (participant_id >= 0) setenv(dds::kEnvParticipantId, std::to_string(participant_id).c_str(), 1);
    std::vector<char*> cargv;
    for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    execv(cargv[0], cargv.data());
    std::fprintf(stderr, "exec %s: %s\n", cargv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

// A process's last words: the last line of its log in the form every
// process ends with on failure (runtime::RunMain: "swarm_plant: failed: ...",
// "...: bad input: ...", "...: stopped by SIGTERM"), else "".
std::string LastWords(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    line = std::string(engine::log::MessageOf(line));
    if (line.rfind("swarm_", 0) != 0) continue;
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string rest = line.substr(colon + 2);
    if (rest.rfind("failed: ", 0) == 0 || rest.rfind("bad input: ", 0) == 0 || rest.rfind("stopped by ", 0) == 0) {
      last = rest.rfind("failed: ", 0) == 0 ? rest.substr(8) : rest;
    }
  }
  return last;
}

std::string SignalName(int sig) {
  const char* name = sigabbrev_np(sig);
  return std::to_string(sig) + (name != nullptr ? std::string(" (SIG") + name + ")" : "");
}

// "plant was killed by signal 9 (SIGKILL) (not by swarm run): no last
// words; its log ends: ..." ("agents 51-100 were killed ..." for one process
// of several controllers) or "agent 3 exited with code 1: agent 3 stalled at ...".
std::string Describe(const Child& c) {
  const std::string words = LastWords(c.log);
  if (WIFEXITED(c.status)) {
    const std::string what = c.name + " exited with code " + std::to_string(WEXITSTATUS(c.status));
    if (!words.empty()) return what + ": " + words;
    const std::string last = LastLine(c.log);
    return what + (last.empty() ? " and left an empty log" : "; its log ends: " + last);
  }
  if (WIFSIGNALED(c.status)) {
    const std::string last = LastLine(c.log);
    return c.name + (runtime::NamesSeveral(c.name) ? " were" : " was") + " killed by signal " + SignalName(WTERMSIG(c.status)) +
           " (not by swarm run): no last words" +
           (last.empty() ? "; its log is empty" : "; its log ends: " + last);
  }
  return c.name + " stopped";
}

// After a failed run: the files a killed monitor left half-written
// (*.partial) go, so that nothing half-written is left behind; logs/ stays.
void RemovePartials(const std::string& out) {
  // Half-written outputs go; the run log of what happened before the failure
  // stays, as run.swlog.incomplete (swarm log reads it).
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    if (e.path().extension() != ".partial") continue;
    if (e.path().filename() == "run.swlog.partial") {
      fs::rename(e.path(), out + "/run.swlog.incomplete", ec);
      if (!ec) continue;
    }
    fs::remove(e.path(), ec);
  }
}

// Why the monitor called the run degraded: summary.json's health reasons.
std::string DegradedReasons(const std::string& out) {
  try {
    std::ifstream in(out + "/summary.json");
    const engine::Json summary = engine::Json::parse(in);  // named: a reference into a temporary would dangle
    std::string reasons;
    for (const auto& r : summary.at("health").at("reasons")) {
      reasons += (reasons.empty() ? "" : "; ") + r.get<std::string>();
    }
    return reasons;
  } catch (const std::exception& e) {
    return std::string("see summary.json health (") + e.what() + ")";
  }
}

// Of the processes that ended abnormally, the one that is the cause: one
// killed by a signal (nothing else can name it better), else one with a
// reason of its own (not "stopping: X failed: ..."), else the first.
const Child* Cause(const std::vector<const Child*>& failed) {
  for (const Child* c : failed) {
    if (WIFSIGNALED(c->status)) return c;
  }
  for (const Child* c : failed) {
    if (LastWords(c->log).rfind("stopping: ", 0) != 0) return c;
  }
  return failed.empty() ? nullptr : failed.front();
}

void StopAll(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    bool any = false;
    for (Child& c : children) {
      if (!c.running) continue;
      if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
        c.running = false;
      } else {
        any = true;
      }
    }
    if (!any) return;
    if (std::chrono::steady_clock::now() > deadline) {
      for (Child& c : children) {
        if (c.running) {
          kill(c.pid, SIGKILL);
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      }
      return;
    }
    usleep(20000);
  }
}

}  // namespace

// --agents-per-process auto: controllers per agent process for n vehicles.
// Each agent process costs wake-ups every step (its state batch in, an error
// batch to each neighbouring process, its command batch out), while a
// controller's own step takes microseconds: one process for up to 500
// controllers, then one more per 500, at most one per core
// (docs/benchmarks.md has the measurements behind it).
size_t AutoAgentsPerProcess(size_t n) {
  const size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t procs = std::max<size_t>(1, std::min(cores, (n + 499) / 500));
  return (n + procs - 1) / procs;
}

int RunCommand(const std::vector<std::string>& args, const std::string& self_exe) {
  std::string scenario, out;
  std::vector<std::string> pass;  // options every process gets
  int domain = -1;
  long nan_vehicle = -1, nan_step = -1;  // test hook: --inject-nan-at ID:STEP
  long per_process = 0;                  // --agents-per-process K; 0: auto
  std::string run_id;                    // --run-id, else a new one
  bool allow_degraded = false;           // --allow-degraded: a degraded run exits 0
  bool fatal_loss = false;               // --fatal-loss: in real time a lost agent ends the run
  bool restart_agents = false;           // --restart-agents: in real time a dead agent is started again
  std::string follow;                    // --leader-follow TOPIC: non-virtual leader
  std::string secure;                    // --secure[=encrypt|sign]: DDS-Security, keys in DIR/keys
  std::vector<std::string> monitor_args;  // summary windows, for the monitor only
  CLI::App app(
      "Runs SCENARIO as separate processes over DDS (loopback-only profile unless\n"
      "$SWARM_DDS_PROFILE says otherwise): swarm_leader, swarm_plant, one swarm_agent per\n"
      "vehicle and swarm_monitor. DIR (default runs/<scenario>-<time>/) receives logs/ with\n"
      "each process's output and the monitor's timeseries.csv and summary.json, in the\n"
      "format of `swarm sim`. Every run has its own id (--run-id, default a new random one),\n"
      "passed to every process and used as the DDS partition of all its topics: runs on one\n"
      "domain never see each other's samples. The domain defaults to one derived from this\n"
      "process id. A run that completed but degraded (missed, late or rejected commands or\n"
      "samples, incomplete steps: summary.json \"health\") exits 3, or 0 with --allow-degraded.",
      "swarm run");
  app.footer("Exit: 0 success, 1 a process failed (named, with its reason), 2 bad input, 3 degraded,\n"
             "130 interrupted.");
  app.add_option("SCENARIO", scenario, "scenario file")->required();
  app.add_option("--out", out, "the run folder (default runs/<scenario>-<time>/)")->type_name("DIR");
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { domain = static_cast<int>(engine::ParseDomain("--domain", v)); },
         "DDS domain id (default derived from this process id)")
      ->type_name("N")
      ->check(engine::Checked("--domain", engine::ParseDomain));
  app.add_option("--run-id", run_id, "the run's id (default a new one)")
      ->type_name("ID")
      ->check(engine::Checked("--run-id", engine::CheckRunId));
  app.add_flag("--allow-degraded", allow_degraded, "a degraded run exits 0");
  app.add_flag("--restart-agents", restart_agents,
               "real time: an agent process that dies is started again; it rejoins the running simulation "
               "(a new controller; the plant flies its commands again from its first one)");
  app.add_flag("--fatal-loss", fatal_loss,
               "real time: an agent process that dies ends the run (default: the run goes on without it, degraded; "
               "in lockstep it always ends the run)");
  // --realtime alone is 1x; --realtime=F is F x real time (checked here: bad input names no child).
  std::string realtime;
  app.add_flag("--realtime{1}", realtime, "real time, paced at F x real time (0.001..10000; --realtime: 1)")
      ->type_name("[=F]")
      ->check(engine::Checked("--realtime", engine::ParseRealtimeFactor));
  app.add_option_function<std::string>(
         "--step-timeout", [&](const std::string& v) { pass.insert(pass.end(), {"--step-timeout", v}); },
         "fail if the run makes no progress for S s (default 10)")
      ->type_name("S")
      ->check(engine::Checked("--step-timeout", engine::ParseTimeout));
  app.add_option_function<std::string>(
         "--startup-timeout", [&](const std::string& v) { pass.insert(pass.end(), {"--startup-timeout", v}); },
         "wait at most S s for the processes to start (default 60)")
      ->type_name("S")
      ->check(engine::Checked("--startup-timeout", engine::ParseTimeout));
  engine::SummaryOptions summary_check;
  engine::AddSummaryOptions(app, &summary_check, &monitor_args);
  app.add_flag("--secure{encrypt}", secure,
               "DDS-Security (docs/security.md): a new CA and per-process keys in DIR/keys, permissions from the\n"
               "graph; payloads encrypted (--secure, --secure=encrypt) or signed (--secure=sign)")
      ->type_name("[=encrypt|sign]")
      ->check(engine::Checked("--secure", [](const std::string& o, const std::string& v) {
        (void)dds::security::ParseProtection(o, v);
      }));
  app.add_option("--leader-follow", follow, "the leader forwards a real vehicle's VehicleState samples")
      ->type_name("TOPIC");
  app.add_option_function<std::string>(
         "--agents-per-process",
         [&](const std::string& v) {
           per_process = v == "auto" ? 0 : static_cast<long>(engine::ParseNumberOption("--agents-per-process", v));
         },
         "run the controllers K to a process (swarm_agent --id 1-K, ...; same results; auto\n"
         "(the default): one agent process per core, see README)")
      ->type_name("K|auto")
      ->check(engine::Checked("--agents-per-process", [](const std::string& o, const std::string& v) {
        if (v == "auto") return;
        const double k = engine::ParseNumberOption(o, v);
        if (!(k >= 1 && k <= 1e6) || k != static_cast<long>(k)) {
          throw std::invalid_argument(o + ": expected a whole K >= 1 or auto, got '" + v + "'");
        }
      }));
  app.add_option_function<std::string>(
         "--inject-nan-at",
         [&](const std::string& v) {
           const size_t colon = v.find(':');
           nan_vehicle = static_cast<long>(engine::ParseNumberOption("--inject-nan-at", v.substr(0, colon)));
           nan_step = static_cast<long>(engine::ParseNumberOption("--inject-nan-at", v.substr(colon + 1)));
         },
         "test hook: agent ID sends a NaN command at STEP")
      ->type_name("ID:STEP")
      ->check(engine::Checked("--inject-nan-at", [](const std::string& o, const std::string& v) {
        const size_t colon = v.find(':');
        try {
          if (colon == std::string::npos) throw std::invalid_argument("");
          engine::ParseNumberOption(o, v.substr(0, colon));
          engine::ParseNumberOption(o, v.substr(colon + 1));
        } catch (const std::invalid_argument&) {
          throw std::invalid_argument(o + ": expected VEHICLE:STEP, got " + v);
        }
      }));
  if (!engine::ParseCommandLine(app, args)) return 0;
  if (!realtime.empty()) pass.push_back("--realtime=" + realtime);
  if (fatal_loss) pass.push_back("--fatal-loss");
  if (restart_agents && (realtime.empty() || fatal_loss)) {
    throw std::invalid_argument("--restart-agents: takes --realtime and not --fatal-loss (in lockstep, or with "
                                "--fatal-loss, a dead agent ends the run)");
  }
  // Real time without --fatal-loss: an agent process that dies is a lost
  // vehicle, not a failed run (docs/network.md).
  const bool survive_loss = !realtime.empty() && !fatal_loss;
  const engine::LoadedScenario s = engine::LoadScenarioFile(scenario);  // bad input: exit 2 before anything starts
  if (out.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    out = "runs/" + s.scenario.name + "-" + stamp;
  }
  engine::CheckOutDir("--out", out);
  // Runs that share a domain (this default collides now and then) are kept
  // apart by their run ids: every entity of a run is in its own partition.
  if (domain < 0) domain = 1 + static_cast<int>(getpid() % 200);
  if (run_id.empty()) run_id = engine::NewRunId();
  engine::MakeRunDirectories(out, out + "/logs");
  const std::string abs_scenario = fs::absolute(scenario).string();
  const size_t n = s.scenario.vehicles.size();
  const size_t k = per_process > 0 ? static_cast<size_t>(per_process) : AutoAgentsPerProcess(n);
  // Every process is told the groups: the topics are per agent process.
  if (k > 1) pass.insert(pass.end(), {"--layout", "chunks:" + std::to_string(k)});
  if (!secure.empty()) {
    // Before any process starts: each gets its identity in this folder.
    const runtime::Layout layout = runtime::Layout::Parse(
        "--agents-per-process", k > 1 ? "chunks:" + std::to_string(k) : "", static_cast<uint32_t>(n));
    dds::security::KeySpec spec = runtime::RunKeySpec(*s.scenario.graph, layout, follow, domain, run_id);
    spec.protection = dds::security::ParseProtection("--secure", secure);
    const std::string keys = fs::absolute(out + "/keys").string();
    dds::security::WriteKeyFolder(keys, spec);
    pass.insert(pass.end(), {"--security", keys});
  }
  const std::vector<std::string> common = [&] {
    std::vector<std::string> c{"--run-id", run_id, "--domain", std::to_string(domain)};
    c.insert(c.end(), pass.begin(), pass.end());
    c.push_back(abs_scenario);
    return c;
  }();

  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  std::vector<Child> children;
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
  fcntl(pipe_fd[0], F_SETFD, FD_CLOEXEC);
  fcntl(pipe_fd[1], F_SETFD, FD_CLOEXEC);
  auto start = [&](const std::string& name, const std::string& log, std::vector<std::string> argv, int fd) {
    argv.insert(argv.end(), common.begin(), common.end());
    Child c;
    c.name = name;
    c.log = out + "/logs/" + log;
    c.running = true;
    c.argv = argv;
    c.pid = Spawn(argv, c.log, fd);
    children.push_back(c);
  };
  std::cout << "swarm run: " << s.scenario.name << ", " << n << " vehicles, run " << run_id << ", domain " << domain
            << (secure.empty() ? std::string() : ", secure (" + secure + ", keys in " + out + "/keys)") << " -> "
            << out << std::endl;
  try {
    std::vector<std::string> monitor{FindBinary(self_exe, "swarm_monitor", "monitor"), "--out", out};
    monitor.insert(monitor.end(), monitor_args.begin(), monitor_args.end());
    start("monitor", "monitor.log", monitor, pipe_fd[1]);
    // The plant is told the followed topic too: it waits for that extra reader.
    std::vector<std::string> plant{FindBinary(self_exe, "swarm_plant", "plant")};
    if (!follow.empty()) {
      plant.push_back("--follow");
      plant.push_back(follow);
    }
    start("plant", "plant.log", plant, -1);
    const std::string agent_bin = FindBinary(self_exe, "swarm_agent", "agents");
    for (size_t first = 1; first <= n; first += k) {
      const size_t last = std::min(n, first + k - 1);
      const std::string ids = first == last ? std::to_string(first) : std::to_string(first) + "-" + std::to_string(last);
      std::vector<std::string> argv{agent_bin, "--id", ids};
      if (nan_vehicle >= static_cast<long>(first) && nan_vehicle <= static_cast<long>(last)) {
        argv.push_back("--inject-nan-at");
        argv.push_back(std::to_string(nan_vehicle) + ":" + std::to_string(nan_step));
      }
      // "agent 3" / "agents 1-5": how a failure names it; agent3.log / agents1-5.log.
      start((first == last ? "agent " : "agents ") + ids, (first == last ? "agent" : "agents") + ids + ".log", argv, -1);
    }
    std::vector<std::string> leader{FindBinary(self_exe, "swarm_leader", "leader")};
    if (!follow.empty()) {
      leader.push_back("--follow");
      leader.push_back(follow);
    }
    start("leader", "leader.log", leader, -1);
  } catch (...) {
    StopAll(children);
    throw;
  }
  close(pipe_fd[1]);

  const auto t0 = std::chrono::steady_clock::now();
  std::string pending;
  std::string stuck;                   // a process that would not leave after the run
  std::vector<const Child*> failed;    // ended abnormally, in order
  std::optional<std::chrono::steady_clock::time_point> first_failure;
  bool degraded = false;
  size_t alive = children.size();
  bool pipe_open = true;
  std::optional<std::chrono::steady_clock::time_point> run_over;  // plant and monitor done
  const auto exited_ok = [](const Child& c) {
    if (!WIFEXITED(c.status)) return false;
    const int code = WEXITSTATUS(c.status);
    return code == engine::kExitOk || (c.name == "monitor" && code == engine::kExitDegraded);
  };
  // After the first abnormal end, the others get a moment to end by
  // themselves (they stop within a second of a failure they hear of), so that
  // the cause can be told from what followed it (Cause).
  const auto kCauseWindow = std::chrono::milliseconds(1500);
  constexpr int kMaxRestarts = 3;  // per agent process: one that keeps dying is not restarted for ever
  int restarted_total = 0;          // restarts so far, every agent process
  while (alive > 0 || pipe_open) {
    if (g_interrupted) {
      StopAll(children);
      std::cerr << "swarm run: interrupted; stopped every process; logs in " << out << "/logs" << std::endl;
      return 130;
    }
    if (pipe_open) {
      pollfd p{pipe_fd[0], POLLIN, 0};
      if (poll(&p, 1, 100) > 0) {
        char buf[4096];
        const ssize_t got = read(pipe_fd[0], buf, sizeof buf);
        if (got <= 0) {
          pipe_open = false;
        } else {
          pending.append(buf, static_cast<size_t>(got));
          size_t nl;
          while ((nl = pending.find('\n')) != std::string::npos) {
            const std::string logged = pending.substr(0, nl);
            const std::string line(engine::log::MessageOf(logged));
            pending.erase(0, nl + 1);
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::cout << "[monitor] " << line;
            if (line.rfind("t = ", 0) == 0) {
              const double t = std::atof(line.c_str() + 4);
              if (wall > 0) std::printf("  (wall %.1f s, %.1fx real time)", wall, t / wall);
            }
            std::cout << std::endl;
            std::ofstream(out + "/logs/monitor.log", std::ios::app) << logged << "\n";
          }
        }
      }
    } else {
      usleep(50000);
    }
    const auto now = std::chrono::steady_clock::now();
    for (Child& c : children) {
      if (!c.running) continue;
      // Exited? Then, before it is reaped, its own CPU and its children's
      // (wait4 gives their sum).
      siginfo_t info{};
      if (waitid(P_PID, c.pid, &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid != c.pid) continue;
      const std::optional<runtime::ProcessCpu> split = runtime::ReadProcessCpu(c.pid);
      struct rusage ru {};
      if (wait4(c.pid, &c.status, 0, &ru) == c.pid) {
        c.running = false;
        c.max_rss_kb = ru.ru_maxrss;
        c.cpu_s = ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        c.children_cpu_s = split ? split->children_s : -1.0;
        --alive;
        if (!exited_ok(c) && survive_loss && c.name.rfind("agent", 0) == 0) {
          std::cerr << "swarm run: " << Describe(c) << "; the run goes on without it (the plant holds its last "
                    << "command; --fatal-loss ends the run instead)" << std::endl;
          if (restart_agents && !run_over && c.restarts < kMaxRestarts) {
            // Started again, same command line, its log continued: it rejoins
            // the running simulation (docs/network.md).
            std::ofstream(c.log, std::ios::app) << "--- swarm run: restarted after: " << Describe(c) << " ---\n";
            // A fresh participant id, from the top of the 64 that loopback
            // discovery reaches down (the first processes took the lowest):
            // not the dead process's, whose shared-memory port its peers may
            // have given up on (docs/known-issues.md).
            const int id = restarted_total < 32 ? 63 - restarted_total : -1;
            ++restarted_total;
            c.pid = Spawn(c.argv, c.log, -1, /*append=*/true, id);
            c.running = true;
            ++c.restarts;
            ++alive;
            std::cerr << "swarm run: " << c.name << " restarted (pid " << c.pid << ", restart " << c.restarts << " of at most "
                      << kMaxRestarts << ")" << std::endl;
          }
        } else if (!exited_ok(c)) {
          failed.push_back(&c);
          if (!first_failure) first_failure = now;
        } else if (c.name == "monitor" && WEXITSTATUS(c.status) == engine::kExitDegraded) {
          degraded = true;
        }
      }
    }
    // Once the plant and the monitor have finished, the run is over: a process
    // still there after kShutdownGraceS is stuck in its shutdown (seen once in
    // Fast DDS's participant teardown with 50 agents) and is a failure.
    bool over = true;
    for (const Child& c : children) {
      if ((c.name == "plant" || c.name == "monitor") && (c.running || !exited_ok(c))) over = false;
    }
    if (over && failed.empty()) {
      if (!run_over) run_over = now;
      if (now - *run_over > std::chrono::seconds(kShutdownGraceS)) {
        for (Child& c : children) {
          if (c.running && c.restarts > 0) {
            // A restarted agent that had not rejoined by the end (still
            // starting up): the run is over without it; stopped, not stuck.
            kill(c.pid, SIGTERM);
            std::cerr << "swarm run: " << c.name << " (restarted) had not rejoined when the run ended: stopped" << std::endl;
            c.restarts = -1;  // said once
            continue;
          }
          if (c.running && c.restarts == 0 && stuck.empty()) {
            stuck = c.name + " did not exit within " + std::to_string(kShutdownGraceS) +
                    " s after the run ended (stuck in its shutdown): " + LastLine(c.log);
          }
        }
      }
    }
    const bool settle = !failed.empty() && (alive == 0 || now - *first_failure > kCauseWindow);
    if (settle || !stuck.empty()) {
      StopAll(children);
      close(pipe_fd[0]);
      const std::string failure = stuck.empty() ? Describe(*Cause(failed)) : stuck;
      RemovePartials(out);
      std::cerr << "swarm run: " << failure << "\nswarm run: stopped every process; logs in " << out << "/logs"
                << (fs::exists(out + "/run.swlog.incomplete")
                        ? "; what the monitor logged before the failure: " + out + "/run.swlog.incomplete (swarm log reads it)"
                        : "")
                << std::endl;
      return engine::kExitRuntime;
    }
  }
  close(pipe_fd[0]);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  {
    // Peak memory and CPU time of each process, also kept in logs/resources.txt.
    std::ostringstream r;
    long agents_max = 0, agents_sum = 0, agents = 0;
    double agents_cpu = 0.0;
    for (const Child& c : children) {
      if (c.name.rfind("agent", 0) == 0) {
        agents_max = std::max(agents_max, c.max_rss_kb);
        agents_sum += c.max_rss_kb;
        agents_cpu += c.cpu_s;
        ++agents;
      } else {
        r << "peak RSS " << c.name << ": " << c.max_rss_kb / 1024.0 << " MiB\n";
      }
    }
    if (agents > 0) {
      r << "peak RSS agents: max " << agents_max / 1024.0 << " MiB, mean " << agents_sum / 1024.0 / agents
        << " MiB over " << agents << "\n";
    }
    for (const Child& c : children) {
      if (c.name.rfind("agent", 0) != 0) {
        r << "CPU " << c.name << ": " << c.cpu_s << " s";
        // The monitor's report is drawn by gnuplot, its child, after the last row.
        if (c.children_cpu_s > 0.0) {
          r << " (its own " << c.cpu_s - c.children_cpu_s << " s, its children's " << c.children_cpu_s
            << " s: " << (c.name == "monitor" ? "the report's gnuplot" : "processes it started") << ")";
        }
        r << "\n";
      }
    }
    if (agents > 0) r << "CPU agents: " << agents_cpu << " s over " << agents << "\n";
    std::ofstream(out + "/logs/resources.txt") << r.str();
    std::cout << r.str();
  }
  std::cout << "swarm run: done in " << wall << " s wall; " << out << "/timeseries.csv, " << out << "/summary.json"
            << std::endl;
  if (degraded) {
    std::cout << "swarm run: the run is DEGRADED: " << DegradedReasons(out)
              << (allow_degraded ? "; exit 0 (--allow-degraded)" : "; exit 3") << std::endl;
    return allow_degraded ? engine::kExitOk : engine::kExitDegraded;
  }
  return engine::kExitOk;
}

}  // namespace swarm::cli
