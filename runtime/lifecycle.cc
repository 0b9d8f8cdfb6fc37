#include "runtime/lifecycle.h"

#include <algorithm>
#include <csignal>
#include <thread>

#include "engine/cmdline/log.h"

namespace swarm::runtime {
namespace {

std::atomic<int> g_stop{0};
// RunMain's process name ("swarm_plant"), for last words said where they arise.
std::string g_program;  // NOLINT: set once, by the process's outer RunMain, before any thread starts

void OnSignal(int sig) { g_stop.store(sig); }

}  // namespace

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool StopRequested() { return g_stop.load() != 0; }
int StopSignal() { return g_stop.load(); }

void Stopped(StatusBoard& status) {
  const int sig = StopSignal();
  const std::string message =
      status.name() + ": stopped by " + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal");
  status.Publish(RunState::kFailed, message);
  throw StopRequest(message);
}

int RunMain(const std::string& name, const std::function<int()>& body) {
  // The last words, one log line each (the launcher appends to the same log):
  // "<name>: bad input: ...", "<name>: failed: ...", "<name>: stopped by ...".
  const auto say = [&](const std::string& kind, const std::string& what) { engine::log::Error(name + ": " + kind + what); };
  if (g_program.empty()) g_program = name;  // the process's outer RunMain, before any thread (agents nest one per controller)
  try {
    return body();
  } catch (const Said&) {
    return kExitRuntime;  // Fail() logged it when it arose, before the teardown
  } catch (const BadUsage& e) {
    say("bad input: ", std::string(e.what()) + " (see --help)");
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    say("bad input: ", e.what());
    return kExitBadInput;
  } catch (const StopRequest& e) {
    say("", e.what());
    return 128 + (StopSignal() != 0 ? StopSignal() : SIGTERM);
  } catch (const std::exception& e) {
    say("failed: ", e.what());
    return kExitRuntime;
  }
}

void SayFailed(const std::string& message) {
  engine::log::Error((g_program.empty() ? std::string() : g_program + ": ") + "failed: " + message);
}

void Fail(StatusBoard& status, const std::string& message) {
  SayFailed(message);  // first: Publish may wait up to 2 s for a dead reader's acknowledgement
  status.Publish(RunState::kFailed, message);
  throw Said(message);
}

Party MatchedAtLeast(std::function<int()> matched, int want, std::string who) {
  return [matched = std::move(matched), want, who = std::move(who)]() -> std::string {
    const int got = matched();
    if (got >= want) return "";
    return want > 1 ? who + " (" + std::to_string(got) + " of " + std::to_string(want) + " matched)" : who;
  };
}

Party ReadyParty(const StatusBoard& status, uint32_t id) {
  return [&status, id]() -> std::string { return status.Seen(id, RunState::kReady) ? "" : StatusName(id); };
}

namespace {
// A failure during start-up: others may still be starting and not yet have
// discovered this process, and they would never hear of it (a status lives
// only as long as its writer) and wait out their own start-up timeout
// instead. So the failed status stays announced for kStartupFailureLinger
// (the beat thread repeats it) before this process leaves.
[[noreturn]] void FailAtStartup(StatusBoard& status, const std::string& message) {
  SayFailed(message);
  status.Publish(RunState::kFailed, message);
  const auto until = Clock::now() + kStartupFailureLinger;
  while (Clock::now() < until && !StopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  throw Said(message);
}
}  // namespace

void WaitForParties(const std::vector<Party>& parties, StatusBoard& status, const std::string& me,
                    double timeout_s) {
  const auto deadline = Clock::now() + Ms(timeout_s);
  for (;;) {
    std::string missing;
    for (const Party& p : parties) {
      const std::string who = p();
      if (!who.empty()) missing += (missing.empty() ? "" : ", ") + who;
    }
    // Trouble before success: a mismatch heard with the last "ready" refuses the run.
    if (StopRequested()) Stopped(status);
    const std::string trouble = status.Trouble();
    if (!trouble.empty()) FailAtStartup(status, trouble);
    if (missing.empty()) return;
    if (Clock::now() > deadline) {
      FailAtStartup(status,
                    me + ": timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s waiting for " + missing);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void WatchOnce(StatusBoard& status, const std::function<double()>& limit_s, const Clock::time_point& last_progress,
               const std::function<std::string()>& stalled) {
  if (StopRequested()) {
    engine::log::Warn("(at the stop: " + stalled() + ")");
    Stopped(status);
  }
  const std::string trouble = status.Trouble();
  if (!trouble.empty()) {
    // Where this process stood, for the post-mortem: it may be the cause.
    engine::log::Warn("(at the stop: " + stalled() + ")");
    Fail(status, trouble);
  }
  // Not counting the time this process was deaf itself (StatusBoard::DeafSince):
  // frozen, it could not progress either.
  if (Clock::now() - last_progress - status.DeafSince(last_progress) > Ms(limit_s())) Fail(status, stalled());
}

void Watch(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, StatusBoard& status,
           const std::function<bool()>& done, const std::function<double()>& limit_s,
           const Clock::time_point& last_progress, const std::function<std::string()>& stalled) {
  while (!done()) {
    cv.wait_for(lock, std::chrono::milliseconds(50));
    if (done()) break;
    WatchOnce(status, limit_s, last_progress, stalled);
  }
}

void AwaitMonitor(StatusBoard& status, std::chrono::milliseconds never_heard_limit) {
  const Clock::time_point since = Clock::now();
  for (;;) {
    if (status.Seen(kMonitorStatusId, RunState::kDone)) return;
    if (StopRequested()) Stopped(status);
    const std::string trouble = status.Trouble();
    if (!trouble.empty()) Fail(status, trouble + "; the run's outputs are incomplete");
    // A monitor that is alive beats every kBeatPeriod; one never heard is
    // not "gone" to Trouble() (it only names processes that fell silent),
    // so without this a process whose status reader never matched the
    // monitor's writer would wait here for ever.
    if (!status.LastHeard(kMonitorStatusId) && Clock::now() - since > never_heard_limit) {
      Fail(status, status.name() + ": never heard from the monitor in " + std::to_string(never_heard_limit.count()) +
                       " ms after its own work: the monitor's status does not reach this process (not matched, or "
                       "cut off), so the run's outputs cannot be confirmed");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int ProcessMain(int argc, char** argv, const std::string& name, const std::string& about, bool wants_id,
                bool wants_out, const std::function<int(const engine::LoadedScenario&, const Options&)>& body) {
  return RunMain(name, [&] {
    const Options o = ParseOptions(argc, argv, name, about, wants_id, wants_out);
    InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    return body(s, o);
  });
}

}  // namespace swarm::runtime
