#include "runtime/status_board.h"

#include <algorithm>

#include "dds/topics.h"
#include "engine/cmdline/log.h"
#include "runtime/layout.h"
#include "runtime/security_grants.h"

namespace swarm::runtime {
namespace {

bool Primary(const std::string& message) { return message.rfind("stopping: ", 0) != 0; }

}  // namespace

namespace {
std::mutex group_names_mu;
std::map<uint32_t, std::string> group_names;
}  // namespace

void SetAgentGroupNames(std::map<uint32_t, std::string> names) {
  std::lock_guard<std::mutex> lock(group_names_mu);
  group_names = std::move(names);
}

std::string StatusName(uint32_t id) {
  if (id == kLeaderStatusId) return "leader";
  if (id == kPlantStatusId) return "plant";
  if (id == kMonitorStatusId) return "monitor";
  {
    std::lock_guard<std::mutex> lock(group_names_mu);
    const auto it = group_names.find(id);
    if (it != group_names.end()) return it->second;
  }
  return "agent " + std::to_string(id);
}

StatusHub::StatusHub(dds::Participant& p, const std::vector<uint32_t>& agent_status_ids) {
  using StatusReader = dds::Reader<msg::Status, msg::StatusPubSubType>;
  if (p.security_identity().empty()) {
    status_subs_.push_back(std::make_unique<StatusReader>(
        p, dds::StatusTopic(), [this](const msg::Status& s) { HandOut(s); }, dds::kStatusReaderProfile));
    return;
  }
  for (const std::string& identity : RunIdentities(agent_status_ids)) {
    status_subs_.push_back(std::make_unique<StatusReader>(
        p, dds::StatusTopic(identity),
        [this, identity](const msg::Status& s) {
          const Role role = s.id() == kPlantStatusId    ? Role::kPlant
                            : s.id() == kLeaderStatusId  ? Role::kLeader
                            : s.id() == kMonitorStatusId ? Role::kMonitor
                                                         : Role::kAgent;
          if (StatusIdentity(s.id()) != identity || s.role() != static_cast<uint32_t>(role)) {
            ++forged_;  // posing as another process: never taken as its word
            return;
          }
          HandOut(s);
        },
        dds::kStatusReaderProfile));
  }
}

void StatusHub::HandOut(const msg::Status& s) {
  std::lock_guard<std::mutex> lock(mu_);
  for (StatusBoard* b : boards_) b->OnStatus(s);
}

StatusHub::~StatusHub() { status_subs_.clear(); }

void StatusHub::Add(StatusBoard* board) {
  std::lock_guard<std::mutex> lock(mu_);
  boards_.push_back(board);
}

void StatusHub::Remove(StatusBoard* board) {
  std::lock_guard<std::mutex> lock(mu_);
  boards_.erase(std::remove(boards_.begin(), boards_.end(), board), boards_.end());
}

StatusBoard::StatusBoard(dds::Participant& p, uint32_t my_id, Role role, Identity identity,
                         std::function<void(const msg::Status&)> notify, StatusHub* hub)
    : my_id_(my_id),
      role_(role),
      identity_(std::move(identity)),
      notify_(std::move(notify)),
      status_pub_(p, p.security_identity().empty() ? dds::StatusTopic() : dds::StatusTopic(p.security_identity()),
                  dds::kStatusWriterProfile),
      own_hub_(hub == nullptr ? std::make_unique<StatusHub>(p, identity_.agent_status_ids) : nullptr),
      hub_(hub == nullptr ? own_hub_.get() : hub),
      due_ticks_((Clock::now() + kBeatPeriod).time_since_epoch().count()),
      slept_ticks_(Clock::now().time_since_epoch().count()) {
  hub_->Add(this);
  Write(RunState::kStarting, "");
  beat_thread_ = std::thread([this] { BeatLoop(); });
}

void StatusBoard::OnStatus(const msg::Status& s) {
  bool news = true;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (s.run_id().to_string() != identity_.run_id) {
      ++foreign_;  // another run's process (a partition set up by hand?): never taken as ours
      return;
    }
    const auto it = seen_.find(s.id());
    if (it == seen_.end()) {
      // Its identity is checked once, on first sight (it cannot change).
      if (s.id() != my_id_ && (s.scenario_hash().to_string() != identity_.scenario_hash ||
                               s.version().to_string() != identity_.version ||
                               s.layout_hash().to_string() != identity_.layout_hash)) {
        mismatched_.push_back(s.id());
      }
    } else {
      // A heartbeat (same state and message) is no news: it only refreshes `at`.
      news = it->second.status.state() != s.state() || it->second.status.message() != s.message();
    }
    seen_[s.id()] = {s, Clock::now()};
  }
  // Only news wakes the process's watch loop: with many processes, every
  // heartbeat would wake every watcher several times a second.
  if (notify_ && news) notify_(s);
}

