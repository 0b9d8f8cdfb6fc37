// Imperfect networks and lost vehicles (docs/network.md), as pure functions
// of the scenario and the step index: the same calls, in the same order, in
// the in-process engine and in every DDS process, so that an impaired run
// over DDS equals the engine bit for bit.
//
// The model, in simulated time (control steps k, period T):
// - A message (a neighbour's error, or the leader's state for one vehicle)
//   is sent at step s. Its link decides, from draws that are a hash of the
//   scenario's seed, the link and s (never of the order in which processes
//   run), whether it is lost (i.i.d. or Gilbert-Elliott loss, the two
//   vehicles farther apart than the link's range at s, or a cut in the
//   faults) or delivered at step D = s + ceil((latency + U[0, jitter)) / T).
// - A receiver uses at step k the newest message (by send step) delivered by
//   k; one older than the age limit, or none at all, drops the link: the
//   neighbour's edge leaves the coupled error (Eq. 46), and the leader's
//   last state is extrapolated (ExtrapolateLeader).
// - Faults: a vehicle fails at t (its controller stops; the plant holds its
//   last command), freezes from t1 to t2 (computes and sends nothing, then
//   resumes with its controller state), rejoins at t after a failure (a new
//   controller: filter state zero, nothing received before t). A vehicle
//   controls at step k when it runs by the faults and has a leader state.
#pragma once

#include <cstdint>
#include <deque>
#include <iterator>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "core/agent.h"
#include "core/graph.h"
#include "core/types.h"

namespace swarm::core {

struct LinkModel {
  double latency_s = 0.0;  // fixed part of the delay
  double jitter_s = 0.0;   // plus U[0, jitter) per message
  double loss = 0.0;       // i.i.d. loss probability (when not bursty)
  bool bursty = false;     // Gilbert-Elliott loss instead of `loss`
  double p_good_bad = 0.0, p_bad_good = 1.0;  // per step transition probabilities
  double loss_good = 0.0, loss_bad = 1.0;     // loss probability in each state
  double range_m = 0.0;    // > 0: down while the two vehicles are farther apart
  bool perfect() const {
    return latency_s == 0.0 && jitter_s == 0.0 && loss == 0.0 && !bursty && range_m <= 0.0;
  }
};

struct Fault {
  enum class Kind { kFail, kFreeze, kRejoin, kLinkCut, kLeaderLoss };
  Kind kind = Kind::kFail;
  int a = 0;        // vehicle index
  int b = -1;       // kLinkCut: the other vehicle's index (both directions)
  long from = 0;    // first step it applies to
  long to = -1;     // kFreeze, kLinkCut, kLeaderLoss: first step it no longer applies; -1: never ends
};

struct NetworkSpec {
  uint64_t seed = 1;
  LinkModel link;                                  // every neighbour link by default
  std::map<std::pair<int, int>, LinkModel> links;  // (from, to) index pairs: overrides
  LinkModel leader;                                // leader -> every vehicle by default
  std::map<int, LinkModel> leader_links;           // per receiving vehicle index
  long max_age_steps = 10;                         // a neighbour's error older than this drops its edge
  long leader_max_age_steps = 10;                  // past this the leader counts as lost (still extrapolated)
  std::vector<Fault> faults;
  bool enabled() const;  // anything but perfect links and no faults

  const LinkModel& Link(int from, int to) const;
  const LinkModel& LeaderLink(int to) const;
};

// Step of a time in the faults: the first step at or after t.
long StepAt(double t_s, double period_s);

// kLost: real time only, not from the scenario: the plant counted its agent
// as lost (killed, frozen, cut off) and held its inputs.
enum class VehicleMode : uint8_t { kRunning = 0, kFailed = 1, kFrozen = 2, kNoLeader = 3, kLost = 4 };
const char* ModeName(VehicleMode m);

// The faults' word on vehicle `i` at step k (kRunning, kFailed or kFrozen);
// `restart` is set when a rejoin happens exactly at k.
VehicleMode ScheduledMode(const NetworkSpec& net, int i, long k, bool* restart = nullptr);
bool LinkCut(const NetworkSpec& net, int from, int to, long k);
bool LeaderLost(const NetworkSpec& net, int i, long k);

// A uniform draw in [0, 1) from (seed, stream, a, b, step): the same
// wherever and whenever it is computed.
double Draw(uint64_t seed, uint64_t stream, uint64_t a, uint64_t b, uint64_t step);

// One directed link. Send() must be called for s = 0, 1, 2, ... in order
// (skipped steps are caught up), whether a message goes or not, because the
// Gilbert-Elliott state moves every step.
class LinkChannel {
 public:
  enum class Fate { kDelivered, kLost, kOutOfRange, kCut, kNotSent };
  struct Delivery {
    Fate fate = Fate::kNotSent;
    long step = -1;  // the step it is delivered at (kDelivered)
  };
  // stream and (a, b) make the draws of this link distinct from all others.
  LinkChannel(const LinkModel& model, uint64_t seed, uint64_t stream, int a, int b, double period_s);
  // distance_m < 0: unknown (range not applied).
  Delivery Send(long s, bool sent, bool cut, double distance_m);
  long min_delay_steps() const { return min_delay_; }

