// Basic types shared by the pure-math library. Eigen only: no I/O, no middleware.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>

namespace swarm::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Standard gravity [m/s^2]; NED frame, so gravity points along +z.
inline constexpr double kGravity_mps2 = 9.80665;

// Broken internal invariant: abort with file and line. Not for bad user input
// (that is std::invalid_argument, raised where the input is checked).
[[noreturn]] inline void AssertFail(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "internal invariant failed: %s at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace swarm::core

#define SWARM_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::swarm::core::AssertFail(#cond, __FILE__, __LINE__))
