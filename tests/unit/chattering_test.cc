// Chattering metrics on synthetic signals whose answers are known in closed
// form: a constant, a ramp, sines below and above the cut-off, and a square
// wave toggling every sample.
#include "core/chattering.h"
#include "core/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace swarm::core {
namespace {

constexpr double kDt = 0.01;  // the control period of Section 4

// x[k] = f(k dt), k = 0..n-1.
std::vector<double> Sample(const std::function<double(double)>& f, int n, double dt = kDt) {
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = f(k * dt);
  return x;
}

TEST(ChatteringTest, ConstantHasNoChattering) {
  const std::vector<double> x(1000, 3.0);
  const ChatteringMetrics m = ComputeChattering(x, kDt);
  EXPECT_EQ(m.total_variation_per_s, 0.0);
  EXPECT_EQ(m.sign_changes_per_s, 0.0);
  EXPECT_NEAR(m.ripple_rms, 0.0, 1e-14);
  // All the energy is DC, at or below any cut-off.
  EXPECT_NEAR(m.high_frequency_fraction, 0.0, 1e-12);
  EXPECT_EQ(HighFrequencyEnergyFraction(std::vector<double>(100, 0.0), kDt), 0.0);
}

TEST(ChatteringTest, RampHasTotalVariationEqualToItsSlope) {
  // GIVEN x = 0.7 t - 2 over 10 s
  const std::vector<double> x = Sample([](double t) { return 0.7 * t - 2.0; }, 1001);
  // THEN TV per second is the slope and the increments never change sign
  EXPECT_NEAR(TotalVariationPerSecond(x, kDt), 0.7, 1e-12);
  EXPECT_EQ(IncrementSignChangesPerSecond(x, kDt), 0.0);
  // AND the centred moving average of a line is the line: no ripple (the
  // window shrinks symmetrically at the ends, so the edges stay exact too)
  EXPECT_NEAR(RippleRms(x, kDt, 1.0), 0.0, 1e-12);
}

TEST(ChatteringTest, SineTotalVariationIsFourAmplitudeTimesFrequency) {
  // GIVEN A sin(2 pi f t) over a whole number of periods (5 periods of 2 s)
  const double a = 2.0, f = 0.5;
  const std::vector<double> x = Sample([&](double t) { return a * std::sin(2 * kPi * f * t); }, 1001);
  // THEN TV per second = 4 A f (each period rises and falls 2A twice). The
  // samples hit the peaks exactly (t = 0.5 s + k), so only round-off remains.
  EXPECT_NEAR(TotalVariationPerSecond(x, kDt), 4 * a * f, 1e-9);
  // AND the increments change sign twice per period: 10 changes in 10 s
  EXPECT_NEAR(IncrementSignChangesPerSecond(x, kDt), 2 * f, 1e-12);
}

TEST(ChatteringTest, RippleSeparatesSlowFromFastSines) {
  // GIVEN a slow sine (0.05 Hz) and a 0.2 s window: the moving average follows
  // it, leaving A (1 - sinc(pi f w)) / sqrt(2) ~ 1.2e-4 A
  const std::vector<double> slow = Sample([](double t) { return std::sin(2 * kPi * 0.05 * t); }, 4001);
  EXPECT_LT(RippleRms(slow, kDt, 0.2), 1e-3);
  // AND a fast sine (5 Hz) with a 1 s window: 101 samples, i.e. 5 periods
  // (sum 0) plus one sample in antiphase, so the average is -x / 101 and the
  // ripple is (1 + 1/101) A / sqrt(2) = 0.714 A away from the ends; the
  // shortened windows of the first and last 0.5 s lower it slightly (0.713).
  const std::vector<double> fast = Sample([](double t) { return std::sin(2 * kPi * 5.0 * t); }, 4001);
  const double ripple = RippleRms(fast, kDt, 1.0);
  EXPECT_GT(ripple, 0.69);
  EXPECT_LT(ripple, (1.0 + 1.0 / 101) / std::sqrt(2.0) + 1e-9);
}

TEST(ChatteringTest, HighFrequencyFractionBelowAndAboveCutoff) {
  // N = 1000 samples at 10 ms: 0.1 Hz bins, so these sines sit on bins (no leakage).
  const std::vector<double> slow = Sample([](double t) { return 3.0 * std::sin(2 * kPi * 0.2 * t); }, 1000);
  const std::vector<double> fast = Sample([](double t) { return 3.0 * std::sin(2 * kPi * 10.0 * t); }, 1000);
  EXPECT_NEAR(HighFrequencyEnergyFraction(slow, kDt, 1.0), 0.0, 1e-9);
  EXPECT_NEAR(HighFrequencyEnergyFraction(fast, kDt, 1.0), 1.0, 1e-9);
  // AND a mix splits by energy: amplitudes 3 and 1 give 1 / (9 + 1) above.
  const std::vector<double> mix = Sample(
      [](double t) { return 3.0 * std::sin(2 * kPi * 0.2 * t) + std::sin(2 * kPi * 10.0 * t); }, 1000);
  EXPECT_NEAR(HighFrequencyEnergyFraction(mix, kDt, 1.0), 0.1, 1e-9);
}

TEST(ChatteringTest, SquareWaveTogglingEverySample) {
  // GIVEN x = +A, -A, +A, ... (the worst chattering a 10 ms controller can do)
  const double a = 0.77;
  const int n = 1000;
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = (k % 2 == 0) ? a : -a;
  const ChatteringMetrics m = ComputeChattering(x, kDt);
  // THEN every increment reverses: (n - 2) changes in (n - 1) dt ~ 1 / dt
  EXPECT_NEAR(m.sign_changes_per_s, 1.0 / kDt, 0.2);
  // AND each step moves 2A: TV per second = 2A / dt exactly
  EXPECT_NEAR(m.total_variation_per_s, 2 * a / kDt, 1e-9);
  // AND all the energy sits at the Nyquist frequency, 50 Hz >> 1 Hz
  EXPECT_GT(m.high_frequency_fraction, 0.999);
  // AND the ripple is nearly its amplitude: the 101-sample average is +-A/101
  // (0.99 A left), less in the shortened windows at the ends (0.991 A overall)
  EXPECT_GT(m.ripple_rms, 0.98 * a);
  EXPECT_LT(m.ripple_rms, a);
}

TEST(ChatteringTest, HeldValuesDoNotCountAsSignChanges) {
  // A staircase held for several samples: increments 0 are skipped.
  const std::vector<double> x{0, 0, 1, 1, 1, 2, 2, 1, 1, 0};
  // Increments +1, +1, -1, -1 (zeros skipped): one reversal in 9 dt.
  EXPECT_NEAR(IncrementSignChangesPerSecond(x, kDt), 1.0 / (9 * kDt), 1e-12);
}

// HighFrequencyEnergyFraction as it was written before its bins went
// through the samples four at a time: one bin at a time.
double OneBinAtATime(const std::vector<double>& x, double dt_s, double cutoff_hz) {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  double total = 0.0;
  for (double v : x) total += v * v;
  if (total == 0.0) return 0.0;
  const size_t kmax = static_cast<size_t>(std::floor(cutoff_hz * n * dt_s));
  const double kTwoPi = 6.283185307179586476925;
  double low = 0.0;
  for (size_t k = 0; k <= kmax && k <= n / 2; ++k) {
    double re = 0.0, im = 0.0;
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
    low += (k == 0 || 2 * k == n) ? power : 2.0 * power;
  }
  const double frac = 1.0 - low / total;
  return frac < 0.0 ? 0.0 : frac;
}

TEST(ChatteringTest, HighFrequencyFractionIsTheOneBinAtATimeSumToTheLastBit) {
  // GIVEN random signals of many lengths (odd, even, shorter than the lanes)
  // and cut-offs that end the bins at every lane and at the Nyquist bin
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  int cases = 0;
  for (size_t n : {1u, 2u, 3u, 5u, 8u, 17u, 100u, 101u, 999u, 1000u, 4001u}) {
    std::vector<double> x(n);
    for (double& v : x) v = g(rng) + 0.3 * std::sin(0.05 * static_cast<double>(&v - x.data()));
    for (double cutoff : {0.0, 0.1, 0.5, 1.0, 1.3, 2.0, 7.7, 50.0, 1e3}) {
      // THEN the four-lane sum equals the one-bin sum exactly (same
      // arithmetic per bin, bins added in the same order)
      EXPECT_EQ(HighFrequencyEnergyFraction(x, kDt, cutoff), OneBinAtATime(x, kDt, cutoff))
          << "n " << n << ", cut-off " << cutoff << " Hz";
      ++cases;
    }
  }
  EXPECT_EQ(cases, 99);
}

TEST(ChatteringTest, ShortSignalsGiveZero) {
  EXPECT_EQ(TotalVariationPerSecond({}, kDt), 0.0);
  EXPECT_EQ(TotalVariationPerSecond({1.0}, kDt), 0.0);
  EXPECT_EQ(IncrementSignChangesPerSecond({1.0, 2.0}, kDt), 0.0);
  EXPECT_EQ(RippleRms({}, kDt), 0.0);
  EXPECT_EQ(HighFrequencyEnergyFraction({}, kDt), 0.0);
}

TEST(ChatteringTest, ComputeChatteringGivesTheClosedFormsOfAMixedSignal) {
  // GIVEN 3 sin(2 pi 0.2 t) + sin(2 pi 10 t) over 10 s (1000 samples: both
  // sines on DFT bins), with the ripple window and cut-off passed through
  const std::vector<double> x = Sample(
      [](double t) { return 3.0 * std::sin(2 * kPi * 0.2 * t) + std::sin(2 * kPi * 10.0 * t); }, 1000);
  const ChatteringMetrics m = ComputeChattering(x, kDt, /*ripple_window_s=*/0.1, /*cutoff_hz=*/1.0);
  // THEN the energy above 1 Hz is the fast sine's: 1 / (9 + 1)
  EXPECT_NEAR(m.high_frequency_fraction, 0.1, 1e-9);
  // AND the fast sine dominates the variation: its derivative (2 pi 10 =
  // 62.8) beats the slow one's (2 pi 0.2 x 3 = 3.8) everywhere, so x rises and
  // falls with it, the slow slope adding on the rise what it takes on the
  // fall. Sampled 10 times a period, its highest samples are sin(72 deg) =
  // 0.951, so TV per second is 4 x 0.951 x 10 = 38.0 rather than 4 A f = 40
  EXPECT_NEAR(m.total_variation_per_s, 38.0, 0.5);
  // AND the increments change sign twice per fast period: 20 per second
  EXPECT_NEAR(m.sign_changes_per_s, 20.0, 0.5);
  // AND a 0.1 s window is 11 samples, 1.1 fast periods: 10 of them sum to 0
  // and the 11th is in antiphase with the centre, so the average is -x_fast /
  // 11, while it follows the slow sine (1 - sinc(pi 0.2 0.1) ~ 7e-4): the
  // ripple is (1 + 1/11) / sqrt(2) = 0.771 (the shortened end windows change
  // it by less than 0.01)
  EXPECT_NEAR(m.ripple_rms, (1.0 + 1.0 / 11) / std::sqrt(2.0), 0.02);
  // AND the bundle passes its window and cut-off on: a cut-off above 10 Hz
  // leaves nothing above it
  EXPECT_NEAR(ComputeChattering(x, kDt, 0.1, 20.0).high_frequency_fraction, 0.0, 1e-9);
}

}  // namespace
}  // namespace swarm::core
