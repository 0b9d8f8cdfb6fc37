#include "core/network.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <type_traits>

namespace swarm::core {

namespace {

// Draw streams: each decision of a link has its own.
constexpr uint64_t kLossDraw = 1, kJitterDraw = 2, kStateDraw = 3;

long CeilSteps(double t_s, double period_s) {
  // 0.05 / 0.01 is 5.000000000000001 in doubles: a hair of tolerance.
  return static_cast<long>(std::ceil(t_s / period_s - 1e-9));
}

bool Applies(const Fault& f, long k) { return k >= f.from && (f.to < 0 || k < f.to); }

}  // namespace

bool NetworkSpec::enabled() const {
  if (!faults.empty() || !link.perfect() || !leader.perfect()) return true;
  for (const auto& [pair, m] : links) {
    if (!m.perfect()) return true;
  }
  for (const auto& [i, m] : leader_links) {
    if (!m.perfect()) return true;
  }
  return false;
}

const LinkModel& NetworkSpec::Link(int from, int to) const {
  const auto it = links.find({from, to});
  return it == links.end() ? link : it->second;
}

const LinkModel& NetworkSpec::LeaderLink(int to) const {
  const auto it = leader_links.find(to);
  return it == leader_links.end() ? leader : it->second;
}

long StepAt(double t_s, double period_s) { return CeilSteps(t_s, period_s); }

const char* ModeName(VehicleMode m) {
  switch (m) {
    case VehicleMode::kRunning: return "running";
    case VehicleMode::kFailed: return "failed";
    case VehicleMode::kFrozen: return "frozen";
    case VehicleMode::kNoLeader: return "no leader";
    case VehicleMode::kLost: return "lost";
  }
  return "?";
}

VehicleMode ScheduledMode(const NetworkSpec& net, int i, long k, bool* restart) {
  // Failures and rejoins in time order: the latest at or before k decides.
  long failed_at = -1, rejoined_at = -1;
  bool frozen = false;
  for (const Fault& f : net.faults) {
    if (f.a != i) continue;
    if (f.kind == Fault::Kind::kFail && f.from <= k) failed_at = std::max(failed_at, f.from);
    if (f.kind == Fault::Kind::kRejoin && f.from <= k) rejoined_at = std::max(rejoined_at, f.from);
    if (f.kind == Fault::Kind::kFreeze && Applies(f, k)) frozen = true;
  }
  if (restart != nullptr) *restart = rejoined_at == k && k > failed_at;
  if (failed_at >= 0 && failed_at > rejoined_at) return VehicleMode::kFailed;
  return frozen ? VehicleMode::kFrozen : VehicleMode::kRunning;
}

bool LinkCut(const NetworkSpec& net, int from, int to, long k) {
  for (const Fault& f : net.faults) {
    if (f.kind == Fault::Kind::kLinkCut && Applies(f, k) &&
        ((f.a == from && f.b == to) || (f.a == to && f.b == from))) {
      return true;
    }
  }
  return false;
}

bool LeaderLost(const NetworkSpec& net, int i, long k) {
  for (const Fault& f : net.faults) {
    if (f.kind == Fault::Kind::kLeaderLoss && f.a == i && Applies(f, k)) return true;
  }
  return false;
}

double Draw(uint64_t seed, uint64_t stream, uint64_t a, uint64_t b, uint64_t step) {
  uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ stream);
  h = SplitMix64(h ^ a);
  h = SplitMix64(h ^ b);
  h = SplitMix64(h ^ step);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

LinkChannel::LinkChannel(const LinkModel& model, uint64_t seed, uint64_t stream, int a, int b, double period_s)
    : m_(model),
      seed_(seed),
      stream_(stream),
      a_(a),
      b_(b),
      period_(period_s),
      min_delay_(CeilSteps(model.latency_s, period_s)) {}

void LinkChannel::AdvanceTo(long s) {
  // The Gilbert-Elliott state of step s, from step next_'s.
  for (; next_ < s; ++next_) {
    if (!m_.bursty) continue;
    const double u = Draw(seed_, stream_ * 16 + kStateDraw, a_, b_, static_cast<uint64_t>(next_));
    bad_ = bad_ ? !(u < m_.p_bad_good) : u < m_.p_good_bad;
  }
}

LinkChannel::Delivery LinkChannel::Send(long s, bool sent, bool cut, double distance_m) {
  SWARM_ASSERT(s >= next_);
  AdvanceTo(s);
  Delivery d;
  if (sent) {
    const double p_loss = m_.bursty ? (bad_ ? m_.loss_bad : m_.loss_good) : m_.loss;
    const auto step = static_cast<uint64_t>(s);
    if (cut) {
      d.fate = Fate::kCut;
    } else if (m_.range_m > 0.0 && distance_m > m_.range_m) {
      d.fate = Fate::kOutOfRange;
    } else if (p_loss > 0.0 && Draw(seed_, stream_ * 16 + kLossDraw, a_, b_, step) < p_loss) {
      d.fate = Fate::kLost;
    } else {
      double delay = m_.latency_s;
      if (m_.jitter_s > 0.0) delay += m_.jitter_s * Draw(seed_, stream_ * 16 + kJitterDraw, a_, b_, step);
      d.fate = Fate::kDelivered;
      d.step = s + CeilSteps(delay, period_);
    }
  }
  AdvanceTo(s + 1);
  return d;
}

LeaderBroadcast ExtrapolateLeader(const LeaderBroadcast& b, long age_steps, double period_s) {
  if (age_steps == 0) return b;
  const double dt = static_cast<double>(age_steps) * period_s;
  LeaderBroadcast x = b;
  x.t_s = b.t_s + dt;
  x.k.p_m = b.k.p_m + b.k.v_mps * dt + 0.5 * b.k.a_mps2 * dt * dt;
  x.k.v_mps = b.k.v_mps + b.k.a_mps2 * dt;
  const double w = b.frame.omega_radps.norm();
  if (w > 0.0) x.frame.r = b.frame.r * Eigen::AngleAxisd(w * dt, b.frame.omega_radps / w).toRotationMatrix();
  return x;
}

// Streams: 1 the neighbour links, 2 the leader links.
constexpr uint64_t kNeighbourStream = 1, kLeaderStream = 2;

template <class Payload>
BasicLeaderFeed<Payload>::BasicLeaderFeed(const NetworkSpec& net, int i, double period_s)
    : net_(net),
      i_(i),
      channel_(net.LeaderLink(i), net.seed, kLeaderStream, 0, i, period_s),
      perfect_(std::is_same_v<Payload, NoPayload> && !net.enabled()) {}

template <class Payload>
void BasicLeaderFeed<Payload>::Offer(long s, const Payload* state_s, bool sent) {
  SWARM_ASSERT(s == next_offer_);
  const LinkChannel::Delivery d = channel_.Send(s, sent, LeaderLost(net_, i_, s), -1.0);
  if (d.fate == LinkChannel::Fate::kDelivered) {
    inbox_.Offer(s, d.step, state_s != nullptr ? *state_s : Payload{});
  } else if (d.fate != LinkChannel::Fate::kNotSent) {
    inbox_.OfferLost(s + channel_.min_delay_steps());
  }
  ++next_offer_;
}

template <class Payload>
VehicleMode BasicLeaderFeed<Payload>::Step(long k, const Payload* state_k) {
  if (perfect_) {
    if (next_offer_ <= k) {
      SWARM_ASSERT(k == next_offer_);
      ++next_offer_;
      ++counts_.delivered;
      perfect_newest_.sent = k;
      newest_ = &perfect_newest_;
    }
    restarted_ = false;
    return VehicleMode::kRunning;
  }
  if (next_offer_ <= k) Offer(k, state_k);
  return StepOffered(k);
}

template <class Payload>
VehicleMode BasicLeaderFeed<Payload>::StepOffered(long k) {
  SWARM_ASSERT(next_offer_ > k - channel_.min_delay_steps());
  const VehicleMode scheduled = ScheduledMode(net_, i_, k, &restarted_);
  if (restarted_) inbox_.Restart(k);
  newest_ = inbox_.At(k, &counts_);
  if (scheduled == VehicleMode::kRunning && newest_ == nullptr) return VehicleMode::kNoLeader;
  return scheduled;
}

template class BasicLeaderFeed<LeaderBroadcast>;
template class BasicLeaderFeed<NoPayload>;

FleetModes::FleetModes(const NetworkSpec& net, int n, double period_s) {
  for (int i = 0; i < n; ++i) feeds_.emplace_back(net, i, period_s);
}

VehicleMode FleetModes::Mode(int i, long k) {
  SWARM_ASSERT(k >= first_ && i >= 0 && i < static_cast<int>(feeds_.size()));
  while (first_ + static_cast<long>(modes_.size()) <= k) {
    const long step = first_ + static_cast<long>(modes_.size());
    std::vector<VehicleMode>& m = modes_.emplace_back(feeds_.size());
    for (size_t v = 0; v < feeds_.size(); ++v) m[v] = feeds_[v].Step(step, nullptr);
  }
  return modes_[static_cast<size_t>(k - first_)][static_cast<size_t>(i)];
}

void FleetModes::Forget(long before) {
  while (first_ < before && !modes_.empty()) {
    modes_.pop_front();
    ++first_;
  }
}

NeighbourLinks::NeighbourLinks(const NetworkSpec& net, int i, const std::vector<int>& neighbours, double period_s)
    : net_(net),
      i_(i),
      neighbours_(neighbours),
      inboxes_(neighbours.size()),
      next_offer_(neighbours.size(), 0),
      perfect_(!net.enabled()) {
  for (int j : neighbours_) channels_.emplace_back(net.Link(j, i), net.seed, kNeighbourStream, j, i, period_s);
}

void NeighbourLinks::Offer(size_t slot, long s, const NeighbourMessage* m, const Vec3& own_p_m) {
  SWARM_ASSERT(slot < channels_.size() && s == next_offer_[slot]);
  if (perfect_) {
    if (m != nullptr) inboxes_[slot].Offer(s, s, m->error);
    ++next_offer_[slot];
    return;
  }
  const double distance = m != nullptr ? (m->p_m - own_p_m).norm() : -1.0;
  const LinkChannel::Delivery d = channels_[slot].Send(s, m != nullptr, LinkCut(net_, neighbours_[slot], i_, s), distance);
  if (d.fate == LinkChannel::Fate::kDelivered) {
    inboxes_[slot].Offer(s, d.step, m->error);
  } else if (d.fate != LinkChannel::Fate::kNotSent) {
    inboxes_[slot].OfferLost(s + channels_[slot].min_delay_steps());
  }
  ++next_offer_[slot];
}

void NeighbourLinks::Restart(long k) {
  for (auto& in : inboxes_) in.Restart(k);
}

std::vector<const ErrorTriple*> NeighbourLinks::Live(long k) {
  std::vector<const ErrorTriple*> live(inboxes_.size(), nullptr);
  for (size_t slot = 0; slot < inboxes_.size(); ++slot) {
    SWARM_ASSERT(next_offer_[slot] > k - channels_[slot].min_delay_steps());
    const auto* e = inboxes_[slot].At(k, &counts_);
    if (e != nullptr && k - e->sent <= net_.max_age_steps) live[slot] = &e->value;
  }
  return live;
}

}  // namespace swarm::core
