// The life cycle of a DDS process: signals, start-up waits, the run-time
// watchdog, waiting for the monitor at the end, last words and exit codes
// (RunMain), and main() itself (ProcessMain).
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/options.h"
#include "runtime/status_board.h"

namespace swarm::runtime {

// SIGINT/SIGTERM set a flag (and wake waiters polling it).
void InstallStopHandlers();
bool StopRequested();
// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int StopSignal();
// Thrown when a stop was requested: RunMain prints "<name>: stopped by
// SIGTERM" and returns 128 + the signal.
struct StopRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A stop was requested: publishes "failed: plant: stopped by SIGTERM" (so
// that the others name this process), then throws it as StopRequest.
[[noreturn]] void Stopped(StatusBoard& status);

// Runs body(), mapping exceptions to exit codes with a one-line message.
int RunMain(const std::string& name, const std::function<int()>& body);

// A failure whose last words were logged where it arose (Fail): RunMain
// returns 1 for it without saying it again.
struct Said : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Logs "<name>: failed: <message>" at once (not after the teardown, which
// takes seconds: the log's time stamp is when the process knew), publishes
// `failed` with the message, then throws it as Said.
[[noreturn]] void Fail(StatusBoard& status, const std::string& message);

// A party a process waits for at start-up: returns "" when ready, otherwise
// a description of who is missing.
using Party = std::function<std::string()>;
Party MatchedAtLeast(std::function<int()> matched, int want, std::string who);
// A party that is there once status instance `id` has said it is ready.
Party ReadyParty(const StatusBoard& status, uint32_t id);

// How long a process that fails during start-up keeps its failure announced
// before it leaves, so that processes still starting hear it (WaitForParties).
inline constexpr std::chrono::seconds kStartupFailureLinger{5};

// Polls the parties every 10 ms until all are ready. Throws StopRequest on
// SIGINT/SIGTERM; fails on status.Trouble(); after timeout_s fails with
// "<me>: timed out after N s waiting for <who>, ..."; a failure here is kept
// announced for kStartupFailureLinger first. Returns when all are ready.
void WaitForParties(const std::vector<Party>& parties, StatusBoard& status, const std::string& me,
                    double timeout_s);

// The run-time watchdog of a process whose work happens in DDS listeners.
// With `lock` held on the mutex the listeners use (they notify `cv` on
// progress and update `last_progress`), waits until done(). Throws
// StopRequest on SIGINT/SIGTERM; fails on status.Trouble(); when nothing has
// progressed for limit_s() seconds (not counting the time the process was
// deaf itself, StatusBoard::DeafSince), fails with stalled().
// Returns once done().
// One look of Watch: stop requested, trouble, or no progress for limit_s().
void WatchOnce(StatusBoard& status, const std::function<double()>& limit_s,
               const std::chrono::steady_clock::time_point& last_progress, const std::function<std::string()>& stalled);
void Watch(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, StatusBoard& status,
           const std::function<bool()>& done, const std::function<double()>& limit_s,
           const std::chrono::steady_clock::time_point& last_progress, const std::function<std::string()>& stalled);

// After a process's own work is done: waits until the monitor says it is
// done (its outputs are complete), so that no process exits 0 for a run
// without outputs. Fails when the monitor fails or is gone, or on Trouble(),
// and when the monitor has not been heard at all within never_heard_limit
// (three missed beats and the grace with which gone processes are named).
void AwaitMonitor(StatusBoard& status,
                  std::chrono::milliseconds never_heard_limit = kSilentLimit + kGoneGrace);

// main() of a DDS process: parse the options (ParseOptions: --help shows
// `about` and the options), install the signal handlers, load the scenario
// and run body(scenario, options), mapping errors to exit codes.
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& about, bool wants_id,
                bool wants_out, const std::function<int(const engine::LoadedScenario&, const Options&)>& body);

// The same for a process that is one App(scenario, options) and its Run().
template <class App>
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& about, bool wants_id,
                bool wants_out) {
  return ProcessMain(argc, argv, name, about, wants_id, wants_out,
                     [](const engine::LoadedScenario& s, const Options& o) {
                       App app(s, o);
                       return app.Run();
                     });
}


}  // namespace swarm::runtime
