// Helpers shared by the unit tests: central finite differences and a
// portable seeded random source (std::uniform_real_distribution is not
// specified bit-for-bit across standard libraries; mt19937_64 is).
#pragma once

#include <cstdint>
#include <random>

namespace swarm::test {

// Central difference (f(t + h) - f(t - h)) / 2h: truncation error h^2/6 |f'''|,
// round-off about eps |f| / h.
template <class F>
auto CentralDifference(const F& f, double t, double h) {
  using R = decltype(f(t));
  return R((f(t + h) - f(t - h)) / (2.0 * h));
}

class Random {
 public:
  explicit Random(uint64_t seed) : gen_(seed) {}
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    const double unit = static_cast<double>(gen_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * unit;
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace swarm::test
