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
  const size_t kend = std::min(kmax, n / 2);  // the last bin summed
  const double kTwoPi = 6.283185307179586476925;
  // Each bin rotates a phasor instead of calling sin/cos per sample; that
  // rotation is a chain of dependent multiplications, so kLanes bins go
  // through the samples together (independent chains the CPU overlaps:
  // a summary of 100 vehicles over 100 s spent some 0.4 s here, one bin at
  // a time). Each bin's arithmetic, and the order the bins are summed in,
  // are those of one bin at a time: the same result to the last bit.
  constexpr size_t kLanes = 4;
  double low = 0.0;
  for (size_t k0 = 0; k0 <= kend; k0 += kLanes) {
    const size_t lanes = std::min(kLanes, kend + 1 - k0);
    double re[kLanes] = {}, im[kLanes] = {}, c[kLanes], s[kLanes], cd[kLanes], sd[kLanes];
    for (size_t l = 0; l < kLanes; ++l) {
      const size_t k = k0 + (l < lanes ? l : 0);  // unused lanes repeat a bin and are not summed
      const double dth = -kTwoPi * static_cast<double>(k) / static_cast<double>(n);
      cd[l] = std::cos(dth);
      sd[l] = std::sin(dth);
      c[l] = 1.0;
      s[l] = 0.0;
    }
    for (size_t m = 0; m < n; ++m) {
      const double xm = x[m];
      for (size_t l = 0; l < kLanes; ++l) {
        re[l] += xm * c[l];
        im[l] += xm * s[l];
        const double c2 = c[l] * cd[l] - s[l] * sd[l];
        s[l] = c[l] * sd[l] + s[l] * cd[l];
        c[l] = c2;
      }
    }
    for (size_t l = 0; l < lanes; ++l) {
      const size_t k = k0 + l;
      const double power = (re[l] * re[l] + im[l] * im[l]) / n;
      const bool self_paired = (k == 0) || (2 * k == n);
      low += self_paired ? power : 2.0 * power;
    }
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
