#include "core/chattering.h"

#include <algorithm>
#include <cmath>

namespace swarm::core {

double TotalVariationPerSecond(const std::vector<double>& x, double dt_s) {
  if (x.size() < 2) return 0.0;
  double tv = 0.0;
  for (size_t k = 1; k < x.size(); ++k) tv += std::abs(x[k] - x[k - 1]);
  return tv / ((x.size() - 1) * dt_s);
}

double IncrementSignChangesPerSecond(const std::vector<double>& x, double dt_s) {
  if (x.size() < 3) return 0.0;
  int changes = 0;
  double last = 0.0;
  for (size_t k = 1; k < x.size(); ++k) {
    const double d = x[k] - x[k - 1];
    if (d == 0.0) continue;
    if (last != 0.0 && (d > 0.0) != (last > 0.0)) ++changes;
    last = d;
  }
  return changes / ((x.size() - 1) * dt_s);
}

double RippleRms(const std::vector<double>& x, double dt_s, double window_s) {
  const long n = static_cast<long>(x.size());
  if (n == 0) return 0.0;
  const long half = std::max(0L, static_cast<long>(std::lround(0.5 * window_s / dt_s)));
  std::vector<double> prefix(n + 1, 0.0);
  for (long k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + x[k];
  double sum_sq = 0.0;
  for (long k = 0; k < n; ++k) {
    const long h = std::min({half, k, n - 1 - k});
    const double mean = (prefix[k + h + 1] - prefix[k - h]) / (2 * h + 1);
    sum_sq += (x[k] - mean) * (x[k] - mean);
  }
  return std::sqrt(sum_sq / n);
}

double HighFrequencyEnergyFraction(const std::vector<double>& x, double dt_s, double cutoff_hz) {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  double total = 0.0;
  for (double v : x) total += v * v;
  if (total == 0.0) return 0.0;
  // Bins k and n-k both have frequency k / (n dt); sum |X_k|^2 / n over the
  // low band (|f| <= cutoff) and compare with the total (Parseval).
  const size_t kmax = static_cast<size_t>(std::floor(cutoff_hz * n * dt_s));
  const double kTwoPi = 6.283185307179586476925;
  double low = 0.0;
  for (size_t k = 0; k <= kmax && k <= n / 2; ++k) {
    double re = 0.0, im = 0.0;
    // Rotate a phasor instead of calling sin/cos per sample.
    const double dth = -kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    const double cd = std::cos(dth), sd = std::sin(dth);
    double c = 1.0, s = 0.0;
    for (size_t m = 0; m < n; ++m) {
      re += x[m] * c;
      im += x[m] * s;
      const double c2 = c * cd - s * sd;
      s = c * sd + s * cd;
      c = c2;
    }
    const double power = (re * re + im * im) / n;
    const bool self_paired = (k == 0) || (2 * k == n);
    low += self_paired ? power : 2.0 * power;
  }
  const double frac = 1.0 - low / total;
  return frac < 0.0 ? 0.0 : frac;
}

ChatteringMetrics ComputeChattering(const std::vector<double>& x, double dt_s, double window_s,
                                    double cutoff_hz) {
  return ChatteringMetrics{TotalVariationPerSecond(x, dt_s), IncrementSignChangesPerSecond(x, dt_s),
                           RippleRms(x, dt_s, window_s), HighFrequencyEnergyFraction(x, dt_s, cutoff_hz)};
}

}  // namespace swarm::core
