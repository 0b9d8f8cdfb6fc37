// What every DDS process shares: command-line options, SIGINT/SIGTERM
// handling, the status board (swarm/status), and the top-level error mapping
// (exit 0 at the end of the scenario, 2 on bad input, 1 on a runtime failure).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/writer.h"
#include "engine/scenario_loader.h"
#include "engine/summary.h"
#include "swarm_topicsPubSubTypes.h"

namespace swarm::runtime {

inline constexpr int kExitOk = 0, kExitRuntime = 1, kExitBadInput = 2;

enum class Role : uint32_t { kLeader = 0, kPlant = 1, kAgent = 2, kMonitor = 3 };
enum class RunState : uint32_t { kReady = 0, kRunning = 1, kDone = 2, kFailed = 3 };

// Status instance ids: agents use their vehicle id (1..n).
inline constexpr uint32_t kLeaderStatusId = 1000001;
inline constexpr uint32_t kPlantStatusId = 1000002;
inline constexpr uint32_t kMonitorStatusId = 1000003;
std::string StatusName(uint32_t status_id);  // "agent 3", "plant", ...

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Options {
  std::string scenario;
  uint32_t domain = 0;             // --domain, else $SWARM_DDS_DOMAIN, else 0
  std::string profile;             // --profile, else $SWARM_DDS_PROFILE, else loopback
  double startup_timeout_s = 60.0; // waiting for the other processes
  double step_timeout_s = 10.0;    // lockstep: no progress for this long is a failure
  double realtime_factor = 0.0;    // 0: lockstep; F > 0: paced at F x real time
  std::vector<uint32_t> ids;       // agent: the vehicle ids of --id LIST ("3", "1-5", "1,4,7-9")
  std::string out;                 // monitor: run folder
  long inject_nan_step = -1;       // agent, for tests: send a NaN command at this step
  uint32_t inject_nan_id = 0;      // ...from this vehicle only (0: every agent of the process)
  bool with_monitor = true;        // plant/agents wait for the monitor
  std::string follow_topic;        // leader: forward a real vehicle's VehicleState topic
  engine::SummaryOptions summary;  // monitor: --steady-from, --tail-from, --band
};

// "3", "1-5", "1,4,7-9": ascending order, no repeats; throws BadUsage.
std::vector<uint32_t> ParseIdList(const std::string& opt, const std::string& v);

// Parses argv. Prints `usage` and exits 0 on --help; throws BadUsage otherwise.
Options ParseOptions(int argc, char** argv, const std::string& usage, bool wants_id, bool wants_out);

// SIGINT/SIGTERM set a flag (and wake waiters polling it).
void InstallStopHandlers();
bool StopRequested();

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name);

using Clock = std::chrono::steady_clock;

// A process that waits sends a heartbeat this often (StatusBoard::Beat), and
// one that is silent for kSilentLimit (no sample of its own, no heartbeat)
// counts as gone: it died without a goodbye, or its host is cut off. The
// limit is three beats, so one late or lost beat never names a live process.
inline constexpr std::chrono::seconds kBeatPeriod{1};
inline constexpr std::chrono::seconds kSilentLimit{3};

// Publishes this process's status and follows everyone else's.
class StatusBoard {
 public:
  // notify(status) runs on every status sample received (on a DDS thread).
  StatusBoard(dds::Participant& p, uint32_t my_id, Role role, std::function<void(const msg::Status&)> notify = {});
  void Publish(RunState state, const std::string& message = "");
  // Sends the last published status again (a heartbeat), at most once per
  // kBeatPeriod; cheap to call from any loop.
  void Beat();
  bool Seen(uint32_t id, RunState at_least) const;
  // When a status sample of `id` last arrived, if ever.
  std::optional<Clock::time_point> LastHeard(uint32_t id) const;
  // A failure reported by another process, or "".
  std::string OtherFailure() const;

 private:
  void Write(RunState state, const std::string& message);

  uint32_t my_id_;
  Role role_;
  mutable std::mutex mu_;
  struct Heard {
    msg::Status status;    // the latest status of that process
    Clock::time_point at;  // when it arrived
  };
  std::map<uint32_t, Heard> seen_;
  std::mutex beat_mu_;
  RunState last_state_ = RunState::kReady;
  std::string last_message_;
  bool published_ = false;
  Clock::time_point last_write_{};
  std::function<void(const msg::Status&)> notify_;
  dds::Writer<msg::Status, msg::StatusPubSubType> status_pub_;
  dds::Reader<msg::Status, msg::StatusPubSubType> status_sub_;
};

// True when process `id` has been silent for more than kSilentLimit at `now`:
// no sample of its own since `last_sample` and no status (heartbeat) either.
bool Silent(const StatusBoard& status, uint32_t id, Clock::time_point last_sample, Clock::time_point now);

// Runs body(), mapping exceptions to exit codes with a one-line message.
int RunMain(const std::string& name, const std::function<int()>& body);

// Publishes `failed` with the message, then throws it as std::runtime_error.
[[noreturn]] void Fail(StatusBoard& status, const std::string& message);

// A party a process waits for at start-up: returns "" when ready, otherwise
// a description of who is missing.
using Party = std::function<std::string()>;
Party MatchedAtLeast(std::function<int()> matched, int want, std::string who);
// A party that is there once status instance `id` has said it is ready.
Party ReadyParty(const StatusBoard& status, uint32_t id);

// Polls the parties every 10 ms until all are ready. Returns false on
// SIGINT/SIGTERM; throws on another process's failure; after timeout_s
// fails (Fail) with "<me>: timed out after N s waiting for <who>, ...".
bool WaitForParties(const std::vector<Party>& parties, StatusBoard& status, const std::string& me,
                    double timeout_s);

// The run-time watchdog of a process whose work happens in DDS listeners.
// With `lock` held on the mutex the listeners use (they notify `cv` on
// progress and update `last_progress`), waits until done(). Returns false on
// SIGINT/SIGTERM; throws on another process's failure; when nothing has
// progressed for limit_s() seconds, fails with stalled().
bool Watch(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, StatusBoard& status,
           const std::function<bool()>& done, const std::function<double()>& limit_s,
           const std::chrono::steady_clock::time_point& last_progress, const std::function<std::string()>& stalled,
           const std::function<void()>& tick = {});

// The options every process has, for its --help text.
std::string CommonOptionsHelp();

// main() of a DDS process: parse the options (usage = synopsis + about +
// common options + extra), install the signal handlers, load the scenario
// and run body(scenario, options), mapping errors to exit codes.
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& synopsis, const std::string& about,
                const std::string& extra, bool wants_id, bool wants_out,
                const std::function<int(const engine::LoadedScenario&, const Options&)>& body);

// The same for a process that is one App(scenario, options) and its Run().
template <class App>
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& synopsis,
                const std::string& about, const std::string& extra, bool wants_id, bool wants_out) {
  return ProcessMain(argc, argv, name, synopsis, about, extra, wants_id, wants_out,
                     [](const engine::LoadedScenario& s, const Options& o) {
                       App app(s, o);
                       return app.Run();
                     });
}

inline std::chrono::milliseconds Ms(double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000.0)); }

}  // namespace swarm::runtime
