// Mathematical constants, defined once (C++17 has no std::numbers).
#pragma once

namespace swarm::core {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace swarm::core
