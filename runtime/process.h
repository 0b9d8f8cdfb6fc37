// What every DDS process shares: command-line options, SIGINT/SIGTERM
// handling, the status board (swarm/status: identity, heartbeats, who is
// gone), and the top-level error mapping (exit codes below).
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
#include "engine/run_options.h"
#include "engine/scenario_loader.h"
#include "engine/summary.h"
#include "swarm_topicsPubSubTypes.h"

namespace swarm::runtime {

// Exit codes: engine/run_options.h (0 ok, 1 failure, 2 bad input, 3 degraded,
// 128 + N stopped by signal N).
using engine::kExitBadInput;
using engine::kExitDegraded;
using engine::kExitOk;
using engine::kExitRuntime;

enum class Role : uint32_t { kLeader = 0, kPlant = 1, kAgent = 2, kMonitor = 3 };
// kStarting is sent from the status board's construction on; "ready" means
// a process's own start-up waits are over.
enum class RunState : uint32_t { kStarting = 0, kReady = 1, kRunning = 2, kDone = 3, kFailed = 4 };

// Status instance ids: agents use their vehicle id (1..n).
inline constexpr uint32_t kLeaderStatusId = 1000001;
inline constexpr uint32_t kPlantStatusId = 1000002;
inline constexpr uint32_t kMonitorStatusId = 1000003;
std::string StatusName(uint32_t status_id);  // "agent 3", "plant", ...

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// What a process announces on swarm/status, and what must agree between the
// processes of one run.
struct Identity {
  std::string run_id;         // --run-id / $SWARM_RUN_ID; also the DDS partition
  std::string scenario_hash;  // FNV-1a 64 of the scenario file (engine::LoadedScenario::hash)
  std::string scenario_file;  // its file name, for messages
  std::string version;        // SWARM_VERSION
};

// A run id: 1..64 characters of [A-Za-z0-9._-]. Throws BadUsage.
std::string CheckRunId(const std::string& opt, const std::string& id);
// A new run id no other run shares: "<UTC time>-<64 random bits in hex>".
std::string NewRunId();
// The DDS partition of run `run_id`: every entity of a run's processes is in it.
std::string RunPartition(const std::string& run_id);

struct Options {
  std::string scenario;
  std::string run_id;              // --run-id, else $SWARM_RUN_ID; required
  uint32_t domain = 0;             // --domain, else $SWARM_DDS_DOMAIN, else 0
  std::string profile;             // --profile, else $SWARM_DDS_PROFILE, else loopback
  double startup_timeout_s = 60.0; // waiting for the other processes (engine::ParseTimeout)
  double step_timeout_s = 10.0;    // lockstep: no progress for this long is a failure (engine::ParseTimeout)
  double realtime_factor = 0.0;    // 0: lockstep; F > 0: paced at F x real time (engine::ParseRealtimeFactor)
  bool allow_degraded = false;     // monitor: exit 0 (not kExitDegraded) on a degraded run
  std::vector<uint32_t> ids;       // agent: the vehicle ids of --id LIST ("3", "1-5", "1,4,7-9")
  std::string out;                 // monitor: run folder
  long inject_nan_step = -1;       // agent, for tests: send a NaN command at this step
  uint32_t inject_nan_id = 0;      // ...from this vehicle only (0: every agent of the process)
  bool with_monitor = true;        // plant/agents wait for the monitor
  std::string follow_topic;        // leader: forward a real vehicle's VehicleState topic
  engine::SummaryOptions summary;  // monitor: --steady-from, --tail-from, --band
};

// The checks of engine/run_options.h, throwing BadUsage.
// --realtime's value: a number in [kRealtimeMin, kRealtimeMax]; throws BadUsage.
double ParseRealtimeFactor(const std::string& opt, const std::string& v);
// A timeout in [kTimeoutMin_s, kTimeoutMax_s]; throws BadUsage.
double ParseTimeout(const std::string& opt, const std::string& v);
// A DDS domain id, 0..232; throws BadUsage.
uint32_t ParseDomain(const std::string& opt, const std::string& v);

// "3", "1-5", "1,4,7-9": ascending order, no repeats; throws BadUsage.
std::vector<uint32_t> ParseIdList(const std::string& opt, const std::string& v);

// Parses argv. Prints `usage` and exits 0 on --help; throws BadUsage otherwise.
Options ParseOptions(int argc, char** argv, const std::string& usage, bool wants_id, bool wants_out);

// SIGINT/SIGTERM set a flag (and wake waiters polling it).
void InstallStopHandlers();
bool StopRequested();
// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int StopSignal();
// Thrown when a stop was requested: RunMain prints "<name>: stopped by
// SIGTERM" and returns 128 + the signal. Stopped(status, me) publishes
// "failed: <me>: stopped by SIGTERM" first, so that the others name it.
struct StopRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void ThrowStopped(const std::string& me);

// Domain, profile, name and the run's partition (RunPartition(o.run_id)).
dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name);

using Clock = std::chrono::steady_clock;

