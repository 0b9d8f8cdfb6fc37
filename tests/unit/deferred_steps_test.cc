#include "agents/deferred_steps.h"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace swarm::agents {
namespace {

// A controller that records its steps (and the hints asked of it) in a shared log.
class FakeStep final : public DeferredSteps::Step {
 public:
  FakeStep(std::string name, std::vector<std::string>* log) : name_(std::move(name)), log_(log) {}
  void AdvanceDeferred() override {
    log_->push_back(name_);
    if (on_step) on_step();
  }
  void PrefetchObject() const override { log_->push_back("object " + name_); }
  void PrefetchData() const override { log_->push_back("data " + name_); }
  std::function<void()> on_step;

 private:
  std::string name_;
  std::vector<std::string>* log_;
};

std::vector<std::string> StepsOnly(const std::vector<std::string>& log) {
  std::vector<std::string> out;
  for (const std::string& s : log) {
    if (s.rfind("object ", 0) != 0 && s.rfind("data ", 0) != 0) out.push_back(s);
  }
  return out;
}

TEST(DeferredStepsTest, StepsAfterTheCallbackInTheOrderQueuedWithWhatTheyQueue) {
  std::vector<std::string> log;
  FakeStep a("a", &log), b("b", &log), c("c", &log);
  // a's step hands c an error: c joins behind b.
  a.on_step = [&] {
    EXPECT_TRUE(DeferredSteps::Dispatching());
    DeferredSteps::Defer(&c);
  };
  EXPECT_FALSE(DeferredSteps::Dispatching());
  DeferredSteps::AsCallback([&] {
    DeferredSteps::Defer(&a);
    DeferredSteps::Defer(&b);
    log.push_back("end of samples");
  });
  EXPECT_FALSE(DeferredSteps::Dispatching());
  EXPECT_EQ(DeferredSteps::Queued(), 0u);
  EXPECT_EQ(StepsOnly(log), (std::vector<std::string>{"end of samples", "a", "b", "c"}));
}

TEST(DeferredStepsTest, TheNextOnesAreHintedBeforeOneSteps) {
  std::vector<std::string> log;
  FakeStep a("a", &log), b("b", &log), c("c", &log);
  DeferredSteps::AsCallback([&] {
    DeferredSteps::Defer(&a);
    DeferredSteps::Defer(&b);
    DeferredSteps::Defer(&c);
  });
  EXPECT_EQ(log, (std::vector<std::string>{"object c", "data b", "a", "data c", "b", "c"}));
}

TEST(DeferredStepsTest, OnlyTheOutermostCallbackSteps) {
  std::vector<std::string> log;
  FakeStep a("a", &log);
  DeferredSteps::AsCallback([&] {
    DeferredSteps::AsCallback([&] { DeferredSteps::Defer(&a); });
    EXPECT_EQ(DeferredSteps::Queued(), 1u);  // not stepped by the inner one
    log.push_back("inner done");
  });
  EXPECT_EQ(log, (std::vector<std::string>{"inner done", "a"}));
}

TEST(DeferredStepsTest, AThrowingStepLeavesTheOnesBehindItForTheNextCallback) {
  std::vector<std::string> log;
  FakeStep a("a", &log), b("b", &log), c("c", &log);
  a.on_step = [] { throw std::runtime_error("a failed"); };
  EXPECT_THROW(DeferredSteps::AsCallback([&] {
                 DeferredSteps::Defer(&a);
                 DeferredSteps::Defer(&b);
               }),
               std::runtime_error);
  EXPECT_FALSE(DeferredSteps::Dispatching());
  EXPECT_EQ(DeferredSteps::Queued(), 1u);  // b, not a again
  a.on_step = nullptr;
  DeferredSteps::AsCallback([&] { DeferredSteps::Defer(&c); });
  EXPECT_EQ(StepsOnly(log), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(DeferredSteps::Queued(), 0u);
}

TEST(DeferredStepsTest, TheQueueIsPerThread) {
  std::vector<std::string> here, there;
  FakeStep a("a", &here), b("b", &there);
  DeferredSteps::AsCallback([&] {
    DeferredSteps::Defer(&a);
    // Another thread's callback steps its own controllers only, and this
    // thread's callback state does not leak into it.
    std::thread t([&] {
      EXPECT_FALSE(DeferredSteps::Dispatching());
      DeferredSteps::AsCallback([&] { DeferredSteps::Defer(&b); });
      EXPECT_EQ(DeferredSteps::Queued(), 0u);
    });
    t.join();
    EXPECT_EQ(there, (std::vector<std::string>{"b"}));
    EXPECT_TRUE(here.empty());
  });
  EXPECT_EQ(here, (std::vector<std::string>{"a"}));
}

}  // namespace
}  // namespace swarm::agents
