// Basic types shared by the pure-math library. Eigen only: no I/O, no middleware.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace swarm::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Standard gravity [m/s^2]; NED frame, so gravity points along +z.
inline constexpr double kGravity_mps2 = 9.80665;

// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit mix, the hash behind every
// seeded draw of core (disturbances, links), so that a draw depends on its
// inputs only, never on an order of calls.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The SplitMix64 generator as a stream from a seed: outputs
// SplitMix64(seed + k * 0x9E3779B97F4A7C15), k = 0, 1, ... (the reference
// generator's sequence; campaign draws, generated scenarios).
struct SplitMix64Stream {
  uint64_t state;
  uint64_t Next() {
    const uint64_t r = SplitMix64(state);
    state += 0x9E3779B97F4A7C15ull;
    return r;
  }
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1), 53 bits
};

// A standard normal draw that depends on (seed, key) only (Box-Muller from
// two counter-based uniforms): turbulence and sensor noise.
inline double NormalDraw(uint64_t seed, uint64_t key) {
  const uint64_t h1 = SplitMix64(seed ^ SplitMix64(key));
  const uint64_t h2 = SplitMix64(h1);
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

// A hint to the memory that [p, p + bytes) is read soon: no effect on any
// result (an agent process of 500 controllers is memory-bound; see
// agents/deferred_steps.h).
inline void PrefetchBytes(const void* p, size_t bytes) {
  const char* c = static_cast<const char*>(p);
  for (size_t off = 0; off < bytes; off += 64) __builtin_prefetch(c + off);
  if (bytes > 0) __builtin_prefetch(c + bytes - 1);
}

// Broken internal invariant: abort with file and line. Not for bad user input
// (that is std::invalid_argument, raised where the input is checked).
[[noreturn]] inline void AssertFail(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "internal invariant failed: %s at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace swarm::core

#define SWARM_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::swarm::core::AssertFail(#cond, __FILE__, __LINE__))
