#include "core/actuators.h"

#include <algorithm>
#include <cmath>

namespace swarm::core {
namespace {

// Clamps *v to [lo, hi]; returns whether it changed.
bool Clamp(double lo, double hi, double* v) {
  const double c = std::min(std::max(*v, lo), hi);
  const bool changed = c != *v;
  *v = c;
  return changed;
}

// Moves *v at most `step` from `previous`; returns whether it changed.
bool RateLimit(double previous, double step, double* v) { return Clamp(previous - step, previous + step, v); }

}  // namespace

LimitedInputs LimitInputs(const ActuatorLimits& limits, const AircraftInputs& commanded,
                          const AircraftInputs& previous, double period_s) {
  LimitedInputs r;
  r.applied = commanded;
  if (!limits.enabled) return r;
  AircraftInputs& a = r.applied;
  if (Clamp(limits.thrust_minus_drag_min_mps2, limits.thrust_minus_drag_max_mps2,
            &a.thrust_minus_drag_per_mass_mps2)) {
    r.saturated |= kThrustBound;
  }
  // Lift: the nearest point of the annular sector n in [n_min, n_max],
  // |phi| <= bank_max to g n (sin phi, cos phi).
  const double pm = limits.bank_max_rad;
  if (std::abs(a.bank_rad) > pm) {
    const double edge = a.bank_rad > 0.0 ? pm : -pm;  // the nearer edge (|phi| <= pi)
    a.load_factor *= std::cos(a.bank_rad - edge);     // the projection on that edge's ray (may be < 0)
    a.bank_rad = edge;
    r.saturated |= kBankBound;
  }
  if (Clamp(limits.load_factor_min, limits.load_factor_max, &a.load_factor)) r.saturated |= kLoadFactorBound;
  if (RateLimit(previous.thrust_minus_drag_per_mass_mps2, limits.thrust_minus_drag_rate_mps3 * period_s,
                &a.thrust_minus_drag_per_mass_mps2)) {
    r.saturated |= kThrustRate;
  }
  if (RateLimit(previous.load_factor, limits.load_factor_rate_per_s * period_s, &a.load_factor)) {
    r.saturated |= kLoadFactorRate;
  }
  if (RateLimit(previous.bank_rad, limits.bank_rate_radps * period_s, &a.bank_rad)) r.saturated |= kBankRate;
  return r;
}

bool WithinBounds(const ActuatorLimits& limits, const AircraftInputs& in, double slack) {
  if (!limits.enabled) return true;
  return in.thrust_minus_drag_per_mass_mps2 >= limits.thrust_minus_drag_min_mps2 - slack &&
         in.thrust_minus_drag_per_mass_mps2 <= limits.thrust_minus_drag_max_mps2 + slack &&
         in.load_factor >= limits.load_factor_min - slack && in.load_factor <= limits.load_factor_max + slack &&
         std::abs(in.bank_rad) <= limits.bank_max_rad + slack;
}

}  // namespace swarm::core
