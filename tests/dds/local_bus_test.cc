// agents::LocalBus: who hears what, and the life-cycle rules.
#include "agents/local_bus.h"

#include <gtest/gtest.h>

#include <vector>

namespace swarm::agents {
namespace {

msg::TrackingError ErrorOf(uint32_t id, uint64_t step) {
  msg::TrackingError e;
  e.id(id);
  e.step(step);
  e.e_m().x(0.5 * id);
  return e;
}

TEST(LocalBusTest, EachSubscriberHearsOnlyTheVehicleItSubscribedTo) {
  LocalBus bus({1, 2, 3});
  std::vector<uint32_t> heard_by_2, heard_by_3;
  bus.Subscribe(1, [&](const msg::TrackingError& m) { heard_by_2.push_back(m.id()); });
  bus.Subscribe(1, [&](const msg::TrackingError& m) { heard_by_3.push_back(m.id()); });
  bus.Subscribe(2, [&](const msg::TrackingError& m) { heard_by_3.push_back(m.id()); });
  bus.Seal();
  bus.Deliver(ErrorOf(1, 0));
  bus.Deliver(ErrorOf(2, 0));
  bus.Deliver(ErrorOf(3, 0));  // nobody subscribed to 3: reaches no one
  EXPECT_EQ(heard_by_2, (std::vector<uint32_t>{1}));
  EXPECT_EQ(heard_by_3, (std::vector<uint32_t>{1, 2}));
}

TEST(LocalBusTest, DeliversTheSampleUnchanged) {
  LocalBus bus({4, 5});
  msg::TrackingError got;
  bus.Subscribe(4, [&](const msg::TrackingError& m) { got = m; });
  bus.Seal();
  const msg::TrackingError sent = ErrorOf(4, 77);
  bus.Deliver(sent);
  EXPECT_EQ(got, sent);
}

TEST(LocalBusTest, HandsNothingOverBeforeSeal) {
  LocalBus bus({1, 2});
  int heard = 0;
  bus.Subscribe(1, [&](const msg::TrackingError&) { ++heard; });
  bus.Deliver(ErrorOf(1, 0));  // a stray sample before the run
  EXPECT_EQ(heard, 0);
  bus.Seal();
  bus.Deliver(ErrorOf(1, 0));
  EXPECT_EQ(heard, 1);
}

TEST(LocalBusDeathTest, SubscribingToAnotherProcessesVehicleOrAfterSealIsABug) {
  LocalBus bus({1, 2});
  EXPECT_TRUE(bus.Hosts(1));
  EXPECT_FALSE(bus.Hosts(3));
  EXPECT_DEATH(bus.Subscribe(3, [](const msg::TrackingError&) {}), "internal invariant failed: Hosts\\(from\\)");
  bus.Seal();
  EXPECT_DEATH(bus.Subscribe(1, [](const msg::TrackingError&) {}), "internal invariant failed: !sealed_");
}

}  // namespace
}  // namespace swarm::agents
