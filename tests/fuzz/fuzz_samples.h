// What fuzz_samples and fuzz_seeds share: the sample types a process
// receives, selected by the input's first byte.
#pragma once

#include <cstdint>

namespace swarm::fuzz {

enum class SampleKind : uint8_t { kState, kLeader, kError, kCommand, kTelemetry, kFleet, kCount };

}  // namespace swarm::fuzz