 private:
  void AdvanceTo(long s);
  LinkModel m_;
  uint64_t seed_, stream_;
  int a_, b_;
  double period_;
  long min_delay_;
  long next_ = 0;     // the next step whose state is bad_
  bool bad_ = false;  // Gilbert-Elliott state at step next_
};

// Counts of a receiver's incoming messages, as of a step: delivered (by
// then), lost (their would-be delivery, at the link's least delay, by then)
// and late (delivered but never used: a newer one was there, or came with
// it). They depend on the steps only, not on when a process offered them.
struct LinkCounts {
  uint64_t delivered = 0, lost = 0, late = 0;
};

// What one receiver holds of one sender's messages: in flight, and the
// newest delivered. Deliveries are offered in any order; At(k) must be
// called for k = 0, 1, ... once all messages with a delivery step <= k are in.
template <class T>
class Inbox {
 public:
  struct Entry {
    long sent = -1;
    T value{};
  };
  // Kept in delivery order; without jitter each new one goes at the end, and
  // the vectors keep their room: no allocation per message.
  void Offer(long sent, long deliver, const T& value) {
    auto it = pending_.end();
    const auto first = pending_.begin() + static_cast<long>(head_);
    while (it != first && std::prev(it)->first > deliver) --it;
    pending_.insert(it, {deliver, Entry{sent, value}});
  }
  void OfferLost(long due) {
    auto it = lost_.end();
    while (it != lost_.begin() && *std::prev(it) > due) --it;
    lost_.insert(it, due);
  }
  // A new receiver at step r: what was delivered before is gone.
  void Restart(long r) {
    newest_.reset();
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(head_));
    head_ = 0;
    EraseUpTo(&pending_, r - 1, [](const auto& p) { return p.first; });
    EraseUpTo(&lost_, r - 1, [](long d) { return d; });
  }
  // The newest message delivered by step k, or null.
  const Entry* At(long k, LinkCounts* counts) {
    size_t used = head_;
    for (; used < pending_.size() && pending_[used].first <= k; ++used) {
      const Entry& e = pending_[used].second;
      ++counts->delivered;
      if (newest_ && e.sent <= newest_->sent) {
        ++counts->late;  // a newer one is already there
        continue;
      }
      if (newest_ && !used_) ++counts->late;  // superseded within this step
      newest_ = e;
      used_ = false;
    }
    // The used ones are dropped from the front in bulk, once they are as
    // many as those left: each entry is moved at most once (a leader's
    // states come some 24 steps ahead).
    head_ = used;
    if (2 * head_ >= pending_.size()) {
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(head_));
      head_ = 0;
    }
    size_t lost = 0;
    while (lost < lost_.size() && lost_[lost] <= k) ++lost;
    counts->lost += lost;
    lost_.erase(lost_.begin(), lost_.begin() + static_cast<long>(lost));
    used_ = true;
    return newest_ ? &*newest_ : nullptr;
  }
  // A hint to the memory (no effect on results): the entries read next.
  void Prefetch() const {
    if (head_ < pending_.size()) PrefetchBytes(pending_.data() + head_, sizeof(pending_[0]));
  }

 private:
  template <class V, class Key>
  static void EraseUpTo(V* v, long last, Key key) {
    size_t n = 0;
    while (n < v->size() && key((*v)[n]) <= last) ++n;
    v->erase(v->begin(), v->begin() + static_cast<long>(n));
  }
  std::vector<std::pair<long, Entry>> pending_;  // by delivery step, in order
  size_t head_ = 0;                              // first entry of pending_ not yet delivered
  std::vector<long> lost_;                       // would-be delivery steps of lost messages, in order
  std::optional<Entry> newest_;
  bool used_ = false;
};

// The leader's state extrapolated from a sample `age_steps` control periods
// old to now: constant acceleration for the point, the frame turned at its
// angular rate (omega held). At age 0 it returns b unchanged.
LeaderBroadcast ExtrapolateLeader(const LeaderBroadcast& b, long age_steps, double period_s);

// What a feed that only needs the mode carries: nothing.
struct NoPayload {};

