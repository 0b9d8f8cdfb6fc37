#include "agents/group_link.h"

#include <algorithm>
#include <set>

#include "dds/topics.h"
#include "runtime/convert.h"
#include "runtime/security_grants.h"

namespace swarm::agents {

GroupLink::GroupLink(const engine::LoadedScenario& scenario, const runtime::Options& options,
                     const runtime::Layout& layout, const std::vector<uint32_t>& ids, dds::Participant& participant)
    : layout_(layout),
      group_(layout.GroupOf(ids.front())),
      ids_(ids),
      patience_(runtime::WritePatience(options, scenario.scenario.timing.control_period_s)),
      with_monitor_(options.with_monitor),
      participant_(participant) {
  const core::Graph& graph = *scenario.scenario.graph;
  // Which other groups hear which of this group's vehicles, and which of
  // theirs this group hears: the graph is undirected, so the same pairs.
  // (runtime::NeighbourGroups; the run's DDS permissions grant these topics.)
  std::map<size_t, std::set<uint32_t>> out;  // group -> our vehicles it needs
  for (uint32_t id : ids_) {
    for (int j : graph.neighbours(static_cast<int>(id) - 1)) {
      const size_t h = layout_.GroupOf(static_cast<uint32_t>(j + 1));
      if (h != group_) out[h].insert(id);
    }
  }
  const std::vector<size_t> in = runtime::NeighbourGroups(layout_, graph, group_);
  for (const auto& [h, senders] : out) {
    error_groups_out_.push_back(h);
    error_pubs_.push_back(std::make_unique<dds::Writer<msg::ErrorBatch, msg::ErrorBatchPubSubType>>(
        participant_, dds::ErrorsTopic(layout_.Name(group_), layout_.Name(h))));
    for (uint32_t id : senders) error_dests_[id].push_back(error_pubs_.size() - 1);
  }
  error_groups_in_.assign(in.begin(), in.end());
  command_pub_ = std::make_unique<dds::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>>(
      participant_, dds::CommandsTopic(layout_.Name(group_)));
  telemetry_pub_ = std::make_unique<dds::Writer<msg::TelemetryBatch, msg::TelemetryBatchPubSubType>>(
      participant_, dds::TelemetryTopic(layout_.Name(group_)), dds::kLogWriterProfile);
  stream_thread_ = std::thread([this] { StreamThread(); });
  log_thread_ = std::thread([this] { LogThread(); });
}

GroupLink::~GroupLink() {
  CloseReaders();
  {
    std::lock_guard<std::mutex> lock(queue_mu_);
    stop_ = true;
  }
  stream_cv_.notify_all();
  log_cv_.notify_all();
  idle_cv_.notify_all();
  stream_thread_.join();
  log_thread_.join();
}

void GroupLink::OnState(uint32_t id, std::function<void(const msg::VehicleState&)> f) {
  state_handlers_[id] = std::move(f);
}

void GroupLink::OnLeader(std::function<void(const msg::LeaderBlock&)> f) { leader_handlers_.push_back(std::move(f)); }

void GroupLink::OnError(uint32_t sender, std::function<void(const msg::TrackingError&)> f) {
  error_handlers_[sender].push_back(std::move(f));
}

template <class F>
void GroupLink::Dispatch(F&& f) {
  // What the deferred controllers post and hand over on the LocalBus while
  // they step is deferred and batched in turn; the outermost callback then
  // writes it (also when one threw: what the others posted still goes out).
  const bool outermost = !DeferredSteps::Dispatching();
  try {
    DeferredSteps::AsCallback(std::forward<F>(f));
  } catch (...) {
    if (outermost) Flush();
    throw;
  }
  if (outermost) Flush();
}

void GroupLink::Open() {
  leader_sub_ = std::make_unique<dds::Reader<msg::LeaderBlock, msg::LeaderBlockPubSubType>>(
      participant_, dds::LeaderTopic(), [this](const msg::LeaderBlock& b) {
        if (alive_ && !b.states().empty()) alive_(runtime::kLeaderStatusId);
        Dispatch([&] {
          for (const auto& f : leader_handlers_) f(b);
        });
      });
  state_sub_ = std::make_unique<dds::Reader<msg::StateBatch, msg::StateBatchPubSubType>>(
      participant_, dds::StatesTopic(layout_.Name(group_)), [this](const msg::StateBatch& b) {
        Dispatch([&] {
          if (b.states().empty()) ++rejected_;  // carries nothing: not a valid sample
          bool ours = false;
          for (const msg::VehicleState& s : b.states()) {
            const auto it = state_handlers_.find(s.id());
            if (it == state_handlers_.end()) {
              ++rejected_;  // not a vehicle of this process
              continue;
            }
            if (!ours && alive_) alive_(runtime::kPlantStatusId);  // once per batch of ours
            ours = true;
            it->second(s);
          }
        });
      });
  for (size_t h : error_groups_in_) {
    error_subs_.push_back(std::make_unique<dds::Reader<msg::ErrorBatch, msg::ErrorBatchPubSubType>>(
        participant_, dds::ErrorsTopic(layout_.Name(h), layout_.Name(group_)), [this, h](const msg::ErrorBatch& b) {
          Dispatch([&] {
            if (b.errors().empty()) ++rejected_;
            for (const msg::TrackingError& e : b.errors()) {
              const auto it = error_handlers_.find(e.id());
              if (e.id() < 1 || e.id() > layout_.vehicles() || layout_.GroupOf(e.id()) != h ||
                  it == error_handlers_.end()) {
                ++rejected_;  // not of that group, or no neighbour of ours
                continue;
              }
              {
                std::lock_guard<std::mutex> lock(received_mu_);
                ++received_[e.id()];
              }
              for (const auto& f : it->second) f(e);
            }
          });
        }));
  }
}

void GroupLink::CloseReaders() {
  state_sub_.reset();
  leader_sub_.reset();
  error_subs_.clear();
}

std::string GroupLink::ReceivedFrom() const {
  std::lock_guard<std::mutex> lock(received_mu_);
  std::string s;
  for (const auto& [id, count] : received_) s += (s.empty() ? "" : " ") + std::to_string(id) + "=" + std::to_string(count);
  return s.empty() ? "none" : s;
}

bool GroupLink::Gone(uint32_t id) const {
  const size_t h = layout_.GroupOf(id);
  for (size_t k = 0; k < error_groups_in_.size(); ++k) {
    if (error_groups_in_[k] == h) return k < error_subs_.size() && error_subs_[k]->gone();
  }
  return false;
}

void GroupLink::Post(std::vector<msg::TrackingError> errors, std::vector<msg::Command> commands,
                     std::vector<msg::TelemetryBatch> telemetry) {
  if (!telemetry.empty()) {
    std::lock_guard<std::mutex> lock(queue_mu_);
    for (msg::TelemetryBatch& b : telemetry) telemetry_.push_back(std::move(b));
    telemetry_due_ = true;  // the log thread is woken by the Flush that ends this callback
  }
  {
    std::lock_guard<std::mutex> lock(out_mu_);
    for (msg::TrackingError& e : errors) {
      if (error_dests_.count(e.id())) errors_.push_back(std::move(e));  // else heard only in this process
    }
    commands_.insert(commands_.end(), std::make_move_iterator(commands.begin()),
                     std::make_move_iterator(commands.end()));
  }
  if (!DeferredSteps::Dispatching()) Flush();
}

std::vector<GroupLink::Pending> GroupLink::Batches(std::vector<msg::TrackingError>& errors,
                                                   std::vector<msg::Command>& commands) const {
  std::vector<Pending> out;
  // Errors first (the neighbours wait for them), one sample per destination
  // group (more beyond dds::kBatchMax), in the order they were posted.
  std::vector<Pending> per_dest(error_pubs_.size());
  for (size_t d = 0; d < per_dest.size(); ++d) {
    per_dest[d].kind = 0;
    per_dest[d].dest = d;
  }
  for (const msg::TrackingError& e : errors) {
    for (size_t d : error_dests_.at(e.id())) {
      per_dest[d].errors.errors().push_back(e);
      if (per_dest[d].errors.errors().size() == dds::kBatchMax) {
        out.push_back(per_dest[d]);
        per_dest[d].errors.errors().clear();
      }
    }
  }
  for (Pending& p : per_dest) {
    if (!p.errors.errors().empty()) out.push_back(std::move(p));
  }
  for (size_t k = 0; k < commands.size(); k += dds::kBatchMax) {
    Pending p;
    p.kind = 1;
    const size_t end = std::min(commands.size(), k + dds::kBatchMax);
    p.commands.commands().assign(commands.begin() + static_cast<long>(k), commands.begin() + static_cast<long>(end));
    out.push_back(std::move(p));
  }
  return out;
}

bool GroupLink::TryWrite(const Pending& p) {
  return p.kind == 0 ? error_pubs_[p.dest]->write(p.errors) : command_pub_->write(p.commands);
}

bool GroupLink::WriteReliably(const Pending& p) {
  return p.kind == 0 ? error_pubs_[p.dest]->WriteReliably(p.errors, patience_)
                     : command_pub_->WriteReliably(p.commands, patience_);
}

void GroupLink::Flush() {
  {
    std::lock_guard<std::mutex> lock(queue_mu_);
    if (telemetry_due_) {
      telemetry_due_ = false;
      log_cv_.notify_one();
    }
  }
  std::vector<msg::TrackingError> errors;
  std::vector<msg::Command> commands;
  {
    std::lock_guard<std::mutex> lock(out_mu_);
    if (errors_.empty() && commands_.empty()) return;
    errors.swap(errors_);
    commands.swap(commands_);
    // Counted before out_mu_ is let go: a Finish on another thread, whose
    // own Flush finds nothing left, still waits for these (a controller's
    // last command, taken by a listener's flush, was once acknowledged-for
    // before it was written: docs/known-issues.md).
    flushing_.fetch_add(1);
  }
  struct Flushed {
    GroupLink& g;
    ~Flushed() {
      std::lock_guard<std::mutex> lock(g.queue_mu_);
      g.flushing_.fetch_sub(1);
      g.idle_cv_.notify_all();
    }
  } flushed{*this};
  std::vector<Pending> batches = Batches(errors, commands);
  // One try each, and only while nothing is queued before them; another
  // thread writing now (try_lock fails) or a full history: the stream
  // thread writes the rest, in order.
  std::unique_lock<std::mutex> wl(write_mu_, std::try_to_lock);
  size_t k = 0;
  if (wl.owns_lock()) {
    bool queued;
    {
      std::lock_guard<std::mutex> lock(queue_mu_);
      queued = !backlog_.empty() || writing_ > 0;
    }
    if (!queued) {
      while (k < batches.size() && TryWrite(batches[k])) ++k;
    }
    wl.unlock();
  }
  if (k == batches.size()) return;
  std::lock_guard<std::mutex> lock(queue_mu_);
  for (; k < batches.size(); ++k) backlog_.push_back(std::move(batches[k]));
  stream_cv_.notify_one();
}

void GroupLink::StreamThread() {
  std::unique_lock<std::mutex> lock(queue_mu_);
  for (;;) {
    stream_cv_.wait(lock, [&] { return stop_ || !backlog_.empty(); });
    if (backlog_.empty()) return;  // stopping
    ++writing_;
    lock.unlock();
    {
      std::lock_guard<std::mutex> wl(write_mu_);
      for (;;) {
        Pending p;
        {
          std::lock_guard<std::mutex> q(queue_mu_);
          if (backlog_.empty()) break;
          p = std::move(backlog_.front());
          backlog_.pop_front();
        }
        WriteReliably(p);  // given up on after patience_: the step stalls and the watch names it
      }
    }
    lock.lock();
    --writing_;
    idle_cv_.notify_all();
  }
}

void GroupLink::LogThread() {
  std::unique_lock<std::mutex> lock(queue_mu_);
  for (;;) {
    log_cv_.wait(lock, [&] { return stop_ || !telemetry_.empty(); });
    if (telemetry_.empty()) return;
    // Every record posted so far, in batches of up to dds::kBatchMax records.
    std::deque<msg::TelemetryBatch> posted;
    posted.swap(telemetry_);
    ++writing_;
    lock.unlock();
    msg::TelemetryBatch out;
    out.id(layout_.Name(group_));
    for (msg::TelemetryBatch& b : posted) {
      for (msg::Telemetry& r : b.records()) {
        out.records().push_back(std::move(r));
        if (out.records().size() == dds::kBatchMax) {
          telemetry_pub_->write(out);
          out.records().clear();
        }
      }
    }
    if (!out.records().empty()) telemetry_pub_->write(out);
    lock.lock();
    --writing_;
    idle_cv_.notify_all();
  }
}

std::vector<runtime::Party> GroupLink::Parties() const {
  const std::string ids = runtime::IdRanges(ids_);
  std::vector<runtime::Party> parties{
      runtime::MatchedAtLeast([this] { return state_sub_->matched(); }, 1,
                              "the plant (swarm/states/" + std::to_string(layout_.Name(group_)) + ")"),
      runtime::MatchedAtLeast([this] { return leader_sub_->matched(); }, 1, "the leader"),
      runtime::MatchedAtLeast([this] { return command_pub_->matched(); }, 1, "the plant (swarm/commands)")};
  if (with_monitor_) {
    parties.push_back(runtime::MatchedAtLeast([this] { return telemetry_pub_->matched(); }, 1, "the monitor"));
  }
  const auto group_name = [&](size_t h) {
    return "the agent process of vehicles " + runtime::IdRanges(layout_.group(h));
  };
  for (size_t k = 0; k < error_pubs_.size(); ++k) {
    parties.push_back(runtime::MatchedAtLeast([this, k] { return error_pubs_[k]->matched(); }, 1,
                                              group_name(error_groups_out_[k]) + " (reading our errors)"));
  }
  for (size_t k = 0; k < error_subs_.size(); ++k) {
    parties.push_back(runtime::MatchedAtLeast([this, k] { return error_subs_[k]->matched(); }, 1,
                                              group_name(error_groups_in_[k]) + " (its errors)"));
  }
  return parties;
}

void GroupLink::AwaitParties(runtime::StatusBoard& status, const std::string& me, double timeout_s) {
  std::lock_guard<std::mutex> lock(ready_mu_);
  if (ready_) return;
  // A failed wait is the whole process's: the other controllers fail with
  // it at once (not each after a wait and linger of its own).
  if (wait_failure_) std::rethrow_exception(wait_failure_);
  try {
    runtime::WaitForParties(Parties(), status, me, timeout_s);
  } catch (...) {
    wait_failure_ = std::current_exception();
    throw;
  }
  ready_ = true;
}

void GroupLink::Finish(std::chrono::milliseconds timeout, bool errors_too) {
  Flush();
  {
    std::unique_lock<std::mutex> lock(queue_mu_);
    idle_cv_.wait_for(lock, timeout,
                      [&] { return backlog_.empty() && telemetry_.empty() && writing_ == 0 && flushing_.load() == 0; });
  }
  command_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  telemetry_pub_->WaitForAcknowledgments(std::chrono::seconds(2));
  if (errors_too) {
    for (const auto& w : error_pubs_) w->WaitForAcknowledgments(std::chrono::seconds(2));
  }
}

}  // namespace swarm::agents
