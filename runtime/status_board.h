// The status board (swarm/status): what every process announces (its state,
// the run id, the scenario hash, the version), heartbeats from a thread of
// its own, and what each process learns from the others' statuses: a
// failure, a mismatch, a process gone silent.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/writer.h"
#include "runtime/options.h"
#include "swarm_topicsPubSubTypes.h"

namespace swarm::runtime {

enum class Role : uint32_t { kLeader = 0, kPlant = 1, kAgent = 2, kMonitor = 3 };
// kStarting is sent from the status board's construction on; "ready" means
// a process's own start-up waits are over.
enum class RunState : uint32_t { kStarting = 0, kReady = 1, kRunning = 2, kDone = 3, kFailed = 4 };

// Status instance ids: an agent process uses the first vehicle id of its
// group (runtime::Layout): one status per process, whatever the number of
// controllers it runs.
inline constexpr uint32_t kLeaderStatusId = 1000001;
inline constexpr uint32_t kPlantStatusId = 1000002;
inline constexpr uint32_t kMonitorStatusId = 1000003;
std::string StatusName(uint32_t status_id);  // "agent 3", "agents 1-500", "plant", ...
// How StatusName names the agent processes of groups of several vehicles
// ("agents 1-500"); each process sets it from its layout. Without it an
// agent status id is "agent <id>".
void SetAgentGroupNames(std::map<uint32_t, std::string> names);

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
// A process can only judge others by what it heard while it ran. When its
// own beat thread wakes more than kOwnStallSlack after it was due (the
// process was frozen, or not scheduled), it was deaf for up to its whole
// sleep (when in it the stall began is unknown): the silence of the
// processes it follows, and its own lack of progress, are counted without
// that sleep (StatusBoard::DeafSince), and without the sleep its beat thread
// is overdue from right now. At most kBeatPeriod more than was lost is given
// back per stall, so a process that stalls often still names a dead peer,
// later by at most that per stall. Without this an agent frozen for 4.5 s (or for 4 s under a
// flood that filled its queues) named the plant, the leader and the
// monitor gone on waking, instead of being named itself.
inline constexpr std::chrono::milliseconds kOwnStallSlack{200};

class StatusBoard;

// One reader of swarm/status for all the status boards of a process (the
// controllers of one agent process share it): each sample is handed to
// every registered board on the reader's thread. Without it, every board of
// a 25-controller process would get every heartbeat over DDS, 25 times.
//
// With DDS-Security (a participant with an identity) the statuses come from
// one topic per identity, swarm/status/<identity>, which only that identity
// may write (runtime::RunGrants); a sample whose id is not its topic's
// identity's (an authenticated process posing as another) is dropped and
// counted (forged()). Without it, from swarm/status, where anyone on the
// partition may write anything (docs/security.md, Limits).
class StatusHub {
 public:
  // `agent_status_ids`: the agent processes' status ids (Identity), whose
  // topics a secure hub reads besides the plant's, the leader's and the
  // monitor's.
  StatusHub(dds::Participant& p, const std::vector<uint32_t>& agent_status_ids);
  ~StatusHub();  // the reader is closed first: no sample is handed out after
  StatusHub(const StatusHub&) = delete;
  StatusHub& operator=(const StatusHub&) = delete;
  void Add(StatusBoard* board);
  void Remove(StatusBoard* board);  // waits for a hand-out in progress
  // Secure: samples dropped because their id was not their topic's identity's.
  uint64_t forged() const { return forged_.load(); }