// Whether vehicle i controls, step by step: its faults and its leader link
// (a vehicle with no leader state since its (re)start cannot track). Every
// process that must know who sends at a step (the neighbours, the plant,
// the monitor) runs one per vehicle (LeaderModeFeed: the same draws and
// modes, no leader state copied along); the vehicle's own Receiver runs the
// same with the payload (LeaderFeed).
template <class Payload>
class BasicLeaderFeed {
 public:
  BasicLeaderFeed(const NetworkSpec& net, int i, double period_s);
  // Step k: the leader's state of step k goes out (offered, with k's
  // decisions) unless Offer() sent it already, then the mode at k. Call
  // for k = 0, 1, ... in order. `state_k` may be null for a replica that
  // only needs the mode.
  VehicleMode Step(long k, const Payload* state_k);
  // Step k when the states through at least k - min_delay_steps() were
  // offered (Offer) and the later ones may not be known yet.
  VehicleMode StepOffered(long k);
  // Messages may be offered ahead (the leader sends its states early):
  // Offer(s) for s = next_offer() in order. sent = false: nothing went
  // out at s (the draws still move on).
  void Offer(long s, const Payload* state_s, bool sent = true);
  long next_offer() const { return next_offer_; }
  long min_delay_steps() const { return channel_.min_delay_steps(); }
  bool restarted() const { return restarted_; }  // at the last Step
  const typename Inbox<Payload>::Entry* newest() const { return newest_; }
  const LinkCounts& counts() const { return counts_; }  // as of the last Step

 private:
  const NetworkSpec& net_;
  int i_;
  LinkChannel channel_;
  Inbox<Payload> inbox_;
  const typename Inbox<Payload>::Entry* newest_ = nullptr;
  long next_offer_ = 0;
  bool restarted_ = false;
  LinkCounts counts_;
  // A mode replica (NoPayload) under perfect links and no faults (the
  // paper): Step(k) says kRunning with what Offer and StepOffered would
  // leave (the state of k delivered at k, counted), without the link and
  // the inbox. Every neighbour of every agent runs one, the plant and the
  // monitor one per vehicle: they were some 5% of the agent process's
  // instructions.
  bool perfect_ = false;
  typename Inbox<Payload>::Entry perfect_newest_{};
};
using LeaderFeed = BasicLeaderFeed<LeaderBroadcast>;
using LeaderModeFeed = BasicLeaderFeed<NoPayload>;

// Every vehicle's mode, step by step, for the processes that must know who
// controls at a step without running its controller (the plant waits only
// for their commands, the monitor only for their telemetry, a neighbour only
// for their errors). Modes are kept from step `from` on.
class FleetModes {
 public:
  FleetModes(const NetworkSpec& net, int n, double period_s);
  VehicleMode Mode(int i, long k);  // k >= the oldest kept step
  bool Running(int i, long k) { return Mode(i, k) == VehicleMode::kRunning; }
  void Forget(long before);  // steps before `before` are no longer asked for

 private:
  std::vector<LeaderModeFeed> feeds_;
  long first_ = 0;                              // step of modes_.front()
  std::deque<std::vector<VehicleMode>> modes_;  // per step kept, per vehicle
};

// A neighbour's message as it travels: the error and where the sender was.
struct NeighbourMessage {
  ErrorTriple error;
  Vec3 p_m = Vec3::Zero();
};

// One receiver's links from its neighbours (in Agent::neighbour_indices()
// order). Per step k: Restart if the vehicle rejoins at k; Offer(slot, s,
// ...) for every slot and every s in order up to at least k - min_delay(slot)
// (not sent: a neighbour that did not control at s); then Live(k).
class NeighbourLinks {
 public:
  NeighbourLinks(const NetworkSpec& net, int i, const std::vector<int>& neighbours, double period_s);
  size_t size() const { return channels_.size(); }
  long next_offer(size_t slot) const { return next_offer_[slot]; }
  long min_delay_steps(size_t slot) const { return channels_[slot].min_delay_steps(); }
  // `own_p_m`: the receiver's position at step s (the range).
  void Offer(size_t slot, long s, const NeighbourMessage* m, const Vec3& own_p_m);
  void Restart(long k);
  // The errors to couple at step k: null for a dropped edge.
  std::vector<const ErrorTriple*> Live(long k);
  const LinkCounts& counts() const { return counts_; }  // as of the last Live
  // A hint to the memory (no effect on results): what Offer and Live read.
  void Prefetch() const {
    PrefetchBytes(channels_.data(), channels_.size() * sizeof(channels_[0]));
    PrefetchBytes(inboxes_.data(), inboxes_.size() * sizeof(inboxes_[0]));
    PrefetchBytes(next_offer_.data(), next_offer_.size() * sizeof(next_offer_[0]));
    for (const auto& inbox : inboxes_) inbox.Prefetch();
  }

 private:
  const NetworkSpec& net_;
  int i_;
  std::vector<int> neighbours_;
  std::vector<LinkChannel> channels_;
  std::vector<Inbox<ErrorTriple>> inboxes_;
  std::vector<long> next_offer_;
  LinkCounts counts_;
  // Perfect links and no faults (the paper): a message sent at s is
  // delivered at s, and Offer skips the link's draws, the cut and the range
  // (what the general path computes to the same end).
  bool perfect_ = false;
};

}  // namespace swarm::core