StatusBoard::~StatusBoard() {
  hub_->Remove(this);  // no sample reaches this board from here on
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    stop_beat_ = true;
  }
  beat_cv_.notify_all();
  if (beat_thread_.joinable()) beat_thread_.join();
}

void StatusBoard::BeatLoop() {
  std::unique_lock<std::mutex> lock(beat_mu_);
  for (;;) {
    const Clock::time_point slept = Clock::now();
    const Clock::time_point due = slept + kBeatPeriod;
    slept_ticks_.store(slept.time_since_epoch().count());
    due_ticks_.store(due.time_since_epoch().count());
    if (beat_cv_.wait_until(lock, due, [this] { return stop_beat_; })) return;
    Woke(slept, due, Clock::now());
    if (beat_due_ && !beat_due_()) continue;
    const RunState state = last_state_;
    const std::string message = last_message_;
    lock.unlock();
    Write(state, message);
    lock.lock();
  }
}

void StatusBoard::Woke(Clock::time_point slept, Clock::time_point due, Clock::time_point now) {
  const Clock::duration late = now - due;
  if (late <= kOwnStallSlack) return;
  {
    // When in its sleep the process was frozen is unknown: the whole sleep
    // is given back (at most kBeatPeriod more than it lost).
    std::lock_guard<std::mutex> lock(stall_mu_);
    stalls_.emplace_back(now, now - slept);
    if (stalls_.size() > kStallsKept) stalls_.pop_front();
  }
  engine::log::Info(StatusName(my_id_) + ": own stall: its heartbeat thread woke " +
                    std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(late).count()) +
                    " ms late; that time is not counted against the processes it watches");
}

Clock::duration StatusBoard::DeafSince(Clock::time_point since) const {
  const Clock::time_point now = Clock::now();
  const Clock::time_point due{Clock::duration(due_ticks_.load())};
  const Clock::time_point slept{Clock::duration(slept_ticks_.load())};
  Clock::duration deaf = Clock::duration::zero();
  if (now - due > kOwnStallSlack && now > since) deaf = now - std::max(slept, since);  // overdue right now: its whole sleep
  std::lock_guard<std::mutex> lock(stall_mu_);
  for (auto it = stalls_.rbegin(); it != stalls_.rend() && it->first > since; ++it) {
    deaf += std::min(it->second, it->first - since);
  }
  return deaf;
}

void StatusBoard::SetMembers(size_t members) {
  std::lock_guard<std::mutex> lock(beat_mu_);
  members_ = std::max<size_t>(1, members);
}

void StatusBoard::Publish(RunState state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    if (state != RunState::kFailed && state != RunState::kStarting && members_ > 1) {
      // A shared board: the process has reached `state` when all its members have.
      if (++reached_[state] < members_) return;
    }
    // A shared board: one member's failure stays the process's last word.
    if (members_ > 1 && last_state_ == RunState::kFailed && state != RunState::kFailed) return;
    last_state_ = state;
    last_message_ = message;
  }
  Write(state, message);
  if (state == RunState::kDone || state == RunState::kFailed) {
    // The last words must reach the others before this process leaves (a
    // lost "failed" would make them name it gone instead); returns at once
    // when every reader has acknowledged.
    status_pub_.WaitForAcknowledgments(std::chrono::seconds(2));
  }
}

bool StatusBoard::Failed(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  return it != seen_.end() && it->second.status.state() == static_cast<uint32_t>(RunState::kFailed);
}

std::optional<Clock::time_point> StatusBoard::LastHeard(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  if (it == seen_.end()) return std::nullopt;
  return it->second.at;
}

void StatusBoard::Write(RunState state, const std::string& message) {
  msg::Status s;
  s.id(my_id_);
  s.role(static_cast<uint32_t>(role_));
  s.state(static_cast<uint32_t>(state));
  s.message(message.substr(0, 511));
  s.run_id(identity_.run_id.substr(0, 64));
  s.scenario_hash(identity_.scenario_hash.substr(0, 16));
  s.scenario_file(identity_.scenario_file.substr(0, 128));
  s.version(identity_.version.substr(0, 32));
  s.layout_hash(identity_.layout_hash.substr(0, 16));
  std::function<uint64_t()> count;
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    count = rejected_count_;
  }
  s.rejected((count ? count() : 0) + foreign());
  status_pub_.write(s);
}

bool StatusBoard::Seen(uint32_t id, RunState at_least) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  return it != seen_.end() && it->second.status.state() >= static_cast<uint32_t>(at_least) &&
         it->second.status.state() != static_cast<uint32_t>(RunState::kFailed);
}

std::string StatusBoard::OtherFailure() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string secondary;
  for (const auto& [id, heard] : seen_) {
    if (id == my_id_ || heard.status.state() != static_cast<uint32_t>(RunState::kFailed)) continue;
    const std::string message = heard.status.message().to_string();
    if (Primary(message)) return StatusName(id) + " failed: " + message;
    // A relay ("stopping: X failed: ...") is passed on as its cause, never
    // nested ("stopping: leader failed: stopping: X failed: ...").
    if (secondary.empty()) secondary = message.substr(std::string("stopping: ").size());
  }
  return secondary;
}

