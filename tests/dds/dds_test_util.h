// Helpers of the DDS tests: private domain id, loopback config, eth0 counter.
#ifndef SWARM_TESTS_DDS_DDS_TEST_UTIL_H_
#define SWARM_TESTS_DDS_DDS_TEST_UTIL_H_

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "dds/participant.h"

namespace swarm {
namespace dds {
namespace test {

// Private domain id: $SWARM_TEST_DOMAIN_ID if set, else 20 + pid % 80, so in
// 20..99. Deterministic for one process, different for the processes that
// ctest starts (one per test case), and away from domain 0 that the swarm
// processes use. Ports 7400 + 250 * d stay below 32768, the start of the
// Linux ephemeral range, so no collision with a random client port.
inline uint32_t PrivateDomainId() {
  if (const char* env = std::getenv("SWARM_TEST_DOMAIN_ID")) {
    return static_cast<uint32_t>(std::strtoul(env, nullptr, 10));
  }
  return 20u + static_cast<uint32_t>(getpid()) % 80u;
}

// Topic name private to this process, in case two test processes ever share
// a domain id.
inline std::string PrivateTopic(const std::string& name) {
  return "swarm_test/" + std::to_string(getpid()) + "/" + name;
}

inline ParticipantConfig LoopbackConfig(const std::string& name) {
  ParticipantConfig config;
  config.domain_id = PrivateDomainId();
  config.profile = kLoopbackProfile;  // explicit: ignore $SWARM_DDS_PROFILE
  config.name = name;
  // A partition of this test process's own: two test processes that share a
  // domain id under ctest -j (swarm/status is one topic name) never meet.
  config.partition = "swarm.test." + std::to_string(getpid());
  return config;
}

// Polls `done` every millisecond until it is true or `timeout` passes.
inline bool WaitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace test
}  // namespace dds
}  // namespace swarm

#endif  // SWARM_TESTS_DDS_DDS_TEST_UTIL_H_
