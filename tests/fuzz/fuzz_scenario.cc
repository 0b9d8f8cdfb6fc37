// Fuzz target: the scenario loader (Protobuf text format, every range check)
// and the description of what it accepted. A bad scenario must be refused
// with std::invalid_argument (engine::ScenarioError), never crash, hang or
// trip a sanitizer; any other exception escapes and counts as a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/scenario/describe.h"
#include "engine/scenario/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const swarm::engine::LoadedScenario s = swarm::engine::LoadScenarioText(text, "fuzz.pbtxt");
    (void)swarm::engine::DescribeScenario(s);
    (void)swarm::engine::GraphEdges(s.scenario);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