std::string StatusBoard::Mismatch() const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::string me = StatusName(my_id_);
  const auto describe = [](const std::string& who, const std::string& file, const std::string& hash,
                           const std::string& version) {
    return who + " loaded " + file + " (FNV-1a " + hash + ", v" + version + ")";
  };
  if (mismatched_.empty()) return "";
  // The plant first: it is the run's reference when several differ.
  uint32_t id = mismatched_.front();
  for (uint32_t m : mismatched_) {
    if (m == kPlantStatusId) id = m;
  }
  const msg::Status& st = seen_.at(id).status;
  const bool version = st.version().to_string() != identity_.version;
  if (!version && st.scenario_hash().to_string() == identity_.scenario_hash) {
    // The same scenario and software, other agent groups (--layout).
    return "layout mismatch: " + StatusName(id) + " was started with agent groups of FNV-1a " +
           st.layout_hash().to_string() + ", but " + me + " with " + identity_.layout + " (FNV-1a " +
           identity_.layout_hash + "): every process of a run takes the same --layout; refused, nothing runs";
  }
  // Short enough to travel whole in a Status message when relayed.
  return std::string(version ? "software version" : "scenario") + " mismatch: " +
         describe(StatusName(id), st.scenario_file().to_string(), st.scenario_hash().to_string(),
                  st.version().to_string()) +
         ", but " + describe(me, identity_.scenario_file, identity_.scenario_hash, identity_.version) +
         ": refused, nothing runs";
  return "";
}

void StatusBoard::Watch(std::vector<uint32_t> ids) {
  std::lock_guard<std::mutex> lock(mu_);
  watched_ = std::move(ids);
}

void StatusBoard::SetBeatWhen(std::function<bool()> due) {
  std::lock_guard<std::mutex> lock(beat_mu_);
  beat_due_ = std::move(due);
}

void StatusBoard::Alive(uint32_t id) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  if (it != seen_.end()) it->second.at = Clock::now();
}

std::string StatusBoard::Gone(Clock::time_point now) const {
  std::vector<std::pair<uint32_t, Clock::time_point>> heard;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (uint32_t id : watched_) {
      const auto it = seen_.find(id);
      if (it == seen_.end() || it->second.status.state() == static_cast<uint32_t>(RunState::kDone)) continue;
      heard.emplace_back(id, it->second.at);
    }
  }
  std::string gone;
  for (const auto& [id, at] : heard) {
    if (now - at - DeafSince(at) > kSilentLimit) {
      gone += (gone.empty() ? "" : ", ") + std::string(id >= kLeaderStatusId ? "the " : "") + StatusName(id);
    }
  }
  return gone;
}

std::string StatusBoard::Trouble() const {
  const std::string other = OtherFailure();
  if (!other.empty()) return "stopping: " + other;
  const std::string mismatch = Mismatch();
  if (!mismatch.empty()) return StatusName(my_id_) + ": " + mismatch;
  // One fault (a host cut off, say) takes several processes, whose last beats
  // lie up to a beat period apart: once the first has been silent for the
  // limit, wait kGoneGrace more, so that the message names all of them.
  const auto now = Clock::now();
  if (Gone(now - kGoneGrace).empty()) return "";
  const std::string gone = Gone(now);
  return StatusName(my_id_) + ": " + gone + (NamesSeveral(gone) ? " are" : " is") + " gone (no status for " +
         std::to_string(kSilentLimit.count()) + " s: killed, frozen or cut off)";
}

void StatusBoard::SetRejectedCount(std::function<uint64_t()> count) {
  std::lock_guard<std::mutex> lock(beat_mu_);
  rejected_count_ = std::move(count);
}

uint64_t StatusBoard::RejectedBy(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  return it == seen_.end() ? 0 : it->second.status.rejected();
}

uint64_t StatusBoard::foreign() const {
  std::lock_guard<std::mutex> lock(mu_);
  return foreign_ + hub_->forged();
}

std::vector<uint32_t> StatusBoard::Agreeing() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<uint32_t> ids{my_id_};
  for (const auto& [id, heard] : seen_) {
    if (id != my_id_ && heard.status.scenario_hash().to_string() == identity_.scenario_hash &&
        heard.status.version().to_string() == identity_.version &&
        heard.status.layout_hash().to_string() == identity_.layout_hash) {
      ids.push_back(id);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool Silent(const StatusBoard& status, uint32_t id, Clock::time_point last_sample, Clock::time_point now) {
  const std::optional<Clock::time_point> heard = status.LastHeard(id);
  const Clock::time_point last = heard ? std::max(last_sample, *heard) : last_sample;
  return now - last - status.DeafSince(last) > kSilentLimit;
}

}  // namespace swarm::runtime
