// core/network: the simulated links (delivery step, loss sequences for a
// seed, Gilbert-Elliott bursts, range, cuts), the age limit and edge drop
// and recovery, the faults' schedule, leader extrapolation, the coupled
// error with a changed neighbour set (the live graph's figures:
// live_graph_test.cc).
#include "core/network.h"

#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/graph.h"

namespace swarm::core {
namespace {

constexpr double kT = 0.01;

TEST(LinkChannelTest, LatencyDeliversThatManyControlPeriodsLaterRoundedUp) {
  // 50 ms at 10 ms: 5 periods (0.05 / 0.01 is 5.000000000000001 in doubles)
  LinkModel m;
  m.latency_s = 0.05;
  LinkChannel c(m, 1, 1, 0, 1, kT);
  EXPECT_EQ(c.min_delay_steps(), 5);
  const LinkChannel::Delivery d = c.Send(0, true, false, -1);
  EXPECT_EQ(d.fate, LinkChannel::Fate::kDelivered);
  EXPECT_EQ(d.step, 5);
  // 55 ms: the next step at or after its arrival, 6
  m.latency_s = 0.055;
  LinkChannel c2(m, 1, 1, 0, 1, kT);
  EXPECT_EQ(c2.Send(10, true, false, -1).step, 16);
  // Perfect: the same step
  LinkChannel c3(LinkModel{}, 1, 1, 0, 1, kT);
  EXPECT_EQ(c3.Send(7, true, false, -1).step, 7);
}

TEST(LinkChannelTest, JitterSpreadsDeliveriesWithinLatencyPlusJitter) {
  LinkModel m;
  m.latency_s = 0.02;
  m.jitter_s = 0.03;
  LinkChannel c(m, 7, 1, 2, 3, kT);
  int seen[10] = {0};
  for (long s = 0; s < 4000; ++s) {
    const long delay = c.Send(s, true, false, -1).step - s;
    ASSERT_GE(delay, 2);
    ASSERT_LE(delay, 5);  // ceil((0.02 + U[0, 0.03)) / 0.01)
    ++seen[delay];
  }
  // U[0, 30 ms) puts a third of the messages in each of (2,3], (3,4], (4,5] periods.
  for (int d = 3; d <= 5; ++d) EXPECT_NEAR(seen[d] / 4000.0, 1.0 / 3.0, 0.04) << d;
}

TEST(LinkChannelTest, LossIsTheSameForTheSameSeedAndLinkAndNearItsProbability) {
  LinkModel m;
  m.loss = 0.2;
  const auto sequence = [&](uint64_t seed, int a, int b) {
    LinkChannel c(m, seed, 1, a, b, kT);
    std::vector<bool> lost;
    for (long s = 0; s < 20000; ++s) lost.push_back(c.Send(s, true, false, -1).fate == LinkChannel::Fate::kLost);
    return lost;
  };
  const std::vector<bool> x = sequence(42, 1, 2);
  EXPECT_EQ(x, sequence(42, 1, 2));  // reproducible
  EXPECT_NE(x, sequence(43, 1, 2));  // another seed
  EXPECT_NE(x, sequence(42, 2, 1));  // the other direction is another link
  const double rate = std::count(x.begin(), x.end(), true) / 20000.0;
  EXPECT_NEAR(rate, 0.2, 0.01);  // 3.5 sigma of a binomial(20000, 0.2) is 0.0099
}

TEST(LinkChannelTest, DrawsDoNotDependOnWhetherEarlierStepsSentAnything) {
  // A message's fate depends on (seed, link, step) only: a sender that was
  // silent before does not shift the draws of later steps.
  LinkModel m;
  m.loss = 0.5;
  LinkChannel busy(m, 3, 1, 0, 1, kT), quiet(m, 3, 1, 0, 1, kT);
  for (long s = 0; s < 100; ++s) busy.Send(s, true, false, -1);
  for (long s = 0; s < 100; ++s) quiet.Send(s, false, false, -1);
  for (long s = 100; s < 300; ++s) EXPECT_EQ(busy.Send(s, true, false, -1).fate, quiet.Send(s, true, false, -1).fate);
}

TEST(LinkChannelTest, GilbertElliottLosesInBurstsWithTheStationaryRate) {
  // p_gb = 0.01, p_bg = 0.1: bad 1/11 of the time, bursts of 10 steps on average;
  // all lost in bad, none in good.
  LinkModel m;
  m.bursty = true;
  m.p_good_bad = 0.01;
  m.p_bad_good = 0.1;
  m.loss_good = 0.0;
  m.loss_bad = 1.0;
  LinkChannel c(m, 5, 1, 0, 1, kT);
  long lost = 0, bursts = 0;
  bool previous = false;
  const long n = 200000;
  for (long s = 0; s < n; ++s) {
    const bool l = c.Send(s, true, false, -1).fate == LinkChannel::Fate::kLost;
    lost += l;
    bursts += l && !previous;
    previous = l;
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 1.0 / 11.0, 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 10.0, 1.0);  // mean burst length 1 / p_bg
}

TEST(LinkChannelTest, RangeAndCutsLoseTheMessage) {
  LinkModel m;
  m.range_m = 100;
  LinkChannel c(m, 1, 1, 0, 1, kT);
  EXPECT_EQ(c.Send(0, true, false, 99.9).fate, LinkChannel::Fate::kDelivered);
  EXPECT_EQ(c.Send(1, true, false, 100.1).fate, LinkChannel::Fate::kOutOfRange);
  EXPECT_EQ(c.Send(2, true, true, 10).fate, LinkChannel::Fate::kCut);
  EXPECT_EQ(c.Send(3, false, false, 10).fate, LinkChannel::Fate::kNotSent);
}

TEST(InboxTest, TheNewestBySendStepIsUsedAndSupersededOnesAreLate) {
  Inbox<int> in;
  LinkCounts n;
  in.Offer(/*sent=*/0, /*deliver=*/3, 10);
  in.Offer(1, 2, 11);  // overtakes
  in.Offer(2, 2, 12);  // arrives with it, newer
  EXPECT_EQ(in.At(1, &n), nullptr);
  const auto* e = in.At(2, &n);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->value, 12);
  EXPECT_EQ(n.late, 1u);  // 11 was never used
  e = in.At(3, &n);
  EXPECT_EQ(e->value, 12);  // 10 comes too late: older than what is there
  EXPECT_EQ(n.late, 2u);
  EXPECT_EQ(n.delivered, 3u);
  in.OfferLost(5);
  in.At(4, &n);
  EXPECT_EQ(n.lost, 0u);  // counted at its would-be delivery step
  in.At(5, &n);
  EXPECT_EQ(n.lost, 1u);
  // A restart forgets what was delivered before it, keeps what is in flight.
  in.Offer(6, 9, 16);
  in.Restart(7);
  EXPECT_EQ(in.At(7, &n), nullptr);
  EXPECT_EQ(in.At(9, &n)->value, 16);
}

// GIVEN an inbox whose sender is 24 steps ahead (as the leader's states
//   are), with every 5th message delivered 3 steps late (overtaken) and a
//   restart at step 300
// WHEN it is read at every step, through the bulk drops of used messages
// THEN each step sees the newest message delivered by then, the counts are
//   those of the deliveries, and the restart forgets only what came before.
TEST(InboxTest, ASenderFarAheadIsReadStepByStepThroughTheBulkDrops) {
  Inbox<long> in;
  LinkCounts n;
  constexpr long kAhead = 24, kLast = 500, kRestart = 300;
  const auto delivery = [](long s) { return s + (s % 5 == 0 ? 3 : 0); };
  long offered = 0;
  for (long k = 0; k <= kLast; ++k) {
    for (; offered <= k + kAhead; ++offered) in.Offer(offered, delivery(offered), 1000 + offered);
    if (k == kRestart) in.Restart(k);
    const Inbox<long>::Entry* e = in.At(k, &n);
    // The newest sent by k that was delivered by k: k itself, unless k is
    // a late one (then k - 1), counted from the restart on.
    long want = delivery(k) <= k ? k : k - 1;
    if (k >= kRestart && want < kRestart) want = -1;
    if (want < 0) {
      EXPECT_EQ(e, nullptr) << "step " << k;
      continue;
    }
    ASSERT_NE(e, nullptr) << "step " << k;
    EXPECT_EQ(e->sent, want) << "step " << k;
    EXPECT_EQ(e->value, 1000 + want) << "step " << k;
  }
  // Delivered by kLast: every message sent by kLast - 3, and those after it
  // that are not late ones; the restart drops what was delivered by step
  // 299 and not yet read (nothing: each step reads its own), so all count.
  uint64_t delivered = 0, late = 0;
  for (long s = 0; s <= kLast + kAhead; ++s) {
    if (delivery(s) > kLast) continue;
    ++delivered;
    if (s % 5 == 0) ++late;  // older than what was there when it came
  }
  EXPECT_EQ(n.delivered, delivered);
  EXPECT_EQ(n.late, late);
}

TEST(FaultsTest, FailFreezeRejoinCutAndLeaderLossApplyOverTheirSteps) {
  NetworkSpec net;
  using K = Fault::Kind;
  net.faults = {{K::kFail, 0, -1, 10, -1}, {K::kRejoin, 0, -1, 20, -1}, {K::kFreeze, 1, -1, 5, 8},
                {K::kLinkCut, 1, 2, 3, 4}, {K::kLeaderLoss, 2, -1, 6, -1}};
  EXPECT_TRUE(net.enabled());
  bool restart = false;
  EXPECT_EQ(ScheduledMode(net, 0, 9), VehicleMode::kRunning);
  EXPECT_EQ(ScheduledMode(net, 0, 10), VehicleMode::kFailed);
  EXPECT_EQ(ScheduledMode(net, 0, 19), VehicleMode::kFailed);
  EXPECT_EQ(ScheduledMode(net, 0, 20, &restart), VehicleMode::kRunning);
  EXPECT_TRUE(restart);
  EXPECT_EQ(ScheduledMode(net, 0, 21, &restart), VehicleMode::kRunning);
  EXPECT_FALSE(restart);
  EXPECT_EQ(ScheduledMode(net, 1, 4), VehicleMode::kRunning);
  EXPECT_EQ(ScheduledMode(net, 1, 5), VehicleMode::kFrozen);
  EXPECT_EQ(ScheduledMode(net, 1, 7), VehicleMode::kFrozen);
  EXPECT_EQ(ScheduledMode(net, 1, 8), VehicleMode::kRunning);
  EXPECT_FALSE(LinkCut(net, 1, 2, 2));
  EXPECT_TRUE(LinkCut(net, 2, 1, 3));  // both directions
  EXPECT_FALSE(LinkCut(net, 1, 2, 4));
  EXPECT_FALSE(LeaderLost(net, 2, 5));
  EXPECT_TRUE(LeaderLost(net, 2, 1000));  // no end
  EXPECT_EQ(StepAt(40.0, kT), 4000);
  EXPECT_EQ(StepAt(0.035, kT), 4);  // the first step at or after t
}

TEST(LeaderFeedTest, AVehicleWithoutALeaderStateDoesNotControlUntilOneArrives) {
  NetworkSpec net;
  net.leader.latency_s = 0.02;
  LeaderFeed f(net, 0, kT);
  LeaderBroadcast b;
  EXPECT_EQ(f.Step(0, &b), VehicleMode::kNoLeader);
  EXPECT_EQ(f.Step(1, &b), VehicleMode::kNoLeader);
  EXPECT_EQ(f.Step(2, &b), VehicleMode::kRunning);
  EXPECT_EQ(f.newest()->sent, 0);
}

TEST(LeaderFeedTest, AModeOnlyReplicaHasTheFeedsModesAndCountsAtEveryStep) {
  // GIVEN a lossy, jittery, bursty leader link, a leader loss, a failure
  // with a rejoin and a freeze
  NetworkSpec net;
  net.seed = 7;
  net.leader.latency_s = 0.02;
  net.leader.jitter_s = 0.03;
  net.leader.bursty = true;
  net.leader.p_good_bad = 0.05;
  net.leader.p_bad_good = 0.3;
  net.leader.loss_good = 0.1;
  net.faults.push_back({Fault::Kind::kLeaderLoss, 0, -1, 300, 400});
  net.faults.push_back({Fault::Kind::kFail, 0, -1, 500, -1});
  net.faults.push_back({Fault::Kind::kRejoin, 0, -1, 600, -1});
  net.faults.push_back({Fault::Kind::kFreeze, 0, -1, 700, 750});
  LeaderFeed full(net, 0, kT);
  LeaderModeFeed replica(net, 0, kT);
  LeaderBroadcast b;
  int running = 0, no_leader = 0;
  for (long k = 0; k < 1000; ++k) {
    b.t_s = static_cast<double>(k) * kT;
    // WHEN one carries the leader's states and the other nothing
    const VehicleMode m = full.Step(k, &b);
    // THEN they agree on the mode, the restart, the newest state's step and the counts
    ASSERT_EQ(replica.Step(k, nullptr), m) << k;
    ASSERT_EQ(replica.restarted(), full.restarted()) << k;
    ASSERT_EQ(replica.newest() == nullptr, full.newest() == nullptr) << k;
    if (full.newest() != nullptr) {
      ASSERT_EQ(replica.newest()->sent, full.newest()->sent) << k;
    }
    ASSERT_EQ(replica.counts().delivered, full.counts().delivered) << k;
    ASSERT_EQ(replica.counts().lost, full.counts().lost) << k;
    ASSERT_EQ(replica.counts().late, full.counts().late) << k;
    running += m == VehicleMode::kRunning;
    no_leader += m == VehicleMode::kNoLeader;
  }
  // AND the case is not trivial: the vehicle ran, and lost its leader at times
  EXPECT_GT(running, 500);
  EXPECT_GT(no_leader, 0);
  EXPECT_GT(full.counts().lost, 0u);
}

TEST(LeaderFeedTest, AModeOnlyReplicaUnderPerfectLinksAgreesWithTheFullFeed) {
  // GIVEN perfect links and no faults (the paper: the replica takes its
  // short cut, the feed with the leader's states the general path)
  NetworkSpec net;
  ASSERT_FALSE(net.enabled());
  LeaderFeed full(net, 3, kT);
  LeaderModeFeed replica(net, 3, kT);
  LeaderBroadcast b;
  for (long k = 0; k < 300; ++k) {
    b.t_s = static_cast<double>(k) * kT;
    // WHEN both step on, each step asked once or, every seventh, twice
    for (int again = 0; again < (k % 7 == 0 ? 2 : 1); ++again) {
      const VehicleMode m = full.Step(k, &b);
      // THEN they agree on the mode, the restart, the newest state's step and the counts
      ASSERT_EQ(replica.Step(k, nullptr), m) << k;
      ASSERT_EQ(m, VehicleMode::kRunning) << k;
      ASSERT_EQ(replica.restarted(), full.restarted()) << k;
      ASSERT_NE(replica.newest(), nullptr);
      ASSERT_NE(full.newest(), nullptr);
      ASSERT_EQ(replica.newest()->sent, full.newest()->sent) << k;
      ASSERT_EQ(replica.next_offer(), full.next_offer()) << k;
      ASSERT_EQ(replica.counts().delivered, full.counts().delivered) << k;
      ASSERT_EQ(replica.counts().lost, full.counts().lost) << k;
      ASSERT_EQ(replica.counts().late, full.counts().late) << k;
    }
  }
  EXPECT_EQ(full.counts().delivered, 300u);
}

TEST(ExtrapolateLeaderTest, ConstantAccelerationAndTheFrameTurnedAtItsRate) {
  LeaderBroadcast b;
  b.t_s = 1.0;
  b.k.p_m = Vec3(1, 2, 3);
  b.k.v_mps = Vec3(10, 0, 0);
  b.k.a_mps2 = Vec3(0, 2, 0);
  b.frame.omega_radps = Vec3(0, 0, 0.1);
  const LeaderBroadcast same = ExtrapolateLeader(b, 0, kT);
  EXPECT_EQ(same.k.p_m, b.k.p_m);
  EXPECT_EQ(same.t_s, b.t_s);
  const LeaderBroadcast x = ExtrapolateLeader(b, 50, kT);  // 0.5 s
  EXPECT_DOUBLE_EQ(x.t_s, 1.5);
  EXPECT_NEAR((x.k.p_m - Vec3(6, 2.25, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((x.k.v_mps - Vec3(10, 1, 0)).norm(), 0, 1e-12);
  // Yawed by 0.05 rad about z.
  EXPECT_NEAR(x.frame.r(1, 0), std::sin(0.05), 1e-12);
  EXPECT_NEAR(x.frame.r(0, 0), std::cos(0.05), 1e-12);
}

TEST(NeighbourLinksTest, AnEdgeDropsPastTheAgeLimitAndComesBackWithFreshData) {
  NetworkSpec net;
  net.max_age_steps = 3;
  NeighbourLinks links(net, 0, {1, 2}, kT);
  NeighbourMessage m;
  m.error.e = Vec3::Constant(1);
  const Vec3 here = Vec3::Zero();
  std::vector<bool> live_1;
  for (long k = 0; k < 12; ++k) {
    const bool sends = k < 2 || k >= 8;  // neighbour 1 silent at steps 2-7
    links.Offer(0, k, sends ? &m : nullptr, here);
    links.Offer(1, k, &m, here);
    const auto live = links.Live(k);
    live_1.push_back(live[0] != nullptr);
    EXPECT_NE(live[1], nullptr);
  }
  // Its step-1 error serves up to step 1 + 3 = 4; back at step 8.
  EXPECT_EQ(live_1, (std::vector<bool>{true, true, true, true, true, false, false, false, true, true, true, true}));
}

TEST(NeighbourLinksTest, PerfectLinksGiveWhatTheGeneralPathGives) {
  // GIVEN perfect links and no faults (Offer's short cut), and the same
  // links with a fault that never touches them (the general path: the
  // draws, the cut and the range are computed)
  NetworkSpec perfect;
  perfect.max_age_steps = 2;
  NetworkSpec general = perfect;
  general.faults.push_back({Fault::Kind::kFreeze, 9, -1, 100000, 100001});
  ASSERT_FALSE(perfect.enabled());
  ASSERT_TRUE(general.enabled());
  NeighbourLinks a(perfect, 0, {1, 2, 3}, kT), b(general, 0, {1, 2, 3}, kT);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int dropped = 0;
  for (long k = 0; k < 400; ++k) {
    // WHEN each neighbour sends at some steps (not at others), with
    // positions far apart and near
    for (size_t slot = 0; slot < 3; ++slot) {
      NeighbourMessage m;
      m.error.e = Vec3(u(rng), u(rng), static_cast<double>(k));
      m.p_m = Vec3::Constant(1000.0 * u(rng));
      const bool sends = u(rng) < 0.7;
      a.Offer(slot, k, sends ? &m : nullptr, Vec3::Zero());
      b.Offer(slot, k, sends ? &m : nullptr, Vec3::Zero());
    }
    if (k == 200) {
      a.Restart(k);
      b.Restart(k);
    }
    // THEN the live errors (which, and their values) and the counts agree
    const auto la = a.Live(k), lb = b.Live(k);
    ASSERT_EQ(la.size(), lb.size());
    for (size_t slot = 0; slot < la.size(); ++slot) {
      ASSERT_EQ(la[slot] == nullptr, lb[slot] == nullptr) << k << " " << slot;
      dropped += la[slot] == nullptr;
      if (la[slot] != nullptr) {
        ASSERT_EQ(la[slot]->e, lb[slot]->e) << k << " " << slot;
      }
    }
    ASSERT_EQ(a.counts().delivered, b.counts().delivered) << k;
    ASSERT_EQ(a.counts().lost, b.counts().lost) << k;
    ASSERT_EQ(a.counts().late, b.counts().late) << k;
  }
  // AND edges did drop (past the age limit) at times: the case is not trivial
  EXPECT_GT(dropped, 0);
  EXPECT_GT(a.counts().delivered, 700u);
}

TEST(CoupledErrorTest, ADroppedEdgeLeavesItsTermOutAndTheOthersKeepTheirWeights) {
  // Agent 0 with neighbours 1 (a = 2) and 2 (a = 0.5), lambda 1.5.
  ErrorTriple own, e1, e2;
  own.e = Vec3(1, 0, 0);
  e1.e = Vec3(0, 1, 0);
  e2.e = Vec3(0, 0, 1);
  const ErrorTriple full = CoupledError(1.5, own, {{2.0, e1}, {0.5, e2}});
  const ErrorTriple dropped = CoupledError(1.5, own, {{0.5, e2}});
  EXPECT_NEAR((full.e - (1.5 * own.e + 2.0 * (own.e - e1.e) + 0.5 * (own.e - e2.e))).norm(), 0, 1e-15);
  EXPECT_NEAR((dropped.e - (1.5 * own.e + 0.5 * (own.e - e2.e))).norm(), 0, 1e-15);
}

}  // namespace
}  // namespace swarm::core
