// Chattering metrics of a uniformly sampled signal x[0..N-1] with sample time dt.
// The in-process engine, the tests and the monitor all use these functions.
#pragma once

#include <vector>

namespace swarm::core {

// Sum |x[k+1] - x[k]| divided by the duration (N-1) dt. Units of x per second.
double TotalVariationPerSecond(const std::vector<double>& x, double dt_s);
// Number of sign changes of consecutive increments per second (zero
// increments are skipped, so a held value does not count as a change).
double IncrementSignChangesPerSecond(const std::vector<double>& x, double dt_s);
// RMS of x minus its centred moving average over window_s (the window is
// shortened symmetrically at the ends).
double RippleRms(const std::vector<double>& x, double dt_s, double window_s = 1.0);
// Fraction of the signal's energy (sum x^2, DC included) above cutoff_hz,
// by Parseval: 1 - (energy of the DFT bins at or below the cutoff) / total.
// Returns 0 for an all-zero signal.
double HighFrequencyEnergyFraction(const std::vector<double>& x, double dt_s, double cutoff_hz = 1.0);

struct ChatteringMetrics {
  double total_variation_per_s = 0.0;
  double sign_changes_per_s = 0.0;
  double ripple_rms = 0.0;
  double high_frequency_fraction = 0.0;
};

ChatteringMetrics ComputeChattering(const std::vector<double>& x, double dt_s, double window_s = 1.0,
                                    double cutoff_hz = 1.0);

}  // namespace swarm::core