// Every process sends its status as a heartbeat every kBeatPeriod, from a
// thread of its own, from its status board's construction to its
// destruction; one that is silent for kSilentLimit (no sample of its own, no
// heartbeat) counts as gone: it was killed, it is frozen, or its host is cut
// off. The limit is three beats, so one late or lost beat never names a live
// process. A process that said "done" may leave.
inline constexpr std::chrono::seconds kBeatPeriod{1};
inline constexpr std::chrono::seconds kSilentLimit{3};
// Trouble() names gone processes kGoneGrace after the first is silent for
// kSilentLimit, so one fault that takes several is named whole: a dead
// process is named 4.2 s (at most about 4.3 s) after its last heartbeat.
inline constexpr std::chrono::milliseconds kGoneGrace{1200};

// Publishes this process's status and follows everyone else's.
class StatusBoard {
 public:
  // notify(status) runs on every status sample received (on a DDS thread).
  // Publishes kStarting at once, then beats until destroyed.
  StatusBoard(dds::Participant& p, uint32_t my_id, Role role, Identity identity,
              std::function<void(const msg::Status&)> notify = {});
  ~StatusBoard();
  StatusBoard(const StatusBoard&) = delete;
  StatusBoard& operator=(const StatusBoard&) = delete;
  void Publish(RunState state, const std::string& message = "");
  bool Seen(uint32_t id, RunState at_least) const;
  // When a status sample of `id` last arrived, if ever.
  std::optional<Clock::time_point> LastHeard(uint32_t id) const;
  // A failure reported by another process, or "". A process's own failure
  // ("plant: ...") comes before one that only stops because of another's
  // ("stopping: ...").
  std::string OtherFailure() const;
  // "" or why this process must not run with another it heard: that one
  // announced another scenario file (hash) or software version.
  std::string Mismatch() const;
  // The processes this one depends on (status ids); Gone() watches them.
  void Watch(std::vector<uint32_t> ids);
  // "the plant, the monitor": the watched processes heard at least once,
  // not done, and silent (Silent) at `now`; "" if none.
  std::string Gone(Clock::time_point now) const;
  // The first reason to stop: another's failure ("stopping: ..."), a
  // mismatch, or a watched process gone; "" if none. Fail with it.
  std::string Trouble() const;
  // Status samples of other runs (another run id) rejected.
  uint64_t foreign() const;
  // "plant, leader, agent 1..5, monitor": every process heard announcing this
  // process's identity.
  std::vector<uint32_t> Agreeing() const;
  const Identity& identity() const { return identity_; }
  std::string name() const { return StatusName(my_id_); }  // "agent 3", "plant"

 private:
  void Write(RunState state, const std::string& message);
  void BeatLoop();

  uint32_t my_id_;
  Role role_;
  Identity identity_;
  mutable std::mutex mu_;
  struct Heard {
    msg::Status status;    // the latest status of that process
    Clock::time_point at;  // when it arrived
  };
  std::map<uint32_t, Heard> seen_;
  std::vector<uint32_t> watched_;
  uint64_t foreign_ = 0;
  std::mutex beat_mu_;
  std::condition_variable beat_cv_;
  bool stop_beat_ = false;
  RunState last_state_ = RunState::kStarting;
  std::string last_message_;
  std::function<void(const msg::Status&)> notify_;
  dds::Writer<msg::Status, msg::StatusPubSubType> status_pub_;
  dds::Reader<msg::Status, msg::StatusPubSubType> status_sub_;
  std::thread beat_thread_;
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

// Polls the parties every 10 ms until all are ready. Throws StopRequest on
// SIGINT/SIGTERM; fails (Fail) on status.Trouble(); after timeout_s fails
// with "<me>: timed out after N s waiting for <who>, ...". Returns true.
bool WaitForParties(const std::vector<Party>& parties, StatusBoard& status, const std::string& me,
                    double timeout_s);

// The run-time watchdog of a process whose work happens in DDS listeners.
// With `lock` held on the mutex the listeners use (they notify `cv` on
// progress and update `last_progress`), waits until done(). Throws
// StopRequest on SIGINT/SIGTERM; fails on status.Trouble(); when nothing has
// progressed for limit_s() seconds, fails with stalled(). Returns true.
bool Watch(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, StatusBoard& status,
           const std::function<bool()>& done, const std::function<double()>& limit_s,
           const std::chrono::steady_clock::time_point& last_progress, const std::function<std::string()>& stalled,
           const std::function<void()>& tick = {});

// After a process's own work is done: waits until the monitor says it is
// done (its outputs are complete), so that no process exits 0 for a run
// without outputs. Fails when the monitor fails or is gone, or on Trouble().
void AwaitMonitor(StatusBoard& status, const std::string& me);

// The options every process has, for its --help text.
std::string CommonOptionsHelp();

// main() of a DDS process: parse the options (usage = synopsis + about +
// common options + extra), install the signal handlers, load the scenario
// and run body(scenario, options), mapping errors to exit codes.
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& synopsis, const std::string& about,
                const std::string& extra, bool wants_id, bool wants_out,
                const std::function<int(const engine::LoadedScenario&, const Options&)>& body);

// The identity a process of run `o` announces for scenario `s`.
Identity MakeIdentity(const engine::LoadedScenario& s, const Options& o);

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