 private:
  void HandOut(const msg::Status& s);
  std::mutex mu_;
  std::vector<StatusBoard*> boards_;
  std::atomic<uint64_t> forged_{0};
  std::vector<std::unique_ptr<dds::Reader<msg::Status, msg::StatusPubSubType>>> status_subs_;
};

// Publishes this process's status and follows everyone else's.
class StatusBoard {
 public:
  // notify(status) runs on every status sample that is news (a new process,
  // state or message; not a heartbeat), on a DDS thread.
  // Publishes kStarting at once, then beats until destroyed.
  // `hub`: the process's shared status reader (it must outlive this board);
  // null: this board reads on its own.
  StatusBoard(dds::Participant& p, uint32_t my_id, Role role, Identity identity,
              std::function<void(const msg::Status&)> notify = {}, StatusHub* hub = nullptr);
  ~StatusBoard();
  StatusBoard(const StatusBoard&) = delete;
  StatusBoard& operator=(const StatusBoard&) = delete;
  void Publish(RunState state, const std::string& message = "");
  // A board shared by `members` controllers (one agent process): Publish of
  // kReady, kRunning or kDone is sent once every member has published it
  // (the process is ready when all its controllers are); kFailed at once.
  void SetMembers(size_t members);
  bool Seen(uint32_t id, RunState at_least) const;
  // Process `id` said it failed (its own reason or a relay): it left with a
  // word, so it is not silently gone; OtherFailure() tells why.
  bool Failed(uint32_t id) const;
  // When a status sample of `id` last arrived, if ever.
  std::optional<Clock::time_point> LastHeard(uint32_t id) const;
  // A failure reported by another process, or "". A process's own failure
  // ("plant: ...") comes before one that only stops because of another's
  // ("stopping: ...").
  std::string OtherFailure() const;
  // "" or why this process must not run with another it heard: that one
  // announced another scenario file (hash) or software version.
  std::string Mismatch() const;
  // Heartbeats only when due() says so (default: always). An agent's
  // telemetry is its heartbeat while it flows; with many processes, a beat
  // from every one to every other costs more than the run itself.
  void SetBeatWhen(std::function<bool()> due);
  // A data sample from process `id` (its telemetry, its command): it lives,
  // as if it had sent a status (Silent, Gone).
  void Alive(uint32_t id);
  // The beat thread, asleep from `slept` and due at `due`, woke at `now`
  // (public for tests): more than kOwnStallSlack late is an own stall, of
  // its whole sleep (the process may have been frozen from its start on),
  // ending at `now`.
  void Woke(Clock::time_point slept, Clock::time_point due, Clock::time_point now);
  // How long this process was deaf (its own stalls, kOwnStallSlack) after
  // `since`: the part of each stall after `since`, plus, when its beat
  // thread is overdue at this moment (a stall in progress, or just over),
  // its sleep since then.
  Clock::duration DeafSince(Clock::time_point since) const;
  // The processes this one depends on (status ids); Gone() watches them.
  void Watch(std::vector<uint32_t> ids);
  // "the plant, the monitor": the watched processes heard at least once,
  // not done, and silent (Silent) at `now`; "" if none.
  std::string Gone(Clock::time_point now) const;
  // The first reason to stop: another's failure ("stopping: ..."), a
  // mismatch, or a watched process gone; "" if none. Fail with it.
  std::string Trouble() const;
  // Status samples rejected: of other runs (another run id), or, with
  // DDS-Security, posing as another process (StatusHub::forged; counted by
  // every board of the hub).
  uint64_t foreign() const;
  // What this process's statuses say it rejected (msg::Status::rejected):
  // count() (its own invalid inputs; must not block: it is called from the
  // heartbeat thread and inside Publish) plus foreign(). Without it, foreign().
  void SetRejectedCount(std::function<uint64_t()> count);
  // What process `id` last said it rejected (0 if never heard).
  uint64_t RejectedBy(uint32_t id) const;
  // "plant, leader, agent 1..5, monitor": every process heard announcing this
  // process's identity.
  std::vector<uint32_t> Agreeing() const;
  const Identity& identity() const { return identity_; }
  std::string name() const { return StatusName(my_id_); }  // "agent 3", "plant"

 private:
  friend class StatusHub;
  void OnStatus(const msg::Status& s);  // from the hub's reader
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
  std::vector<uint32_t> mismatched_;  // ids heard with another scenario hash or version, in order
  uint64_t foreign_ = 0;
  std::mutex beat_mu_;
  std::condition_variable beat_cv_;
  bool stop_beat_ = false;
  RunState last_state_ = RunState::kStarting;
  size_t members_ = 1;
  std::map<RunState, size_t> reached_;  // members that published each state (guarded by beat_mu_)
  std::string last_message_;
  std::function<void(const msg::Status&)> notify_;
  std::function<bool()> beat_due_;  // guarded by beat_mu_
  std::function<uint64_t()> rejected_count_;  // guarded by beat_mu_
  dds::Writer<msg::Status, msg::StatusPubSubType> status_pub_;
  std::unique_ptr<StatusHub> own_hub_;  // when no hub was given
  StatusHub* hub_;
  // When the beat thread went to sleep and is next due (steady-clock ticks),
  // and the latest own stalls (end, length), the newest last; at most kStallsKept.
  static constexpr size_t kStallsKept = 32;
  std::atomic<Clock::rep> due_ticks_;
  std::atomic<Clock::rep> slept_ticks_;
  mutable std::mutex stall_mu_;
  std::deque<std::pair<Clock::time_point, Clock::duration>> stalls_;
  std::thread beat_thread_;
};

// True when process `id` has been silent for more than kSilentLimit at `now`:
// no sample of its own since `last_sample` and no status (heartbeat) either,
// not counting the time `status`'s own process was deaf (DeafSince).
bool Silent(const StatusBoard& status, uint32_t id, Clock::time_point last_sample, Clock::time_point now);

}  // namespace swarm::runtime
